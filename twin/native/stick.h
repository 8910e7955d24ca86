/*
 * The forward twin with every pad sticking, for many cases at once (twin/setpoints/sticking.py
 * in C): the touch state of each arm, then Newton on each case's sticking equilibrium, and the
 * gains the linear stick model is built from (twin/setpoints/model.py).
 *
 * C cases of N clamps, M = C N arms stored case by case (arm c N + i). Per arm: the twin_arm
 * row of arm.h, the gravity on the arm now and when the clamps closed (object frame [m/s^2]),
 * the swing torque now and at the touch [N m], the contact point r_i [m], the inward normal
 * z_i and the tangents T_i (row-major 3 x 2: t1 = column 0), the wall's tangential
 * compliance [m/N]. Per case: the load w (6) [N, N m] and the residual tolerance [N]. The
 * equations are those of twin/forward/system.py (closure, spring balances, force source,
 * compatibility with the swing path frozen per linearisation; sum B_i^T f_i = w), derivatives
 * of the arm's closed form (twin_arm_torque) by central differences.
 *
 * Outputs: q (4M), f (3M) [N], d (6C) [m, rad], the touch pose and force (4M, 3M) and pad point
 * P^0 (3M) [m]; per case converged (C), Newton steps (C) and the largest scaled residual (C)
 * [N]. When force_gain is not NULL, at the answer: N_i = d f_i / d e_i (9M, row-major 3 x 3)
 * [N/m], g_i = d f_i / d tau_i at a fixed pad (3M) [N / (N m)] and d P^0_i / d tau^0_i (3M)
 * [m / (N m)].
 *
 * Returns the number of cases that converged. Each case stops as soon as it has converged,
 * so a case's answer does not depend on the other cases in the batch.
 */
#ifndef TWIN_STICK_H
#define TWIN_STICK_H

#include "arm.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TWIN_STICK_MAX_CLAMPS 64
#define TWIN_STICK_TOUCH_ITER 30
#define TWIN_STICK_FD_STEP 1e-6

int twin_stick_solve(int cases, int clamps, const twin_arm *arms, const double *gravity,
                     const double *touch_gravity, const double *torque,
                     const double *touch_torque, const double *points, const double *normals,
                     const double *tangents, const double *wall, const double *wrench,
                     double length, const double *tol, int max_iter, double *q, double *f,
                     double *d, double *touch_q, double *touch_f, double *touch_pad,
                     int *converged, int *iterations, double *residual, double *force_gain,
                     double *torque_gain, double *touch_gain);

#ifdef __cplusplus
}
#endif

#endif /* TWIN_STICK_H */
