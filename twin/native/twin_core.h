/*
 * twin_core.h: the compiled solver core of twin (portable C99, libm only).
 *
 * The clamping-force problem of Eq. 13 of the paper, for one fixture and one load:
 *
 *     minimise  phi(x) = sum_i tr(W_p P_i + W_i P_i^-1)
 *     subject to G x = w  and  P_i(x_i) > 0 (every contact strictly inside its cone),
 *
 * with, per contact i, the contact-frame components x_i = (f_z, t_1 .. t_k) (k = 0, 2, 3:
 * frictionless, point, soft contact; size = k + 1 entries), a = mu f_z, rho = |t|,
 * u = a - rho, v = a + rho and, from the eigenvalues of P_i (a k-1 times, u, v),
 *
 *     phi_i = W_p (k+1) a + W_i ((k-1)/a + 1/u + 1/v)     (Eq. 14).
 *
 * Units: x and w are in the objective's force unit (the scenario's force_unit, the paper's
 * kN; moments in that unit times m), phi in the same unit. The core does not care which unit
 * that is, only that x, w, the rows and G agree.
 *
 * Layouts (all arrays row-major, double precision unless said otherwise):
 *     x, g, dx ........ count * size        x[i * size + j]: component j of contact i
 *     blocks .......... count * 6 * size    blocks[(i * 6 + r) * size + j] = (G_i)_{r j},
 *                                           so that (G x)_r = sum_i sum_j (G_i)_{r j} x_{i j}
 *     H, F ............ count * size * size H[(i * size + r) * size + c] = (H_i)_{r c}
 *     w, nu ........... 6                   (force x, y, z; moment x, y, z), object frame
 *
 * Everything the functions need is passed in; there is no global state. Functions that
 * iterate take a twin_workspace, allocated once (twin_workspace_new) for the largest fixture
 * and row count they will see and reused; nothing is allocated while they run. A workspace
 * is not safe to share between threads running at the same time; everything else is.
 *
 * Status codes (twin_info.status and every int return value) follow.
 */
#ifndef TWIN_CORE_H
#define TWIN_CORE_H

#ifdef __cplusplus
extern "C" {
#endif

enum twin_status {
    TWIN_CONVERGED = 0,    /* the stopping test held (see twin_options) */
    TWIN_MAX_ITER = 1,     /* iteration limit reached first; x is the last iterate */
    TWIN_STALLED = 2,      /* no step along Newton's direction decreases the objective in
                              floating point, or none is finite (60 halvings); x is the last
                              iterate */
    TWIN_NOT_INTERIOR = 3, /* the start (or the squeeze) is not strictly inside every cone */
    TWIN_INVALID = 4       /* bad arguments: size not 1, 3 or 4, count < 1, workspace too small,
                              a row's contact out of range, rows unfit for min-peak */
};

/* One fixture: its contacts' wrench bases and the objective's constants. */
typedef struct {
    int count;            /* N, number of contacts (>= 1) */
    int size;             /* k + 1: 1 frictionless, 3 point, 4 soft contact */
    double mu;            /* friction coefficient (> 0) */
    double wp;            /* W_p, weight of tr(P) (> 0) */
    double wi;            /* W_i, weight of tr(P^-1) (> 0) */
    const double *blocks; /* G_i, count * 6 * size (layout above); unused by the kernels */
} twin_fixture;

/* ---- per-contact kernels (over all N contacts of x) ------------------------------------ */

/* phi of Eq. 14 at x; +inf if a contact is not strictly inside its cone (a <= 0 or u <= 0). */
double twin_phi(const twin_fixture *fixture, const double *x);

/* Gradient g (count * size) and Hessian blocks H (count * size * size) of phi at an interior x
 * (closed forms: with d = a^2 - rho^2, g_z = mu (W_p (k+1) - W_i ((k-1)/a^2 + 2 (a^2 + rho^2)
 * / d^2)), g_t = 4 W_i a t / d^2). H loses every digit next to a cone boundary (cancellation
 * in d; condition numbers of 1e15 and more): Newton's method never forms it and uses the
 * factor of its inverse (twin_hessian_factor) instead. */
void twin_gradient_hessian(const twin_fixture *fixture, const double *x, double *g, double *H);

/* F (count * size * size) with H_i^-1 = F_i F_i^T, at an interior x. In the eigen-coordinates
 * (u, v, the tangential directions normal to t) the Hessian of phi_i is T^T K T with
 *     K = W_i [[c + 2/u^3, c], [c, c + 2/v^3]] (+) 4 W_i a / (u v)^2 I_(k-1),  c = (k-1)/(2 a^3),
 * free of cancellation, and F_i = T^-1 chol(K^-1) keeps full relative precision next to a cone
 * boundary. */
void twin_hessian_factor(const twin_fixture *fixture, const double *x, double *F);

/* Largest alpha with x + alpha dx inside every cone (the first positive root of
 * (mu f_z)^2 - |t|^2 along the step, or of mu f_z); +inf if the step never leaves a cone. */
double twin_max_step(const twin_fixture *fixture, const double *x, const double *dx);

/* ---- linear inequality rows ------------------------------------------------------------ */

/* R rows, row r on contact contact[r]:  c_r . x_contact[r] <= d_r + e_r t.
 * c_r has size entries in objective units (the row is in the unit of d_r, e.g. Pa or N of
 * cylinder force: the core only needs it consistent); t is an optional scalar variable. */
typedef struct {
    int count;           /* R (0: no rows) */
    const int *contact;  /* R, 0-based contact index of each row */
    const double *c;     /* R * size, row-major */
    const double *d;     /* R */
    const double *e;     /* R; NULL means all zero */
    double t;            /* the value of t in the rows (the start when t is a variable) */
} twin_rows;

/* ---- workspace --------------------------------------------------------------------------- */

typedef struct twin_workspace twin_workspace;

/* A workspace for fixtures of at most `count` contacts of at most `size` components and at
 * most `rows` rows; NULL if out of memory. */
twin_workspace *twin_workspace_new(int count, int size, int rows);
void twin_workspace_free(twin_workspace *workspace);

/* The rank of G with moments over length_m (W G, W = diag(1, 1, 1, 1/L, 1/L, 1/L): forces and
 * moments made comparable), counting the singular values above rtol times the largest
 * (twin.grasp.grasp_rank's test, rtol 1e-9); the six singular values, descending, into sv
 * (may be NULL). One-sided Jacobi rotations on the rows of W G (in workspace, which must hold
 * the fixture): high relative accuracy, O(N). -1 for a bad fixture, workspace or length. */
int twin_fixture_rank(const twin_fixture *fixture, double length_m, double rtol, double sv[6],
                      twin_workspace *workspace);

/* ---- Newton's method ------------------------------------------------------------------- */

/* What Newton's method minimises on G x = w:
 *     F(x, t) = t_weight * t + sum_i cone_i(x_i) + row_weight * sum_r -log s_r,
 *     s_r = d_r + e_r t - c_r . x_contact[r]  (every s_r > 0),
 * cone_i = phi_i of Eq. 14 (TWIN_CONE_PHI) or the log-det barrier -log det P_i =
 * -(k-1) log a - log u - log v (TWIN_CONE_LOGDET). With no rows this is Eq. 14 itself. */
enum twin_cone_term { TWIN_CONE_PHI = 0, TWIN_CONE_LOGDET = 1 };

/* Stopping: at an iterate whose relative KKT residual (twin_info.kkt) is below tol; or at the
 * end of a step whose Newton decrement lambda^2 / 2 (the decrease of F it predicts) was below
 * decrement_floor times the rounding error of F, computed where G x = w already held. F's
 * rounding error is estimated as DBL_EPSILON times the sum of its terms' magnitudes plus their
 * cancellation: u = a - rho carries an absolute error of about DBL_EPSILON a, which makes
 * W_i / u wrong by DBL_EPSILON W_i a / u^2 (and -log u by DBL_EPSILON a / u, a row's -log s by
 * DBL_EPSILON (|d| + |e t| + sum |c_j x_j|) / s).
 * The second test is what ends a solve next to a cone boundary: there the gradient's own
 * rounding (relative error about DBL_EPSILON a / u) keeps the KKT residual above any fixed tol,
 * while the decrement, invariant to the scaling of the stiff directions, still falls to F's
 * rounding level; the step taken from such a point lands on the optimum to rounding (Newton's
 * quadratic convergence). Once that floor is reached a step is taken as it is (F's change is
 * noise); otherwise Armijo's test decides. */
typedef struct {
    double tol;               /* stop when the relative KKT residual is below tol (1e-11) */
    int max_iter;             /* iteration limit (100) */
    double armijo;            /* Armijo's sufficient-decrease constant (1e-4) */
    double boundary_fraction; /* share of the way to the nearest boundary taken when a full
                                 step leaves a cone or a row (0.5) */
    double feasible_rtol;     /* residual of G x = w, relative to max(|w|, max |G|, max |G| |x|)
                                 (the last: the rounding of G x), below which Armijo applies and
                                 the decrement test is used (1e-9) */
    int max_refinements;      /* rounds of iterative refinement of a step, at most (5) */
    double refine_rtol2;      /* squared relative residual of the KKT system that needs no
                                 refinement (1e-24) */
    double decrement_floor;   /* stop after a step predicting a decrease below this many
                                 times F's rounding error (1, see above) */
    /* optional terms (defaults: none, Eq. 14 alone) */
    int cone_term;              /* enum twin_cone_term */
    const twin_rows *rows;      /* NULL or count 0: no rows */
    double row_weight;          /* weight of the rows' log barrier (> 0 with rows) */
    double t_weight;            /* > 0: t is a variable with this weight; 0: t = rows->t */
} twin_options;

/* The defaults in brackets above. */
void twin_default_options(twin_options *options);

typedef struct {
    int status;        /* enum twin_status */
    int iterations;    /* Newton iterations taken (total over a driver's stages) */
    double phi;        /* phi of Eq. 14 at the final x */
    double objective;  /* F(x, t) of twin_options at the final x (phi without optional terms) */
    double kkt;        /* relative KKT residual at the final x: max(primal, dual) with
                          primal = |w - G x| / max(|w|, max |G|), dual = |P grad F| / |grad F|
                          (P projects onto the null space of G; |grad F| at least
                          sqrt(N) W_p (k+1) mu, the gradient of W_p tr P) */
    double nu[6];      /* multipliers: grad_x F = G^T nu in the least-squares sense at the final
                          x, so nu = d phi* / d w at the optimum of Eq. 14 */
    double t;          /* final t (rows->t when t is not a variable, 0 without rows) */
    double decrement;  /* lambda^2 / 2 of the last Newton step computed (the Newton decrement;
                          an estimate of F(x) - F* once G x = w holds) */
} twin_info;

/* Per-iterate record: after iteration j (1-based, j <= capacity) x[(j-1) * count * size ...]
 * holds the iterate, step[j-1] the step length alpha taken to reach it and phi[j-1] its phi
 * (Eq. 14). */
typedef struct {
    int capacity;
    double *x;     /* capacity * count * size */
    double *step;  /* capacity */
    double *phi;   /* capacity */
} twin_trace;

/* Newton's method from x (strictly inside every cone, and every row; G x = w not needed: an
 * infeasible start is restored to equilibrium by full steps, and a cut step shrinks the
 * residual by 1 - alpha). Each step solves the equality-constrained KKT system with the
 * block-diagonal Hessian H as a least-squares problem in z, dx = F z, H^-1 = F F^T
 * (twin_hessian_factor; with rows F L^-T, L L^T = I + Z Z^T, Z = F^T U, U's columns
 * sqrt(row_weight) c_r / s_r), through the Householder QR of (G F)^T (N size x 6), with rounds
 * of iterative refinement on the residual of that system; with t a variable the same QR solves
 * for the coupling column and dt follows from the scalar equation. The step is cut to
 * boundary_fraction of the way to the nearest boundary if a full one leaves a cone or a row
 * (a row's limit is exact: it is linear), then halved until Armijo's decrease holds (once
 * G x = w). x is overwritten with the last iterate. trace may be NULL. Returns info->status. */
int twin_newton(const twin_fixture *fixture, const double w[6], double *x,
                const twin_options *options, twin_info *info, twin_workspace *workspace,
                twin_trace *trace);

/* ---- starts ------------------------------------------------------------------------------ */

/* A strictly feasible start x = x_p + beta x_c for the load w: x_p = G^+ w (least norm, by the
 * QR of G^T), the squeeze x_c (G x_c = 0, strictly inside every cone) added with beta twice the
 * smallest value that puts every contact inside (the cone margin is concave in beta with a
 * positive limiting slope, so it is positive there), plus 1e-6 max |x_p|; at least the squeeze
 * at phi's own force scale, max |beta x_c| = sqrt(W_i / W_p) / mu (so a zero load starts inside). Returns TWIN_CONVERGED,
 * or TWIN_NOT_INTERIOR if the squeeze is not strictly inside every cone. */
int twin_closure_start(const twin_fixture *fixture, const double *squeeze, const double w[6],
                       double *x, twin_workspace *workspace);

/* The fixture's squeeze x_c (G x_c = 0, strictly inside every cone) in closed form: the unit
 * normal squeeze e (every f_z = 1, no tangential force) less its least-norm correction onto
 * G x = 0 (moments weighted by 1 / R, R the contacts' mean lever arm |r_i x z_i|; the
 * pseudo-inverse of the 6 x 6 Gram matrix, eigenvalues below 1e-12 of the largest dropped;
 * two rounds of refinement), first within the normal columns alone (a pure normal squeeze),
 * then with the tangential columns too. The first candidate with |G x_c| <=
 * TWIN_SQUEEZE_NULL_RTOL max |G| |x_c| sqrt(N) and every cone margin mu f_z - |t| above
 * TWIN_SQUEEZE_INSIDE_RTOL max |x_c| is written to squeeze (count * size), scaled to
 * max |x_c| = 1 (twin.closure.squeeze_force). TWIN_NOT_INTERIOR if neither is (the fixture
 * may still close: a cone program decides), TWIN_INVALID for a bad fixture or workspace. */
#define TWIN_SQUEEZE_NULL_RTOL 1e-12
#define TWIN_SQUEEZE_INSIDE_RTOL 1e-6
int twin_squeeze(const twin_fixture *fixture, double *squeeze, twin_workspace *workspace);

/* ---- the cold solve ---------------------------------------------------------------------- */

enum twin_cold_status {
    TWIN_COLD_SOLVED = 0,        /* Newton ran: info holds its outcome, x its last iterate */
    TWIN_COLD_NO_SQUEEZE = 1,    /* no closed-form squeeze (twin_squeeze): a cone program must
                                    decide whether the fixture closes and where to start */
    TWIN_COLD_WEAK_SQUEEZE = 2,  /* a squeeze (written) whose smallest cone margin is below
                                    weak times its largest force: the start would be huge, the
                                    caller starts from the load's own cone program */
    TWIN_COLD_INVALID = 3        /* bad fixture or workspace */
};

/* twin.solve(problem)'s default path in one call: the squeeze (twin_squeeze into squeeze,
 * count * size; known != 0: squeeze holds it already), the closure start x0 from it
 * (twin_closure_start, count * size) and Newton's method from there (twin_newton, options,
 * info and trace as there) into x (count * size). Returns an enum twin_cold_status; x and info
 * are written only for TWIN_COLD_SOLVED. */
int twin_solve_cold(const twin_fixture *fixture, const double w[6], double *squeeze, int known,
                    double weak, double *x0, double *x, const twin_options *options,
                    twin_info *info, twin_workspace *workspace, twin_trace *trace);

/* ---- barrier drivers (rows) -------------------------------------------------------------- */

/* Both drivers follow a barrier path on the Newton machinery above, from x strictly inside
 * every cone (G x = w not needed), and return with status, total iterations, phi, kkt, nu and t
 * in info, and each row's slack s_r = d_r + e_r t - c_r . x in slack (R values, >= 0).
 *
 * twin_solve_limited: the Eq. 14 optimum subject to the rows at t = rows->t,
 *     min phi(x)  s.t.  G x = w, cones, c_r . x <= d_r + e_r t,
 * from x strictly inside the rows too (else TWIN_NOT_INTERIOR), by minimising
 * phi + mu_b sum_r -log s_r for mu_b -> 0: mu_b starts where x is best centred (the mu that
 * minimises |P (grad phi + mu sum_r c_r / s_r)|, P the projector onto G's null space, when it
 * accounts for 90 % of |P grad phi|: a start near the path), else at phi(x) / (10 R); each stage,
 * started from the previous one's answer, divides it by `shrink` (and caps it at a tenth of
 * phi / R). At a centred point phi(x) - phi* <= mu_b R (the multipliers mu_b / s_r are dual
 * feasible), so the path ends with a stage at mu_b R = gap_rtol |phi|. It ends earlier if the
 * next stage would bring a row's slack (which shrinks like mu_b where the row is active) within
 * 16 times its rounding error DBL_EPSILON (|d_r| + |e_r t| + sum |c_rj x_j|), below which the
 * barrier cannot be followed in double precision (there the barrier's gradient mu_b c_r / s_r
 * carries a relative rounding of DBL_EPSILON |c_r . x| / s_r, which keeps the stage's KKT
 * residual at 1e-6 or so however well x is centred).
 * With `finish` set, the finish (twin_polish_limited) ends it: once a stage is centred with
 * mu_b R <= 1e-3 |phi| (and again at 1e-7), the rows whose relative slack s_r / size_r is below
 * min(sqrt(mu_b / |phi|), 0.1) (on the path an active row's is about mu_b / (lambda_r size_r),
 * a free row's of order one) are held as equalities and Newton's method solves the
 * equality-constrained problem to rounding (2 to 5 steps); its answer is the driver's when it
 * satisfies the KKT conditions (every multiplier >= 0, every other row strictly held, every
 * cone strictly inside), else the path goes on as without a finish and the finish is tried
 * again at the next gap and at the path's end. A
 * start already on the boundary of some rows (relative slack below 1e-8: an answer, or one for
 * nearby rows) is finished directly, with those rows held, and the path runs only if that
 * fails (a restart from an answer takes 0 iterations).
 * info->objective = phi; info->kkt is, after a finish, the relative KKT residual of the limited
 * problem itself: max(primal, |grad phi + sum lambda_r c_r - G^T nu| / |grad phi|, lambda_r s_r
 * / |phi|) (about 1e-13); without one, the larger of the last stage's relative KKT residual and
 * the gap mu_b R / |phi|.
 *
 * twin_solve_min_peak: the least t with a force inside every cone and every row, then the
 * Eq. 14 optimum among those forces within 1 + t_rtol of it:
 *     t* = min t  s.t.  G x = w, cones, c_r . x <= d_r + e_r t     (every e_r >= 0, one > 0),
 * by minimising t / mu_b - sum_i log det P_i - sum_r log s_r for mu_b -> 0 (the log-det barrier
 * of the cones, not phi: its parameter nu = N (k+1) + R bounds the gap, t - t* <= mu_b nu at a
 * centred point, and the path ends with a stage at mu_b nu = t_rtol |t| / 2). Rows with e_r = 0
 * must hold strictly at the start (else TWIN_NOT_INTERIOR); t starts where every other row
 * holds with a margin, so no phase I is needed, and mu_b where d/dt of the barrier problem
 * vanishes there. Then t_final = t + t_rtol |t| / 2 (so t* < t_final <= t* (1 + t_rtol) up to
 * the centring error) and, with `tie_break` set, twin_solve_limited with the rows at t_final
 * from the last point, which holds them strictly. info->t = t_final, info->objective = t_final,
 * phi and kkt are those of the tie-breaker; slack is relative to t_final. Without `tie_break`,
 * x is the path's last point (strictly inside the rows at t_final, its phi in info->phi, the
 * t-stage's kkt): for a caller that breaks the ties itself, e.g. at another headroom.
 * TWIN_INVALID if an e_r < 0 or none > 0. */
typedef struct {
    twin_options newton;  /* every stage's Newton options (tol for the last stage) */
    double stage_tol;     /* KKT tolerance of the stages before the last (1e-6) */
    double shrink;        /* mu_b of the next stage = mu_b / shrink (30) */
    double gap_rtol;      /* twin_solve_limited: stop at mu_b R <= gap_rtol |phi| (1e-10) */
    double t_rtol;        /* twin_solve_min_peak: eps_t, t_final <= t* (1 + t_rtol) (1e-9) */
    int max_stages;       /* per path (60) */
    int tie_break;        /* twin_solve_min_peak: run the Eq. 14 tie-breaker (1) */
    int finish;           /* twin_solve_limited: the active-set finish after the path (1) */
    /* twin_solve_min_peak's warm start from a point of an earlier path (a loose solve, or the
     * answer for nearby rows): mu_b of the first stage (> 0; 0: where d/dt of the barrier
     * problem vanishes) and t's start above the rows' least t, relative (> 0; 0: 10 % of
     * their spread or size) (0, 0) */
    double start_weight;
    double start_margin;
} twin_barrier_options;

/* The defaults in brackets above (newton: twin_default_options). */
void twin_default_barrier_options(twin_barrier_options *options);

int twin_solve_limited(const twin_fixture *fixture, const double w[6], const twin_rows *rows,
                       double *x, const twin_barrier_options *options, twin_info *info,
                       double *slack, twin_workspace *workspace);

int twin_solve_min_peak(const twin_fixture *fixture, const double w[6], const twin_rows *rows,
                        double *x, const twin_barrier_options *options, twin_info *info,
                        double *slack, twin_workspace *workspace);

/* The active-set finish of the limited problem (min phi s.t. G x = w, cones, rows at rows->t):
 * Newton's method with the rows marked in `active` (R ints, nonzero: held) as equalities
 * c_r . x = d_r + e_r t - h_r, h_r = 16 DBL_EPSILON (|d_r| + |e_r t| + sum |c_rj x_j|) (a few
 * roundings inside, so every slack stays >= 0), from x strictly inside every cone (G x = w and
 * the held rows need not hold: the first step restores them). Each step takes every held row
 * out of the factor F_i of contact i (F_i <- F_i (I - z z^T / |z|^2), z = F_i^T c_r) and solves
 * the same least-squares KKT system as twin_newton with the projected factors. A primal
 * active-set method: a free row the step would cross is held from then on (the step stops
 * short of it), a held row whose multiplier comes out negative is freed (8 changes at most).
 * The answer satisfies the KKT conditions of the limited problem: G x = w, stationarity
 * grad phi + sum_r lambda_r c_r = G^T nu with every lambda_r >= 0 (to 1e-8 |grad phi| / |c_r|),
 * lambda_r = 0 on free rows, every row and cone strictly held. Returns TWIN_CONVERGED with info
 * as twin_solve_limited's after a finish; otherwise TWIN_STALLED with x unchanged (the active
 * set did not settle, the held rows are dependent, or G x = w cannot hold on them). `active`
 * gets the rows held at the end, multipliers (R doubles, may be NULL) lambda_r (0 on free rows),
 * slack every s_r. For a warm start: the answer for nearby rows (e.g. the capacity at a pose a
 * little away) and its active set give the new optimum in 2 to 4 steps. options: tol is unused,
 * max_iter (capped at 30), armijo, boundary_fraction, feasible_rtol, max_refinements,
 * refine_rtol2 and decrement_floor apply. */
int twin_polish_limited(const twin_fixture *fixture, const double w[6], const twin_rows *rows,
                        double *x, const twin_options *options, twin_info *info, double *slack,
                        int *active, double *multipliers, twin_workspace *workspace);

#ifdef __cplusplus
}
#endif

#endif /* TWIN_CORE_H */
