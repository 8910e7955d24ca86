/*
 * The forward twin with every pad sticking (see stick.h): twin/setpoints/sticking.py and the
 * gains of twin/setpoints/model.py, step for step, in C.
 *
 * Per arm at (q, f): tau(q, f, g) and the pad point P(q) from twin_arm_torque; their
 * q-derivatives by central differences (J = dP/dq, dtau/dq at fixed f and g; dtau/df = J^T).
 * The loaded arm's 7 rows, scaled to newtons (twin/forward/system.py):
 *
 *   0    k (|P_yz| - rho)                           closure
 *   1-3  (K_j q_j - preload_j + tau_j) / l_j        spring balances (adapt, tilt, felt)
 *   4    (tau_1 - tau_act) / L1                     force source
 *   5-6  k [Pi_v (P - P0 - B d) - c_w T^T f]        compatibility, every pad sticking
 *
 * with Pi_v = T^T (I - v z^T / z^T v), v the swing path (the pad's motion when the swing turns
 * and the springs rebalance at fixed f), frozen per linearisation. The touch replaces rows 5-6
 * by T^T f = 0 and has no part.
 */
#include "stick.h"

#include <math.h>
#include <string.h>

/* --- small dense algebra ------------------------------------------------------------------ */

/* Solve A X = B in place (A n x n row-major, B n x r row-major) by Gaussian elimination with
 * partial pivoting; returns 0 if A is singular. */
static int solve_dense(double *A, double *B, int n, int r)
{
    int col, row, k;
    for (col = 0; col < n; ++col) {
        int pivot = col;
        double best = fabs(A[col * n + col]);
        for (row = col + 1; row < n; ++row)
            if (fabs(A[row * n + col]) > best) {
                best = fabs(A[row * n + col]);
                pivot = row;
            }
        if (!(best > 0.0))
            return 0;
        if (pivot != col) {
            for (k = 0; k < n; ++k) {
                double t = A[col * n + k];
                A[col * n + k] = A[pivot * n + k];
                A[pivot * n + k] = t;
            }
            for (k = 0; k < r; ++k) {
                double t = B[col * r + k];
                B[col * r + k] = B[pivot * r + k];
                B[pivot * r + k] = t;
            }
        }
        for (row = col + 1; row < n; ++row) {
            const double m = A[row * n + col] / A[col * n + col];
            if (m == 0.0)
                continue;
            for (k = col; k < n; ++k)
                A[row * n + k] -= m * A[col * n + k];
            for (k = 0; k < r; ++k)
                B[row * r + k] -= m * B[col * r + k];
        }
    }
    for (col = n - 1; col >= 0; --col)
        for (k = 0; k < r; ++k) {
            double s = B[col * r + k];
            for (row = col + 1; row < n; ++row)
                s -= A[col * n + row] * B[row * r + k];
            B[col * r + k] = s / A[col * n + col];
        }
    return 1;
}

/* B_i d = u + theta x r (d = (u, theta)) */
static void part_move(const double r[3], const double d[6], double out[3])
{
    out[0] = d[0] + d[4] * r[2] - d[5] * r[1];
    out[1] = d[1] + d[5] * r[0] - d[3] * r[2];
    out[2] = d[2] + d[3] * r[1] - d[4] * r[0];
}

/* B_i as 3 x 6 row-major: [I, -[r]x] */
static void part_matrix(const double r[3], double B[18])
{
    memset(B, 0, 18 * sizeof(double));
    B[0] = B[7] = B[14] = 1.0;
    B[4] = r[2], B[5] = -r[1];
    B[9] = -r[2], B[11] = r[0];
    B[15] = r[1], B[16] = -r[0];
}

/* --- one arm --------------------------------------------------------------------------- */

typedef struct tangent {
    double tau[4], pad[3];
    double jac[12];     /* dP/dq, 3 x 4 row-major */
    double dtau[16];    /* dtau/dq at fixed f, g, 4 x 4 row-major */
} tangent;

static void arm_tangent(const twin_arm *arm, const double q[4], const double f[3],
                        const double g[3], tangent *t)
{
    int j, i;
    const double h = TWIN_STICK_FD_STEP;
    twin_arm_torque(arm, q, f, g, t->tau, t->pad);
    for (j = 0; j < 4; ++j) {
        double qp[4], qm[4], taup[4], taum[4], padp[3], padm[3];
        memcpy(qp, q, sizeof qp);
        memcpy(qm, q, sizeof qm);
        qp[j] += h;
        qm[j] -= h;
        twin_arm_torque(arm, qp, f, g, taup, padp);
        twin_arm_torque(arm, qm, f, g, taum, padm);
        for (i = 0; i < 4; ++i)
            t->dtau[4 * i + j] = (taup[i] - taum[i]) / (2.0 * h);
        for (i = 0; i < 3; ++i)
            t->jac[4 * i + j] = (padp[i] - padm[i]) / (2.0 * h);
    }
}

typedef struct arm_data {
    const twin_arm *arm;
    const double *r, *z, *T; /* T: 3 x 2 row-major */
    double k, lengths[3], wall;
} arm_data;

static void arm_setup(arm_data *a, const twin_arm *arm, const double *r, const double *z,
                      const double *T, double wall)
{
    const double reach = arm->holder + arm->felt;
    a->arm = arm, a->r = r, a->z = z, a->T = T, a->wall = wall;
    a->k = 0.5 * (arm->stiffness[0] + arm->stiffness[1]) / (reach * reach);
    a->lengths[0] = reach, a->lengths[1] = reach, a->lengths[2] = 1.0;
}

/* Rows 0-4 (closure, springs, force source) and their Jacobian in (q, f): residual res[0..4],
 * jac rows 0..4 of the 7 x 7. */
static void common_rows(const arm_data *a, const tangent *t, const double q[4], double tau_act,
                        double res[7], double jac[49])
{
    const twin_arm *arm = a->arm;
    const double L1 = arm->lever;
    const double norm = hypot(t->pad[1], t->pad[2]);
    const double radial[2] = {t->pad[1] / norm, t->pad[2] / norm};
    int j, i;
    res[0] = a->k * (norm - arm->contact_radius);
    for (j = 1; j < 4; ++j)
        res[j] = (arm->stiffness[j - 1] * q[j] - arm->preload[j - 1] + t->tau[j])
                 / a->lengths[j - 1];
    res[4] = (t->tau[0] - tau_act) / L1;
    for (j = 0; j < 4; ++j)
        jac[j] = a->k * (radial[0] * t->jac[4 + j] + radial[1] * t->jac[8 + j]);
    for (i = 0; i < 4; ++i) { /* balance: dtau/dq + diag(0, K) */
        const double *row = t->dtau + 4 * i;
        const double scale = i == 0 ? L1 : a->lengths[i - 1];
        const int out = i == 0 ? 4 : i;
        for (j = 0; j < 4; ++j)
            jac[7 * out + j] = (row[j] + (i == j && i > 0 ? arm->stiffness[i - 1] : 0.0)) / scale;
        for (j = 0; j < 3; ++j) /* dtau_i/df_j = J[j][i] */
            jac[7 * out + 4 + j] = t->jac[4 * j + i] / scale;
    }
}

/* The swing path v = J dq, dq = (1, -A[1:,1:]^-1 A[1:,0]) with A = dtau/dq + diag(0, K). */
static int swing_path(const arm_data *a, const tangent *t, double v[3])
{
    double A[9], b[3], dq[4];
    int i, j;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j)
            A[3 * i + j] = t->dtau[4 * (i + 1) + j + 1] + (i == j ? a->arm->stiffness[i] : 0.0);
        b[i] = -t->dtau[4 * (i + 1)];
    }
    if (!solve_dense(A, b, 3, 1))
        return 0;
    dq[0] = 1.0, dq[1] = b[0], dq[2] = b[1], dq[3] = b[2];
    for (i = 0; i < 3; ++i) {
        v[i] = 0.0;
        for (j = 0; j < 4; ++j)
            v[i] += t->jac[4 * i + j] * dq[j];
    }
    return 1;
}

/* The loaded arm linearised: solution columns of J x = rhs (7 x (4 + extra)), col 0 the Newton
 * step, cols 1-3 the response to the part's motion e (df/de = N, dq/de), col 4 (extra) the
 * response to tau_act. Returns 0 on a singular system; res the residual (7). */
static int loaded(const arm_data *a, const double q[4], const double f[3], const double g[3],
                  double tau_act, const double P0[3], const double d[6], int extra,
                  double res[7], double sol[35])
{
    tangent t;
    double jac[49], v[3], oblique[9], project[6], moved[3], bd[3];
    const double *z = a->z, *T = a->T;
    const int cols = 4 + (extra ? 1 : 0);
    double zv;
    int i, j, l;
    arm_tangent(a->arm, q, f, g, &t);
    memset(jac, 0, sizeof jac);
    common_rows(a, &t, q, tau_act, res, jac);
    if (!swing_path(a, &t, v))
        return 0;
    zv = z[0] * v[0] + z[1] * v[1] + z[2] * v[2];
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            oblique[3 * i + j] = (i == j ? 1.0 : 0.0) - v[i] * z[j] / zv;
    for (l = 0; l < 2; ++l) /* Pi_v = T^T oblique, 2 x 3 */
        for (j = 0; j < 3; ++j) {
            project[3 * l + j] = 0.0;
            for (i = 0; i < 3; ++i)
                project[3 * l + j] += T[2 * i + l] * oblique[3 * i + j];
        }
    part_move(a->r, d, bd);
    for (i = 0; i < 3; ++i)
        moved[i] = t.pad[i] - P0[i] - bd[i];
    for (l = 0; l < 2; ++l) {
        double pm = 0.0, tf = 0.0;
        for (i = 0; i < 3; ++i) {
            pm += project[3 * l + i] * moved[i];
            tf += T[2 * i + l] * f[i];
        }
        res[5 + l] = a->k * (pm - a->wall * tf);
        for (j = 0; j < 4; ++j) {
            double s = 0.0;
            for (i = 0; i < 3; ++i)
                s += project[3 * l + i] * t.jac[4 * i + j];
            jac[7 * (5 + l) + j] = a->k * s;
        }
        for (j = 0; j < 3; ++j)
            jac[7 * (5 + l) + 4 + j] = -a->k * a->wall * T[2 * j + l];
    }
    memset(sol, 0, 7 * cols * sizeof(double));
    for (i = 0; i < 7; ++i)
        sol[cols * i] = -res[i];
    for (l = 0; l < 2; ++l)
        for (j = 0; j < 3; ++j)
            sol[cols * (5 + l) + 1 + j] = a->k * project[3 * l + j];
    if (extra)
        sol[cols * 4 + 4] = 1.0 / a->arm->lever;
    return solve_dense(jac, sol, 7, cols);
}

/* The touch: Newton on closure, springs, force source and T^T f = 0 from q = 0, f = n z.
 * Returns 1 when converged below tol; dP0 (if not NULL) = d P^0 / d tau_act at the answer. */
static int touch(const arm_data *a, const double g[3], double tau_act, double tol, double q[4],
                 double f[3], double pad[3], double dP0[3])
{
    int it, i, j, done = 0;
    const double n = tau_act / a->arm->lever;
    tangent t;
    double res[7], jac[49], step[7];
    for (i = 0; i < 4; ++i)
        q[i] = 0.0;
    for (i = 0; i < 3; ++i)
        f[i] = n * a->z[i];
    for (it = 0; it <= TWIN_STICK_TOUCH_ITER; ++it) {
        double worst = 0.0;
        arm_tangent(a->arm, q, f, g, &t);
        memset(jac, 0, sizeof jac);
        common_rows(a, &t, q, tau_act, res, jac);
        for (j = 0; j < 2; ++j) {
            res[5 + j] = 0.0;
            for (i = 0; i < 3; ++i) {
                res[5 + j] += a->T[2 * i + j] * f[i];
                jac[7 * (5 + j) + 4 + i] = a->T[2 * i + j];
            }
        }
        for (i = 0; i < 7; ++i)
            if (fabs(res[i]) > worst || res[i] != res[i])
                worst = res[i] != res[i] ? INFINITY : fabs(res[i]);
        for (i = 0; i < 3; ++i)
            pad[i] = t.pad[i];
        if (worst < tol) {
            done = 1;
            break;
        }
        if (it == TWIN_STICK_TOUCH_ITER)
            break;
        for (i = 0; i < 7; ++i)
            step[i] = -res[i];
        if (!solve_dense(jac, step, 7, 1))
            return 0;
        for (i = 0; i < 4; ++i)
            q[i] += step[i];
        for (i = 0; i < 3; ++i)
            f[i] += step[4 + i];
    }
    if (done && dP0) { /* J [dq; df] = e_4 / L1 at the answer (jac of the last iterate) */
        double rhs[7] = {0, 0, 0, 0, 1.0 / a->arm->lever, 0, 0};
        if (!solve_dense(jac, rhs, 7, 1))
            return 0;
        for (i = 0; i < 3; ++i) {
            dP0[i] = 0.0;
            for (j = 0; j < 4; ++j)
                dP0[i] += t.jac[4 * i + j] * rhs[j];
        }
    }
    return done;
}

/* --- the cases ------------------------------------------------------------------------- */

int twin_stick_solve(int cases, int clamps, const twin_arm *arms, const double *gravity,
                     const double *touch_gravity, const double *torque,
                     const double *touch_torque, const double *points, const double *normals,
                     const double *tangents, const double *wall, const double *wrench,
                     double length, const double *tol, int max_iter, double *q, double *f,
                     double *d, double *touch_q, double *touch_f, double *touch_pad,
                     int *converged, int *iterations, double *residual, double *force_gain,
                     double *torque_gain, double *touch_gain)
{
    int c, i, it, ok_cases = 0;
    const int N = clamps;
    arm_data data[TWIN_STICK_MAX_CLAMPS];
    double sol[TWIN_STICK_MAX_CLAMPS][35], res[7];
    if (N < 1 || N > TWIN_STICK_MAX_CLAMPS)
        return -1;
    for (c = 0; c < cases; ++c) {
        const int first = c * N;
        double *dc = d + 6 * c;
        int touched = 1;
        converged[c] = 0;
        iterations[c] = 0;
        residual[c] = INFINITY;
        for (i = 0; i < N; ++i) {
            const int m = first + i;
            arm_setup(&data[i], arms + m, points + 3 * m, normals + 3 * m, tangents + 6 * m,
                      wall[m]);
            touched &= touch(&data[i], touch_gravity + 3 * m, touch_torque[m], tol[c],
                             touch_q + 4 * m, touch_f + 3 * m, touch_pad + 3 * m,
                             touch_gain ? touch_gain + 3 * m : NULL);
            memcpy(q + 4 * m, touch_q + 4 * m, 4 * sizeof(double));
            memcpy(f + 3 * m, touch_f + 3 * m, 3 * sizeof(double));
        }
        for (i = 0; i < 6; ++i)
            dc[i] = 0.0;
        if (!touched)
            continue;
        for (it = 0; it <= max_iter; ++it) {
            double S[36], r[6], worst = 0.0, ws[6];
            const int extra = force_gain != NULL;
            int singular = 0, j, k, l;
            memset(S, 0, sizeof S);
            for (j = 0; j < 6; ++j)
                ws[j] = wrench[6 * c + j] / (j < 3 ? 1.0 : length);
            for (j = 0; j < 6; ++j)
                r[j] = -ws[j];
            for (i = 0; i < N; ++i) {
                const int m = first + i;
                const double *rr = points + 3 * m;
                double B[18], NB[18], base[3];
                const int cols = 4 + extra;
                if (!loaded(&data[i], q + 4 * m, f + 3 * m, gravity + 3 * m, torque[m],
                            touch_pad + 3 * m, dc, extra, res, sol[i])) {
                    singular = 1;
                    break;
                }
                for (j = 0; j < 7; ++j)
                    if (fabs(res[j]) > worst || res[j] != res[j])
                        worst = res[j] != res[j] ? INFINITY : fabs(res[j]);
                part_matrix(rr, B);
                for (k = 0; k < 3; ++k) {
                    base[k] = f[3 * m + k];
                    for (j = 0; j < 6; ++j) {
                        NB[6 * k + j] = 0.0;
                        for (l = 0; l < 3; ++l)
                            NB[6 * k + j] += sol[i][cols * (4 + k) + 1 + l] * B[6 * l + j];
                    }
                }
                /* part residual at the iterate: sum B^T f - w (moments over the length) */
                for (j = 0; j < 6; ++j) {
                    double s = 0.0;
                    for (k = 0; k < 3; ++k)
                        s += B[6 * k + j] * base[k];
                    r[j] += s / (j < 3 ? 1.0 : length);
                }
                for (j = 0; j < 6; ++j)
                    for (l = 0; l < 6; ++l) {
                        double s = 0.0;
                        for (k = 0; k < 3; ++k)
                            s += B[6 * k + j] * NB[6 * k + l];
                        S[6 * j + l] += s / (j < 3 ? 1.0 : length);
                    }
            }
            if (singular)
                break;
            for (j = 0; j < 6; ++j)
                if (fabs(r[j]) > worst || r[j] != r[j])
                    worst = r[j] != r[j] ? INFINITY : fabs(r[j]);
            residual[c] = worst;
            iterations[c] = it;
            if (worst < tol[c]) {
                converged[c] = 1;
                ++ok_cases;
                if (force_gain)
                    for (i = 0; i < N; ++i) {
                        const int m = first + i;
                        for (k = 0; k < 3; ++k) {
                            for (l = 0; l < 3; ++l)
                                force_gain[9 * m + 3 * k + l] = sol[i][5 * (4 + k) + 1 + l];
                            torque_gain[3 * m + k] = sol[i][5 * (4 + k) + 4];
                        }
                    }
                break;
            }
            if (it == max_iter || !(worst < INFINITY))
                break;
            /* the step: r + B^T f_step at dd = 0 plus S dd = 0 */
            {
                double dd[6];
                for (i = 0; i < N; ++i) {
                    const int m = first + i;
                    double B[18];
                    const int cols = 4 + extra;
                    part_matrix(points + 3 * m, B);
                    for (j = 0; j < 6; ++j) {
                        double s = 0.0;
                        for (k = 0; k < 3; ++k)
                            s += B[6 * k + j] * sol[i][cols * (4 + k)];
                        r[j] += s / (j < 3 ? 1.0 : length);
                    }
                }
                for (j = 0; j < 6; ++j)
                    dd[j] = -r[j];
                if (!solve_dense(S, dd, 6, 1))
                    break;
                for (i = 0; i < N; ++i) {
                    const int m = first + i;
                    const int cols = 4 + extra;
                    double e[3];
                    part_move(points + 3 * m, dd, e);
                    for (k = 0; k < 3; ++k) {
                        double s = sol[i][cols * (4 + k)];
                        for (l = 0; l < 3; ++l)
                            s += sol[i][cols * (4 + k) + 1 + l] * e[l];
                        f[3 * m + k] += s;
                    }
                    for (k = 0; k < 4; ++k) {
                        double s = sol[i][cols * k];
                        for (l = 0; l < 3; ++l)
                            s += sol[i][cols * k + 1 + l] * e[l];
                        q[4 * m + k] += s;
                    }
                }
                for (j = 0; j < 6; ++j)
                    dc[j] += dd[j];
            }
        }
    }
    return ok_cases;
}
