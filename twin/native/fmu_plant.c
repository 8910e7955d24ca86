/*
 * The plant model (twin/fmu/plant.py, TransportRoll) in C: a transport vehicle
 * on a rough road carrying the ring, which rolls the part. World frame x
 * forward, z up; R = R_y(theta) R_x(psi); part centre
 * p = (x_v, 0, z_v) + R_y(theta) (0, 0, h). Prescribed motions:
 *
 *   z_v = A_h sin(2 pi f_h t),  theta = A_p sin(2 pi f_p t),
 *   braking -D sin^2(pi (t - t_b) / T_b) on [t_b, t_b + T_b],
 *   psi = 2 pi n s((t - t_r) / T_r),  s(u) = 10u^3 - 15u^4 + 6u^5,
 *
 *   omega = theta' e_y + psi' R_y e_x,
 *   alpha = theta'' e_y + psi'' R_y e_x + psi' theta' e_y x R_y e_x,
 *
 * outputs in object-frame axes (R^T v); the gravity direction R^T (0, 0, -1).
 * The outputs after doStep(t, h) are those at t + h; in Initialization Mode those at the
 * start time. Parameters whose motions overflow (an acceleration bound such as
 * |A_p| (2 pi f_p)^2 beyond the doubles) are refused like invalid ones: a warning naming
 * them, the outputs kept.
 */
#include <math.h>
#include <stdio.h>

#include "fmu_model.h"

#define PI 3.14159265358979323846

static const unsigned PARAMETERS[] = {
    FMU_VR_HEAVE_AMPLITUDE, FMU_VR_HEAVE_FREQUENCY, FMU_VR_PITCH_AMPLITUDE,
    FMU_VR_PITCH_FREQUENCY, FMU_VR_PART_HEIGHT, FMU_VR_BRAKE_DECELERATION, FMU_VR_BRAKE_START,
    FMU_VR_BRAKE_DURATION, FMU_VR_ROLL_START, FMU_VR_ROLL_DURATION, FMU_VR_ROLL_TURNS,
    FMU_VR_GRAVITY,
};

int fmu_model_new(fmu_instance *inst)
{
    fmu_model_reset(inst);
    return 0;
}

void fmu_model_free(fmu_instance *inst) { (void)inst; }

void fmu_model_reset(fmu_instance *inst)
{
    inst->s.model.problem = 0;
    inst->s.model.steps = 0;
}

int fmu_model_state_valid(const fmu_model_state *m)
{
    return m->steps >= 0
           && (m->problem == 0 || (m->problem >= 1 && m->problem <= FMU_VARIABLE_COUNT)
               || (m->problem > PLANT_OVERFLOW && m->problem <= PLANT_OVERFLOW + 4));
}

/* The motions whose bounds are checked, their parameters, and the bound's formula. */
static const char *const MOTIONS[4][2] = {
    {"heave_amplitude, heave_frequency", "|A_h| (2 pi f_h)^2"},
    {"pitch_amplitude, pitch_frequency, part_height",
     "|A_p| (2 pi f_p)^2 (1 + |h|) + (A_p 2 pi f_p)^2 |h|"},
    {"roll_turns, roll_duration", "2 pi |n| (60 / T_r^2 + 30 / T_r)"},
    {"roll_turns, roll_duration, pitch_amplitude, pitch_frequency",
     "(2 pi |n| 30 / T_r) |A_p| 2 pi f_p"},
};

/* 0 if the parameters are usable, else the problem (see fmu_plant.h), with text filled. */
static int check(const double *v, char *text, size_t size)
{
    size_t i;
    double wh, wp, total, bound[4], sum = 0.0;
    for (i = 0; i < sizeof PARAMETERS / sizeof PARAMETERS[0]; ++i)
        if (!isfinite(v[PARAMETERS[i]])) {
            snprintf(text, size, "parameter %s must be finite (got %g)",
                     fmu_variables[PARAMETERS[i]].name, v[PARAMETERS[i]]);
            return 1 + (int)PARAMETERS[i];
        }
    if (!(v[FMU_VR_BRAKE_DURATION] > 0.0) || !(v[FMU_VR_ROLL_DURATION] > 0.0)) {
        const unsigned vr = v[FMU_VR_BRAKE_DURATION] > 0.0 ? FMU_VR_ROLL_DURATION
                                                           : FMU_VR_BRAKE_DURATION;
        snprintf(text, size, "parameter %s must be > 0 (got %g)", fmu_variables[vr].name, v[vr]);
        return 1 + (int)vr;
    }
    wh = 2.0 * PI * fabs(v[FMU_VR_HEAVE_FREQUENCY]);
    wp = 2.0 * PI * fabs(v[FMU_VR_PITCH_FREQUENCY]);
    total = 2.0 * PI * fabs(v[FMU_VR_ROLL_TURNS]);
    bound[0] = fabs(v[FMU_VR_HEAVE_AMPLITUDE]) * wh * wh;
    bound[1] = fabs(v[FMU_VR_PITCH_AMPLITUDE]) * wp * wp * (1.0 + fabs(v[FMU_VR_PART_HEIGHT]))
               + (v[FMU_VR_PITCH_AMPLITUDE] * wp) * (v[FMU_VR_PITCH_AMPLITUDE] * wp)
                     * fabs(v[FMU_VR_PART_HEIGHT]);
    bound[2] = total * (60.0 / v[FMU_VR_ROLL_DURATION] / v[FMU_VR_ROLL_DURATION]
                        + 30.0 / v[FMU_VR_ROLL_DURATION]);
    bound[3] = total * 30.0 / v[FMU_VR_ROLL_DURATION] * fabs(v[FMU_VR_PITCH_AMPLITUDE]) * wp;
    for (i = 0; i < 4; ++i) {
        if (!isfinite(bound[i])) {
            snprintf(text, size, "parameters %s: the motion's acceleration bound %s overflows "
                     "the doubles; every output would be non-finite", MOTIONS[i][0],
                     MOTIONS[i][1]);
            return PLANT_OVERFLOW + 1 + (int)i;
        }
        sum += bound[i];
    }
    if (!isfinite(sum + fabs(v[FMU_VR_BRAKE_DECELERATION]))) {
        snprintf(text, size, "parameters heave_*, pitch_*, roll_*, part_height and "
                 "brake_deceleration: the sum of the motions' accelerations overflows the "
                 "doubles; every output would be non-finite");
        return PLANT_OVERFLOW + 1;
    }
    return 0;
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

/* out = R^T v, R row-major */
static void local(const double R[9], const double v[3], double *out)
{
    int i;
    for (i = 0; i < 3; ++i)
        out[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
}

static void kinematics(const double *p, double t, double *out)
{
    const double total = 2.0 * PI * p[FMU_VR_ROLL_TURNS], T_r = p[FMU_VR_ROLL_DURATION];
    const double wp = 2.0 * PI * p[FMU_VR_PITCH_FREQUENCY], A_p = p[FMU_VR_PITCH_AMPLITUDE];
    const double wh = 2.0 * PI * p[FMU_VR_HEAVE_FREQUENCY], A_h = p[FMU_VR_HEAVE_AMPLITUDE];
    const double h = p[FMU_VR_PART_HEIGHT];
    double u = (t - p[FMU_VR_ROLL_START]) / T_r, ub = (t - p[FMU_VR_BRAKE_START])
                                                       / p[FMU_VR_BRAKE_DURATION];
    double psi, dpsi, ddpsi, theta, dtheta, ddtheta, brake, ddz, ct, st, cp, sp;
    double R[9], e_y[3] = {0.0, 1.0, 0.0}, axis[3], turn[3], omega[3], alpha[3], accel[3];
    double down[3] = {0.0, 0.0, -1.0};
    int roll_inside, i;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    roll_inside = u > 0.0 && u < 1.0;
    psi = total * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    dpsi = roll_inside ? total * 30.0 * u * u * (1.0 - u) * (1.0 - u) / T_r : 0.0;
    ddpsi = roll_inside ? total * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T_r * T_r) : 0.0;
    theta = A_p * sin(wp * t);
    dtheta = A_p * wp * cos(wp * t);
    ddtheta = -A_p * wp * wp * sin(wp * t);
    ddz = -A_h * wh * wh * sin(wh * t);
    brake = (ub > 0.0 && ub < 1.0)
                ? -p[FMU_VR_BRAKE_DECELERATION] * sin(PI * ub) * sin(PI * ub) : 0.0;
    ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
    /* R = R_y(theta) R_x(psi) */
    R[0] = ct, R[1] = st * sp, R[2] = st * cp;
    R[3] = 0.0, R[4] = cp, R[5] = -sp;
    R[6] = -st, R[7] = ct * sp, R[8] = ct * cp;
    axis[0] = ct, axis[1] = 0.0, axis[2] = -st; /* R_y e_x */
    cross(e_y, axis, turn);
    for (i = 0; i < 3; ++i) {
        omega[i] = dtheta * e_y[i] + dpsi * axis[i];
        alpha[i] = ddtheta * e_y[i] + ddpsi * axis[i] + dpsi * dtheta * turn[i];
    }
    accel[0] = brake + h * (ddtheta * ct - dtheta * dtheta * st);
    accel[1] = 0.0;
    accel[2] = ddz + h * (-ddtheta * st - dtheta * dtheta * ct);
    local(R, down, out);
    local(R, accel, out + 3);
    local(R, alpha, out + 6);
    local(R, omega, out + 9);
    out[12] = psi;
    out[13] = theta;
    out[14] = A_h * sin(wh * t);
}

fmu_status fmu_model_update(fmu_instance *inst, double time_s, double step_end_s)
{
    static const unsigned OUTPUTS[15] = {
        FMU_VR_GRAVITY_DIR_X, FMU_VR_GRAVITY_DIR_Y, FMU_VR_GRAVITY_DIR_Z, FMU_VR_ACCEL_X,
        FMU_VR_ACCEL_Y, FMU_VR_ACCEL_Z, FMU_VR_ALPHA_X, FMU_VR_ALPHA_Y, FMU_VR_ALPHA_Z,
        FMU_VR_OMEGA_X, FMU_VR_OMEGA_Y, FMU_VR_OMEGA_Z, FMU_VR_ROLL_ANGLE, FMU_VR_PITCH_ANGLE,
        FMU_VR_HEAVE,
    };
    double *v = inst->s.values, out[15];
    char text[512];
    int problem = check(v, text, sizeof text), i;
    (void)time_s;
    if (problem && problem != inst->s.model.problem)
        fmu_log(inst, FMU_WARNING, "logStatusWarning", "t = %.6g s: %s; outputs kept",
                step_end_s, text);
    inst->s.model.problem = problem;
    if (problem)
        return FMU_WARNING;
    kinematics(v, step_end_s, out);
    for (i = 0; i < 15; ++i)
        if (!isfinite(out[i])) {
            fmu_log(inst, FMU_WARNING, "logStatusWarning",
                    "t = %.6g s: output %s is not finite (%g); outputs kept", step_end_s,
                    fmu_variables[OUTPUTS[i]].name, out[i]);
            return FMU_WARNING;
        }
    for (i = 0; i < 15; ++i)
        v[OUTPUTS[i]] = out[i];
    inst->s.model.steps += 1;
    return FMU_OK;
}
