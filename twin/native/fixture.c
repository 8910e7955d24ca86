/* fixture.c: G x, the QR of G^T and of (G F)^T, and the rank of G, from the blocks G_i. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "fixture.h"
#include "linalg.h"
#include "workspace.h"

void fixture_wrench(const twin_fixture *fx, const double *x, double out[6])
{
    int i, r, j, s = fx->size;
    for (r = 0; r < 6; r++)
        out[r] = 0.0;
    for (i = 0; i < fx->count; i++) {
        const double *b = fx->blocks + (long)i * 6 * s, *xi = x + (long)i * s;
        for (r = 0; r < 6; r++)
            for (j = 0; j < s; j++)
                out[r] += b[r * s + j] * xi[j];
    }
}

double fixture_range_qr(const twin_fixture *fx, double *GQ, double *tau)
{
    int i, r, j, s = fx->size, m = fx->count * fx->size;
    double gmax = 0.0;
    for (i = 0; i < fx->count; i++)
        for (r = 0; r < 6; r++)
            for (j = 0; j < s; j++) {
                double value = fx->blocks[((long)i * 6 + r) * s + j];
                GQ[(long)r * m + (long)i * s + j] = value;
                if (fabs(value) > gmax)
                    gmax = fabs(value);
            }
    linalg_qr(GQ, m, 6, tau);
    return gmax;
}

void fixture_step_qr(const twin_fixture *fx, const double *F, double *GF, double *A,
                     double *tau)
{
    int s = fx->size, m = fx->count * fx->size, i, q, j, l;
    for (i = 0; i < fx->count; i++) {
        const double *b = fx->blocks + (long)i * 6 * s, *Fi = F + (long)i * s * s;
        for (q = 0; q < 6; q++)
            for (l = 0; l < s; l++) {
                double acc = 0.0;
                for (j = 0; j < s; j++)
                    acc += b[q * s + j] * Fi[j * s + l];
                GF[(long)q * m + (long)i * s + l] = acc;
            }
    }
    memcpy(A, GF, (size_t)6 * m * sizeof *A);
    linalg_qr(A, m, 6, tau);
}

int twin_fixture_rank(const twin_fixture *fx, double length_m, double rtol, double sv[6],
                      twin_workspace *ws)
{
    int s = fx->size, m, i, r, j, p, q, sweep, rank = 0;
    double *A, norm[6], largest = 0.0;
    if (workspace_check(ws, fx, NULL) != TWIN_CONVERGED || !(length_m > 0.0))
        return -1;
    m = fx->count * s;
    A = ws->GQ; /* column r (m values): row r of W G, moments over the reference length */
    for (i = 0; i < fx->count; i++)
        for (r = 0; r < 6; r++)
            for (j = 0; j < s; j++)
                A[(long)r * m + (long)i * s + j] =
                    fx->blocks[((long)i * 6 + r) * s + j] / (r < 3 ? 1.0 : length_m);
    /* one-sided Jacobi (Hestenes): rotate pairs of columns until every pair is orthogonal to
     * rounding; the singular values of W G are then the columns' norms, to high relative
     * accuracy (a rank decision at rtol 1e-9 needs it: the Gram matrix would square it) */
    for (sweep = 0; sweep < 40; sweep++) {
        int rotated = 0;
        for (p = 0; p < 5; p++)
            for (q = p + 1; q < 6; q++) {
                double *a = A + (long)p * m, *b = A + (long)q * m;
                double alpha = linalg_dot(a, a, m), beta = linalg_dot(b, b, m);
                double gamma = linalg_dot(a, b, m), zeta, t, c, sn;
                if (!(fabs(gamma) > DBL_EPSILON * sqrt(alpha * beta)))
                    continue;
                rotated = 1;
                zeta = (beta - alpha) / (2.0 * gamma);
                t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                c = 1.0 / sqrt(1.0 + t * t);
                sn = c * t;
                for (j = 0; j < m; j++) {
                    double aj = a[j], bj = b[j];
                    a[j] = c * aj - sn * bj;
                    b[j] = sn * aj + c * bj;
                }
            }
        if (!rotated)
            break;
    }
    for (r = 0; r < 6; r++) {
        norm[r] = sqrt(linalg_dot(A + (long)r * m, A + (long)r * m, m));
        largest = fmax(largest, norm[r]);
    }
    for (r = 0; r < 6; r++) { /* descending, by selection: six values */
        int best = r;
        double swap;
        for (p = r + 1; p < 6; p++)
            if (norm[p] > norm[best])
                best = p;
        swap = norm[r];
        norm[r] = norm[best];
        norm[best] = swap;
        if (sv != NULL)
            sv[r] = norm[r];
        if (largest > 0.0 && norm[r] > rtol * largest)
            rank++;
    }
    return rank;
}
