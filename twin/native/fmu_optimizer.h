/*
 * The optimizer FMU's model (fmu_optimizer.c): its memory, and the fixture
 * constants that the builder generates into twin_fmu_generated.c.
 *
 * TWIN_FMU_COUNT (N clamps) and TWIN_FMU_SIZE (k + 1 components per contact)
 * come from twin_fmu_generated.h.
 */
#ifndef TWIN_FMU_OPTIMIZER_H
#define TWIN_FMU_OPTIMIZER_H

#include <stddef.h>

#include "arm.h"

#define TWIN_FMU_X (TWIN_FMU_COUNT * TWIN_FMU_SIZE)

/* Everything a step remembers (copied by get/set FMU state). */
typedef struct fmu_model_state {
    double x[TWIN_FMU_X];        /* last solution, objective units: the warm start */
    double q[TWIN_FMU_COUNT][4]; /* last arm poses: the arms' warm start */
    double key[3];               /* mu, wp, wi that x belongs to */
    double direction[6];         /* the last worst-direction margin's direction: its start */
    int have_direction;
    double last[FMU_SETTABLE_COUNT]; /* parameters and inputs of the last step */
    int have_x, have_q, have_last;
    int status;                  /* the status output of the last step */
    unsigned long cause;         /* what caused it: a hash of its message's words (0: none) */
    int result;                  /* what the last step returned (fmu_status) */
} fmu_model_state;

/* --- fmu_loads.c: parameters and inputs ------------------------------------------- */
/* NULL if every parameter is valid, else text (filled) naming the first problem. */
FMU_INTERNAL const char *fmu_check_parameters(const double *values, char *text, size_t size);
/* NULL if every input is finite, else text (filled) naming the non-finite ones. */
FMU_INTERNAL const char *fmu_check_inputs(const double *values, char *text, size_t size);
/* w = wrench inputs + the motion wrench, (6) [N, N m]. */
FMU_INTERNAL void fmu_total_wrench(const double *values, double w[6]);
/* g - a, what the arms on the moving ring feel; the scenario's gravity without inputs. */
FMU_INTERNAL void fmu_arm_gravity(const double *values, double g[3]);

/* dir / |dir| by a scaled norm (no overflow, no underflow to zero); 0 for the zero vector. */
FMU_INTERNAL int fmu_unit_direction(const double dir[3], double unit[3]);

/* --- generated constants (twin/fmu/cfixture.py) ------------------------------------ */
/* G_i (twin_core.h), the normals z_i and tangents t_1i, t_2i (object frame) */
FMU_INTERNAL extern const double twin_fmu_blocks[TWIN_FMU_COUNT * 6 * TWIN_FMU_SIZE];
FMU_INTERNAL extern const double twin_fmu_normals[TWIN_FMU_COUNT * 3];
FMU_INTERNAL extern const double twin_fmu_tangents[TWIN_FMU_COUNT * 6];
/* the internal force x_c, G x_c = 0 [unit]; twin_fmu_has_squeeze 0: no force closure */
FMU_INTERNAL extern const double twin_fmu_squeeze[TWIN_FMU_X];
FMU_INTERNAL extern const int twin_fmu_has_squeeze;
FMU_INTERNAL extern const double twin_fmu_scale;            /* newtons per objective unit */
FMU_INTERNAL extern const double twin_fmu_reference_length; /* moments / this in residuals [m] */
FMU_INTERNAL extern const double twin_fmu_part_radius;      /* R [m], for the shell inertia */
FMU_INTERNAL extern const double twin_fmu_part_length;      /* L [m] (0: a ring) */
FMU_INTERNAL extern const double twin_fmu_arm_gravity[3];   /* the arms' gravity, no inputs */
FMU_INTERNAL extern const twin_arm twin_fmu_arms[TWIN_FMU_COUNT];
FMU_INTERNAL extern const char *const twin_fmu_clamp_names[TWIN_FMU_COUNT];
/* objective_kind 3 (hold): the hold setpoints over the roll angle (twin/setpoints/fmu.py):
 * count angles [rad] (increasing; periodic: a full turn), the set pressures (count x N) [Pa]
 * and the forward twin's forces at them (count x N x 3) [N], the scenario's gravity at
 * angle 0 (3), whether they hold every case, and the solve's message */
FMU_INTERNAL extern const int twin_fmu_hold_count;
FMU_INTERNAL extern const int twin_fmu_hold_periodic;
FMU_INTERNAL extern const int twin_fmu_hold_feasible;
FMU_INTERNAL extern const double twin_fmu_hold_angles[];
FMU_INTERNAL extern const double twin_fmu_hold_pressures[];
FMU_INTERNAL extern const double twin_fmu_hold_forces[];
FMU_INTERNAL extern const double twin_fmu_hold_g0[3];
FMU_INTERNAL extern const char *const twin_fmu_hold_message;

#endif /* TWIN_FMU_OPTIMIZER_H */
