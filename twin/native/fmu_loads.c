/*
 * The optimizer FMU's parameters and inputs (fmu_optimizer.h): their checks, each problem
 * named (`parameter mu: must be > 0 (got -0.4)`, `non-finite input: wrench_fx = nan`), the
 * total wrench w = wrench inputs + w_motion and the arms' apparent gravity g - a.
 *
 *   w_motion = -[m (g - a); c x m (g - a) - I_c alpha],  g = |g| dir / |dir|,
 *   |dir| a scaled norm: s ||dir / s||, s = max |dir_j| (no overflow at 1e308, and a
 *   subnormal direction is still a direction),
 *   I_c = diag(m R^2, m (R^2/2 + L^2/12), m (R^2/2 + L^2/12))  (thin-walled shell about X0).
 */
#include <math.h>
#include <stdio.h>

#include "fmu_model.h"

static const unsigned WRENCH[6] = {FMU_VR_WRENCH_FX, FMU_VR_WRENCH_FY, FMU_VR_WRENCH_FZ,
                                   FMU_VR_WRENCH_MX, FMU_VR_WRENCH_MY, FMU_VR_WRENCH_MZ};
static const unsigned ACCEL[3] = {FMU_VR_ACCEL_X, FMU_VR_ACCEL_Y, FMU_VR_ACCEL_Z};
static const unsigned ALPHA[3] = {FMU_VR_ALPHA_X, FMU_VR_ALPHA_Y, FMU_VR_ALPHA_Z};
static const unsigned GDIR[3] = {FMU_VR_GRAVITY_DIR_X, FMU_VR_GRAVITY_DIR_Y,
                                 FMU_VR_GRAVITY_DIR_Z};
static const unsigned COM[3] = {FMU_VR_CENTER_OF_MASS_X, FMU_VR_CENTER_OF_MASS_Y,
                                FMU_VR_CENTER_OF_MASS_Z};

const char *fmu_check_parameters(const double *v, char *text, size_t size)
{
    static const unsigned FINITE[] = {FMU_VR_PART_MASS, FMU_VR_GRAVITY_MAGNITUDE,
                                      FMU_VR_CENTER_OF_MASS_X, FMU_VR_CENTER_OF_MASS_Y,
                                      FMU_VR_CENTER_OF_MASS_Z, FMU_VR_SUPPLY_PRESSURE,
                                      FMU_VR_TOLERANCE};
    static const unsigned POSITIVE[] = {FMU_VR_MU, FMU_VR_WP, FMU_VR_WI};
    size_t i;
    for (i = 0; i < sizeof POSITIVE / sizeof POSITIVE[0]; ++i) {
        const double x = v[POSITIVE[i]];
        const char *name = fmu_variables[POSITIVE[i]].name;
        if (!isfinite(x))
            snprintf(text, size, "parameter %s: must be a finite number (got %g)", name, x);
        else if (!(x > 0.0))
            snprintf(text, size, "parameter %s: must be > 0 (got %g)", name, x);
        else
            continue;
        return text;
    }
    if (v[FMU_VR_MU] > TWIN_FMU_MU_MAX) {
        snprintf(text, size, "parameter mu: %g is out of range: a clamp pad's friction "
                 "coefficient is at most %g (as in the scenario's fixture.mu)", v[FMU_VR_MU],
                 TWIN_FMU_MU_MAX);
        return text;
    }
    for (i = 0; i < sizeof FINITE / sizeof FINITE[0]; ++i)
        if (!isfinite(v[FINITE[i]])) {
            snprintf(text, size, "parameter %s must be finite (got %g)",
                     fmu_variables[FINITE[i]].name, v[FINITE[i]]);
            return text;
        }
    if (v[FMU_VR_PART_MASS] < 0.0 || v[FMU_VR_GRAVITY_MAGNITUDE] < 0.0) {
        const unsigned vr = v[FMU_VR_PART_MASS] < 0.0 ? FMU_VR_PART_MASS
                                                       : FMU_VR_GRAVITY_MAGNITUDE;
        snprintf(text, size, "parameter %s must be >= 0 (got %g)", fmu_variables[vr].name, v[vr]);
        return text;
    }
    if (!(v[FMU_VR_SUPPLY_PRESSURE] > 0.0) || !(v[FMU_VR_TOLERANCE] > 0.0)) {
        const unsigned vr = v[FMU_VR_SUPPLY_PRESSURE] > 0.0 ? FMU_VR_TOLERANCE
                                                            : FMU_VR_SUPPLY_PRESSURE;
        snprintf(text, size, "parameter %s must be > 0 (got %g)", fmu_variables[vr].name, v[vr]);
        return text;
    }
    if (!(v[FMU_VR_OBJECTIVE_KIND] == 0.0 || v[FMU_VR_OBJECTIVE_KIND] == 1.0 ||
          v[FMU_VR_OBJECTIVE_KIND] == 2.0 || v[FMU_VR_OBJECTIVE_KIND] == 3.0)) {
        snprintf(text, size, "parameter objective_kind must be 0 (paper), 1 (paper-limited), "
                 "2 (min-pressure) or 3 (hold) (got %d)", (int)v[FMU_VR_OBJECTIVE_KIND]);
        return text;
    }
    if (v[FMU_VR_MAX_ITERATIONS] < 1.0) {
        snprintf(text, size, "parameter max_iterations must be >= 1 (got %d)",
                 (int)v[FMU_VR_MAX_ITERATIONS]);
        return text;
    }
    if (twin_fmu_has_squeeze) {
        const double mu = v[FMU_VR_MU];
        for (i = 0; i < TWIN_FMU_COUNT; ++i) {
            const double *xc = twin_fmu_squeeze + i * TWIN_FMU_SIZE;
            double t = 0.0;
            int j;
            for (j = 1; j < TWIN_FMU_SIZE; ++j)
                t += xc[j] * xc[j];
            if (!(mu * xc[0] - sqrt(t) > 0.0)) {
                snprintf(text, size,
                         "parameter mu: %g is below what the built-in squeeze of clamp %s needs "
                         "(mu > %.6g); rebuild the FMU at this mu",
                         mu, twin_fmu_clamp_names[i], sqrt(t) / xc[0]);
                return text;
            }
        }
    }
    return NULL;
}

const char *fmu_check_inputs(const double *v, char *text, size_t size)
{
    size_t i, used = 0;
    int bad = 0;
    for (i = 0; i < FMU_VARIABLE_COUNT; ++i)
        if (fmu_variables[i].causality == FMU_INPUT && !isfinite(v[i])) {
            if (!bad)
                used = (size_t)snprintf(text, size, "non-finite input: ");
            if (used < size)
                used += (size_t)snprintf(text + used, size - used, "%s%s = %s", bad ? ", " : "",
                                         fmu_variables[i].name,
                                         isnan(v[i]) ? "nan" : (v[i] > 0 ? "inf" : "-inf"));
            bad = 1;
        }
    return bad ? text : NULL;
}

int fmu_unit_direction(const double dir[3], double unit[3])
{
    double scale = 0.0, n = 0.0;
    int j;
    for (j = 0; j < 3; ++j)
        if (fabs(dir[j]) > scale)
            scale = fabs(dir[j]);
    if (!(scale > 0.0) || !isfinite(scale)) {
        unit[0] = unit[1] = unit[2] = 0.0;
        return 0;
    }
    for (j = 0; j < 3; ++j) {
        unit[j] = dir[j] / scale; /* exact for a power-of-two scale, in [-1, 1] otherwise */
        n += unit[j] * unit[j];
    }
    n = sqrt(n); /* in [1, sqrt 3] */
    for (j = 0; j < 3; ++j)
        unit[j] /= n;
    return 1;
}

/* g = |g| dir / |dir|, zero for a zero direction */
static void gravity_vector(const double *v, double g[3])
{
    double dir[3], unit[3];
    int j;
    for (j = 0; j < 3; ++j)
        dir[j] = v[GDIR[j]];
    fmu_unit_direction(dir, unit);
    for (j = 0; j < 3; ++j)
        g[j] = v[FMU_VR_GRAVITY_MAGNITUDE] * unit[j];
}

/* w = wrench inputs + the motion wrench, (6) [N, N m] */
void fmu_total_wrench(const double *v, double w[6])
{
    const double m = v[FMU_VR_PART_MASS], R = twin_fmu_part_radius, L = twin_fmu_part_length;
    const double inertia[3] = {m * R * R, m * (R * R / 2.0 + L * L / 12.0),
                               m * (R * R / 2.0 + L * L / 12.0)};
    double g[3], force[3], c[3];
    int j, moving = 0;
    for (j = 0; j < 6; ++j)
        w[j] = v[WRENCH[j]];
    for (j = 0; j < 3; ++j)
        moving |= v[ACCEL[j]] != 0.0 || v[ALPHA[j]] != 0.0 || v[GDIR[j]] != 0.0;
    if (m == 0.0 || !moving)
        return;
    gravity_vector(v, g);
    for (j = 0; j < 3; ++j) {
        force[j] = m * (g[j] - v[ACCEL[j]]);
        c[j] = v[COM[j]];
    }
    w[0] -= force[0], w[1] -= force[1], w[2] -= force[2];
    w[3] -= c[1] * force[2] - c[2] * force[1] - inertia[0] * v[ALPHA[0]];
    w[4] -= c[2] * force[0] - c[0] * force[2] - inertia[1] * v[ALPHA[1]];
    w[5] -= c[0] * force[1] - c[1] * force[0] - inertia[2] * v[ALPHA[2]];
}

/* g - a: what the arms on the moving ring feel; the scenario's gravity without inputs */
void fmu_arm_gravity(const double *v, double g[3])
{
    double a[3], dir[3], unit[3];
    int j;
    for (j = 0; j < 3; ++j)
        a[j] = v[ACCEL[j]], dir[j] = v[GDIR[j]];
    if (!fmu_unit_direction(dir, unit)) {
        for (j = 0; j < 3; ++j)
            g[j] = twin_fmu_arm_gravity[j] - a[j];
        return;
    }
    gravity_vector(v, g);
    for (j = 0; j < 3; ++j)
        g[j] -= a[j];
}

