/* start.c: the closed-form starts (twin_core.h): the fixture's squeeze x_c, the strictly
 * feasible start x_p + beta x_c, and the cold solve (squeeze, start and Newton in one call). */
#include <math.h>
#include <stddef.h>

#include "fixture.h"
#include "linalg.h"
#include "workspace.h"

int twin_closure_start(const twin_fixture *fx, const double *squeeze, const double w[6],
                       double *x, twin_workspace *ws)
{
    int s = fx->size, m, i, r, j, status = workspace_check(ws, fx, NULL);
    double crossing_max = -INFINITY, xp_max = 0.0, xc_max = 0.0, beta, mu = fx->mu;
    if (status != TWIN_CONVERGED)
        return status;
    m = fx->count * s;
    /* x_p = G^+ w = Q R^-T w with G^T = Q R */
    fixture_range_qr(fx, ws->GQ, ws->gtau);
    for (j = 0; j < m; j++)
        x[j] = 0.0;
    for (r = 0; r < 6; r++)
        x[r] = w[r];
    linalg_solve_rt(ws->GQ, m, 6, x);
    linalg_apply_q(ws->GQ, m, 6, ws->gtau, x);

    /* per contact, (mu (n_p + b n_c))^2 - |t_p + b t_c|^2 = qa b^2 + qb b + qc with qa > 0:
     * the contact is inside for b above its larger root (and above -n_p / n_c) */
    for (i = 0; i < fx->count; i++) {
        const double *xp = x + (long)i * s, *xc = squeeze + (long)i * s;
        double tc2 = 0.0, tpc = 0.0, tp2 = 0.0, qa, qb, qc, disc, root, crossing;
        for (j = 1; j < s; j++) {
            tc2 += xc[j] * xc[j];
            tpc += xp[j] * xc[j];
            tp2 += xp[j] * xp[j];
        }
        qa = (mu * xc[0]) * (mu * xc[0]) - tc2;
        if (!(xc[0] > 0.0 && qa > 0.0))
            return TWIN_NOT_INTERIOR;
        qb = 2.0 * (mu * mu * xp[0] * xc[0] - tpc);
        qc = (mu * xp[0]) * (mu * xp[0]) - tp2;
        disc = qb * qb - 4.0 * qa * qc;
        if (disc < 0.0)
            root = -INFINITY;
        else if (qb > 0.0)
            root = 2.0 * qc / (-qb - sqrt(disc));
        else
            root = (-qb + sqrt(disc)) / (2.0 * qa);
        crossing = fmax(root, -xp[0] / xc[0]);
        if (crossing > crossing_max)
            crossing_max = crossing;
        for (j = 0; j < s; j++)
            if (fabs(xp[j]) > xp_max)
                xp_max = fabs(xp[j]);
    }
    beta = 2.0 * fmax(crossing_max, 0.0) + 1e-6 * xp_max;
    /* no load (or one the least-norm force alone holds with room to spare): at least the
     * squeeze at phi's own scale, where W_p a and W_i / a balance (a = mu f_z ~ sqrt(W_i/W_p)) */
    for (j = 0; j < m; j++)
        if (fabs(squeeze[j]) > xc_max)
            xc_max = fabs(squeeze[j]);
    beta = fmax(beta, sqrt(fx->wi / fx->wp) / (mu * xc_max));
    for (j = 0; j < m; j++)
        x[j] += beta * squeeze[j];
    return TWIN_CONVERGED;
}

/* ---- the squeeze and the cold solve --------------------------------------------------- */

/* The eigen-decomposition S = V diag(values) V^T of a symmetric 6 x 6 S (row-major,
 * destroyed) by cyclic Jacobi rotations: V's columns are the eigenvectors (row-major). */
static void jacobi_eigen6(double S[36], double values[6], double V[36])
{
    int sweep, p, q, k;
    for (p = 0; p < 36; p++)
        V[p] = (p % 7 == 0) ? 1.0 : 0.0;
    for (sweep = 0; sweep < 50; sweep++) {
        double off = 0.0, diag = 0.0;
        for (p = 0; p < 6; p++) {
            diag += S[p * 7] * S[p * 7];
            for (q = p + 1; q < 6; q++)
                off += S[p * 6 + q] * S[p * 6 + q];
        }
        if (off <= 1e-36 * diag)
            break;
        for (p = 0; p < 5; p++)
            for (q = p + 1; q < 6; q++) {
                double apq = S[p * 6 + q], theta, t, c, s;
                if (apq == 0.0)
                    continue;
                theta = (S[q * 7] - S[p * 7]) / (2.0 * apq);
                t = fabs(theta) > 1e150 ? 0.5 / theta
                                         : (theta >= 0.0 ? 1.0 : -1.0) /
                                               (fabs(theta) + sqrt(theta * theta + 1.0));
                c = 1.0 / sqrt(t * t + 1.0);
                s = t * c;
                for (k = 0; k < 6; k++) { /* columns p, q of S J */
                    double skp = S[k * 6 + p], skq = S[k * 6 + q];
                    S[k * 6 + p] = c * skp - s * skq;
                    S[k * 6 + q] = s * skp + c * skq;
                }
                for (k = 0; k < 6; k++) { /* rows p, q of J^T (S J) */
                    double spk = S[p * 6 + k], sqk = S[q * 6 + k];
                    S[p * 6 + k] = c * spk - s * sqk;
                    S[q * 6 + k] = s * spk + c * sqk;
                }
                for (k = 0; k < 6; k++) {
                    double vkp = V[k * 6 + p], vkq = V[k * 6 + q];
                    V[k * 6 + p] = c * vkp - s * vkq;
                    V[k * 6 + q] = s * vkp + c * vkq;
                }
            }
    }
    for (p = 0; p < 6; p++)
        values[p] = S[p * 7];
}

/* mu f_z - |t| of one contact (the smallest eigenvalue of P_i) */
static double cone_margin_of(const double *xi, int s, double mu)
{
    double t2 = 0.0;
    int j;
    for (j = 1; j < s; j++)
        t2 += xi[j] * xi[j];
    return mu * xi[0] - sqrt(t2);
}

/* G x = 0 to rounding and every contact strictly inside its cone (twin.feasibility's test) */
static int is_squeeze(const twin_fixture *fx, const double *x)
{
    int i, j, s = fx->size, m = fx->count * fx->size;
    double largest = 0.0, norm2 = 0.0, gmax = 0.0, wrench[6], residual2 = 0.0;
    for (j = 0; j < m; j++) {
        largest = fmax(largest, fabs(x[j]));
        norm2 += x[j] * x[j];
    }
    if (!(largest > 0.0) || !isfinite(largest))
        return 0;
    for (j = 0; j < 6 * m; j++)
        gmax = fmax(gmax, fabs(fx->blocks[j]));
    fixture_wrench(fx, x, wrench);
    for (j = 0; j < 6; j++)
        residual2 += wrench[j] * wrench[j];
    if (sqrt(residual2) > TWIN_SQUEEZE_NULL_RTOL * gmax * sqrt(norm2) * sqrt((double)fx->count))
        return 0;
    for (i = 0; i < fx->count; i++)
        if (!(cone_margin_of(x + (long)i * s, s, fx->mu) > TWIN_SQUEEZE_INSIDE_RTOL * largest))
            return 0;
    return 1;
}

int twin_squeeze(const twin_fixture *fx, double *squeeze, twin_workspace *ws)
{
    int i, j, r, k, pass, s = fx->size, m, status = workspace_check(ws, fx, NULL);
    double radius = 0.0, weight[6], *M = NULL, *flat = NULL, *dx = NULL;
    if (status != TWIN_CONVERGED)
        return status;
    m = fx->count * s;
    M = ws->GF;  /* 6 m: the weighted G of the pass's columns, row-major 6 x (count c) */
    flat = ws->dx;
    dx = ws->dx1;
    /* moments count as the force at the contacts' mean lever arm |r x z| */
    for (i = 0; i < fx->count; i++) {
        const double *b = fx->blocks + (long)i * 6 * s;
        radius += sqrt(b[3 * s] * b[3 * s] + b[4 * s] * b[4 * s] + b[5 * s] * b[5 * s]);
    }
    radius /= fx->count;
    if (!(radius > 0.0))
        radius = 1.0;
    for (r = 0; r < 6; r++)
        weight[r] = r < 3 ? 1.0 : 1.0 / radius;
    for (pass = 0; pass < 2; pass++) {
        int c = pass == 0 ? 1 : s, n = fx->count * c;
        double S[36], values[6], V[36], inverse[36], vmax = 0.0;
        for (r = 0; r < 6; r++)
            for (i = 0; i < fx->count; i++)
                for (j = 0; j < c; j++)
                    M[(long)r * n + (long)i * c + j] =
                        weight[r] * fx->blocks[((long)i * 6 + r) * s + j];
        for (r = 0; r < 6; r++)
            for (k = r; k < 6; k++) {
                S[r * 6 + k] = linalg_dot(M + (long)r * n, M + (long)k * n, n);
                S[k * 6 + r] = S[r * 6 + k];
            }
        jacobi_eigen6(S, values, V);
        for (k = 0; k < 6; k++)
            vmax = fmax(vmax, values[k]);
        /* the pseudo-inverse of M M^T: eigenvalues below 1e-12 of the largest are rank lost */
        for (j = 0; j < 36; j++)
            inverse[j] = 0.0;
        for (k = 0; k < 6; k++)
            if (values[k] > 1e-12 * vmax)
                for (r = 0; r < 6; r++)
                    for (j = 0; j < 6; j++)
                        inverse[r * 6 + j] += V[r * 6 + k] * V[j * 6 + k] / values[k];
        /* the unit normal squeeze less its least-norm correction onto G x = 0, two rounds of
         * refinement (the Gram matrix squares the condition number) */
        for (j = 0; j < n; j++) {
            flat[j] = (j % c == 0) ? 1.0 : 0.0;
            dx[j] = 0.0;
        }
        for (k = 0; k < 2; k++) {
            double y[6], z[6];
            for (r = 0; r < 6; r++) {
                y[r] = 0.0;
                for (j = 0; j < n; j++)
                    y[r] += M[(long)r * n + j] * (flat[j] - dx[j]);
            }
            for (r = 0; r < 6; r++) {
                z[r] = 0.0;
                for (j = 0; j < 6; j++)
                    z[r] += inverse[r * 6 + j] * y[j];
            }
            for (j = 0; j < n; j++)
                for (r = 0; r < 6; r++)
                    dx[j] += M[(long)r * n + j] * z[r];
        }
        for (i = 0; i < fx->count; i++)
            for (j = 0; j < s; j++)
                squeeze[(long)i * s + j] =
                    j < c ? flat[(long)i * c + j] - dx[(long)i * c + j] : 0.0;
        if (is_squeeze(fx, squeeze)) {
            double largest = 0.0;
            for (j = 0; j < m; j++)
                largest = fmax(largest, fabs(squeeze[j]));
            for (j = 0; j < m; j++)
                squeeze[j] /= largest;
            return TWIN_CONVERGED;
        }
        if (s == 1)
            break;
    }
    return TWIN_NOT_INTERIOR;
}

int twin_solve_cold(const twin_fixture *fx, const double w[6], double *squeeze, int known,
                    double weak, double *x0, double *x, const twin_options *options,
                    twin_info *info, twin_workspace *ws, twin_trace *trace)
{
    int i, j, s = fx->size, m;
    double largest = 0.0, least = INFINITY;
    if (workspace_check(ws, fx, NULL) != TWIN_CONVERGED)
        return TWIN_COLD_INVALID;
    m = fx->count * s;
    if (!known && twin_squeeze(fx, squeeze, ws) != TWIN_CONVERGED)
        return TWIN_COLD_NO_SQUEEZE;
    for (i = 0; i < fx->count; i++)
        least = fmin(least, cone_margin_of(squeeze + (long)i * s, s, fx->mu));
    for (j = 0; j < m; j++)
        largest = fmax(largest, fabs(squeeze[j]));
    if (!(least >= weak * largest))
        return TWIN_COLD_WEAK_SQUEEZE;
    if (twin_closure_start(fx, squeeze, w, x0, ws) != TWIN_CONVERGED)
        return TWIN_COLD_NO_SQUEEZE;
    for (j = 0; j < m; j++)
        x[j] = x0[j];
    twin_newton(fx, w, x, options, info, ws, trace);
    return TWIN_COLD_SOLVED;
}
