/*
 * The optimizer FMU's step (twin/fmu/core.py, in C): clamp forces of Eq. 14
 * for the wrench inputs plus the motion load, and the cylinder pressures.
 *
 *   1. w = wrench inputs + w_motion (fmu_loads.c, with the checks of every parameter
 *      and input);
 *   2. twin_newton warm-started from the previous step's x; from cold (or when the warm
 *      start does not converge) from twin_closure_start plus the squeeze's own optimum
 *      beta* x_c (so a tiny load starts near its optimum); a fixture without force
 *      closure starts at equal normal forces and Newton restores equilibrium itself;
 *   3. objective_kind 1 or 2 (paper-limited, min-pressure): the chain of objectives.c
 *      (twin_solve_objective) from this step's Eq. 14 answer (warm from the last step's
 *      forces), its capacity settled at the answer's own arm poses; min_supply_pressure = t*
 *      p_ref of its min-pressure part (with compute_capacity, under objective_kind 0 too:
 *      twin_least_pressure from the Eq. 14 answer);
 *   4. with compute_capacity, the worst-direction margin (twin_margin_settled) of the
 *      published forces, warm-started from the previous step's direction;
 *   5. forces, normal forces, cone margins, phi; the arm statics (arm.c) for the
 *      arms' apparent gravity g - a.
 *
 * objective_kind 3 (hold) solves nothing: the hold setpoints baked at build time
 * (twin/setpoints/fmu.py) at the roll angle read off gravity_dir, their forces in the forward
 * twin, phi there; the pressure outputs are the setpoints.
 *
 * This is the call order of docs/objectives.md ("For the native FMU") and the Python API's
 * (twin.objectives.solve_objective, capacity_report, disturbance_margin): the same C code.
 * Never NaN, never an error: a non-finite input or an invalid parameter (status 2), a
 * load out of range (status 2) or one that cannot be held (status 3; under paper-limited also
 * a load the arms cannot hold at the supply) sets feasible = 0,
 * keeps the last good outputs and returns a warning; so does an arm outside its limits
 * (pressures_within_limits false). Messages are logged at every change of status, and of
 * cause within a status.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"
#include "objectives.h"
#include "twin_core.h"

/* one settled answer's arrays (objectives.h) */
typedef struct answer_arrays {
    double x[TWIN_FMU_X], q_map[TWIN_FMU_COUNT * 4], q[TWIN_FMU_COUNT * 4];
} answer_arrays;

typedef struct work {
    twin_workspace *workspace;
    twin_objective_work *objective;
    twin_fixture fixture;
    twin_options options;
    twin_barrier_options barrier;
    twin_margin_options margin;
    twin_hardware hardware;
    twin_arm arms[TWIN_FMU_COUNT];
    double start[TWIN_FMU_X];
    answer_arrays least, answer, ray;
    char text[1024];
    char why[384];
} work;

static const unsigned TOTAL[6] = {FMU_VR_TOTAL_WRENCH_FX, FMU_VR_TOTAL_WRENCH_FY,
                                  FMU_VR_TOTAL_WRENCH_FZ, FMU_VR_TOTAL_WRENCH_MX,
                                  FMU_VR_TOTAL_WRENCH_MY, FMU_VR_TOTAL_WRENCH_MZ};
#define WORK(inst) ((work *)(inst)->work)

int fmu_model_new(fmu_instance *inst)
{
    work *w = (work *)calloc(1, sizeof *w);
    if (!w)
        return 1;
    w->workspace = twin_workspace_new(TWIN_FMU_COUNT, TWIN_FMU_SIZE, 0);
    w->objective = twin_objective_work_new(TWIN_FMU_COUNT, TWIN_FMU_SIZE);
    if (!w->workspace || !w->objective) {
        twin_workspace_free(w->workspace);
        twin_objective_work_free(w->objective);
        free(w);
        return 1;
    }
    memcpy(w->arms, twin_fmu_arms, sizeof w->arms);
    w->fixture.count = TWIN_FMU_COUNT;
    w->fixture.size = TWIN_FMU_SIZE;
    w->fixture.blocks = twin_fmu_blocks;
    twin_default_options(&w->options);
    twin_default_barrier_options(&w->barrier);
    twin_margin_default_options(&w->margin);
    w->hardware.count = TWIN_FMU_COUNT;
    w->hardware.size = TWIN_FMU_SIZE;
    w->hardware.normals = twin_fmu_normals;
    w->hardware.tangents = twin_fmu_tangents;
    w->hardware.scale = twin_fmu_scale;
    w->hardware.arms = w->arms;
    inst->work = w;
    fmu_model_reset(inst);
    return 0;
}

void fmu_model_free(fmu_instance *inst)
{
    work *w = WORK(inst);
    if (!w)
        return;
    twin_workspace_free(w->workspace);
    twin_objective_work_free(w->objective);
    free(w);
    inst->work = NULL;
}

void fmu_model_reset(fmu_instance *inst)
{
    memset(&inst->s.model, 0, sizeof inst->s.model);
    inst->s.model.status = TWIN_FMU_STATUS_OK;
}

static int flag(int x) { return x == 0 || x == 1; }

static int finite_all(const double *x, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

int fmu_model_state_valid(const fmu_model_state *m)
{
    return flag(m->have_x) && flag(m->have_q) && flag(m->have_last) && flag(m->have_direction)
           && m->status >= TWIN_FMU_STATUS_OK && m->status <= TWIN_FMU_STATUS_ERROR
           && (m->result == FMU_OK || m->result == FMU_WARNING)
           && (!m->have_x || finite_all(m->x, TWIN_FMU_X))
           && (!m->have_q || finite_all(&m->q[0][0], 4 * TWIN_FMU_COUNT))
           && (!m->have_direction || finite_all(m->direction, 6));
}

/* --- the solve ------------------------------------------------------------------------ */

static double norm3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

static double margin(const double *xi, double mu)
{
    double t = 0.0;
    int j;
    for (j = 1; j < TWIN_FMU_SIZE; ++j)
        t += xi[j] * xi[j];
    return mu * xi[0] - sqrt(t);
}

static int interior(const double *x, double mu)
{
    int i;
    for (i = 0; i < TWIN_FMU_COUNT; ++i)
        if (!(x[i * TWIN_FMU_SIZE] > 0.0 && margin(x + i * TWIN_FMU_SIZE, mu) > 0.0))
            return 0;
    return 1;
}

/* beta* minimising phi(beta x_c) = beta A + B / beta: the squeeze's own optimum */
static double squeeze_optimum(double mu, double wp, double wi)
{
    const int k = TWIN_FMU_SIZE - 1;
    double A = 0.0, B = 0.0;
    int i;
    for (i = 0; i < TWIN_FMU_COUNT; ++i) {
        const double *xc = twin_fmu_squeeze + i * TWIN_FMU_SIZE;
        const double a = mu * xc[0], rho = a - margin(xc, mu);
        A += wp * (k + 1) * a;
        B += wi * ((k - 1) / a + 1.0 / (a - rho) + 1.0 / (a + rho));
    }
    return sqrt(B / A);
}

/* ||G x - w|| [N] with moments divided by the reference length */
static double residual_N(const double *x, const double *w_obj)
{
    double r[6], total = 0.0;
    int row, i, j;
    for (row = 0; row < 6; ++row)
        r[row] = -w_obj[row];
    for (i = 0; i < TWIN_FMU_COUNT; ++i)
        for (row = 0; row < 6; ++row)
            for (j = 0; j < TWIN_FMU_SIZE; ++j)
                r[row] += twin_fmu_blocks[(i * 6 + row) * TWIN_FMU_SIZE + j]
                          * x[i * TWIN_FMU_SIZE + j];
    for (row = 0; row < 6; ++row) {
        const double e = r[row] * twin_fmu_scale / (row < 3 ? 1.0 : twin_fmu_reference_length);
        total += e * e;
    }
    return sqrt(total);
}

static double load_norm_N(const double w[6])
{
    double total = 0.0;
    int j;
    for (j = 0; j < 6; ++j) {
        const double e = w[j] / (j < 3 ? 1.0 : twin_fmu_reference_length);
        total += e * e;
    }
    return sqrt(total) > 1.0 ? sqrt(total) : 1.0;
}

/* A cold start strictly inside every cone; the fixture's squeeze where it has one. */
static void cold_start(work *wk, const double w_obj[6], double *x)
{
    int i, j;
    if (twin_fmu_has_squeeze
        && twin_closure_start(&wk->fixture, twin_fmu_squeeze, w_obj, x, wk->workspace)
               == TWIN_CONVERGED) {
        const double beta = squeeze_optimum(wk->fixture.mu, wk->fixture.wp, wk->fixture.wi);
        for (i = 0; i < TWIN_FMU_X; ++i)
            x[i] += beta * twin_fmu_squeeze[i];
        return;
    }
    {
        /* no squeeze: equal normal forces of the load's size; Newton restores G x = w */
        const double level = (norm3(w_obj) + norm3(w_obj + 3) / twin_fmu_reference_length)
                             / TWIN_FMU_COUNT;
        for (i = 0; i < TWIN_FMU_COUNT; ++i)
            for (j = 0; j < TWIN_FMU_SIZE; ++j)
                x[i * TWIN_FMU_SIZE + j] = j == 0 ? (level > 0.0 ? level : 1.0) : 0.0;
    }
}

/* Newton from the warm start if there is one, else (or if it fails) from cold.
 * Returns 1 when converged strictly inside; info and x hold the last run. */
static int solve(fmu_instance *inst, const double w_obj[6], twin_info *info, int *iterations)
{
    work *wk = WORK(inst);
    fmu_model_state *m = &inst->s.model;
    const double mu = wk->fixture.mu;
    *iterations = 0;
    if (m->have_x && interior(m->x, mu)) {
        memcpy(wk->start, m->x, sizeof wk->start);
        twin_newton(&wk->fixture, w_obj, wk->start, &wk->options, info, wk->workspace, NULL);
        *iterations += info->iterations;
        if (info->status == TWIN_CONVERGED && interior(wk->start, mu))
            return 1;
    }
    cold_start(wk, w_obj, wk->start);
    if (!interior(wk->start, mu)) {
        info->status = TWIN_NOT_INTERIOR;
        return 0;
    }
    twin_newton(&wk->fixture, w_obj, wk->start, &wk->options, info, wk->workspace, NULL);
    *iterations += info->iterations;
    return info->status == TWIN_CONVERGED && interior(wk->start, mu);
}

/* --- status and messages ----------------------------------------------------------------- */

/* What caused a status: a hash of its message with the numbers left out (the words and the
 * names stay: "clamp_3: pressure: ... bar" and "clamp_4: ..." are two causes, two loads
 * beyond reach one). 0 for no message. */
static int is_digit(unsigned char c) { return c >= '0' && c <= '9'; }

static unsigned long cause_of(int status, const char *text)
{
    unsigned long hash = 2166136261ul ^ (unsigned long)status;
    const unsigned char *c = (const unsigned char *)text;
    int word = 0; /* inside a name, whose digits count (clamp_3) */
    if (!text || !text[0])
        return 0;
    while (*c) {
        const int sign = (*c == '-' || *c == '+' || *c == '.') && is_digit(c[1]);
        if (!word && (is_digit(*c) || sign)) { /* a number, %g's exponent included: skip it */
            ++c;
            while (is_digit(*c) || *c == '.')
                ++c;
            if ((*c == 'e' || *c == 'E')
                && (is_digit(c[1]) || ((c[1] == '-' || c[1] == '+') && is_digit(c[2])))) {
                c += 2;
                while (is_digit(*c))
                    ++c;
            }
            continue;
        }
        word = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || *c == '_'
               || (word && is_digit(*c));
        hash = ((hash ^ *c) * 16777619ul) & 0xfffffffful;
        ++c;
    }
    return hash ? hash : 1;
}

/* Publish status (and its message) and log every change: of status, and of cause within a
 * status. The step returns OK only when feasible, converged and every arm is within its
 * limits; a warning otherwise. */
static fmu_status set_status(fmu_instance *inst, int status, const char *text, double time_s)
{
    fmu_model_state *m = &inst->s.model;
    const int has_text = text && text[0];
    const int feasible = inst->s.values[FMU_VR_FEASIBLE] != 0.0;
    const unsigned long cause = cause_of(status, text);
    if (status != m->status && status == TWIN_FMU_STATUS_OK)
        fmu_log(inst, has_text ? FMU_WARNING : FMU_OK,
                has_text ? "logStatusWarning" : "logEvents",
                "t = %.6g s: feasible again (status 0)%s%s", time_s, has_text ? "; " : "",
                has_text ? text : "");
    else if (status != m->status)
        fmu_log(inst, status == TWIN_FMU_STATUS_ERROR ? FMU_ERROR : FMU_WARNING,
                status == TWIN_FMU_STATUS_ERROR ? "logStatusError" : "logStatusWarning",
                "t = %.6g s: %s", time_s, has_text ? text : "(no message)");
    else if (cause != m->cause && has_text)
        fmu_log(inst, status == TWIN_FMU_STATUS_ERROR ? FMU_ERROR : FMU_WARNING,
                status == TWIN_FMU_STATUS_ERROR ? "logStatusError" : "logStatusWarning",
                "t = %.6g s: %s%s", time_s, text,
                m->cause ? " (the same status, another cause)" : "");
    else if (cause != m->cause)
        fmu_log(inst, FMU_OK, "logEvents", "t = %.6g s: every arm within its limits again "
                "(status %d)", time_s, status);
    m->status = status;
    m->cause = cause;
    inst->s.values[FMU_VR_STATUS] = status;
    m->result = (feasible && status == TWIN_FMU_STATUS_OK && !has_text) ? FMU_OK : FMU_WARNING;
    return (fmu_status)m->result;
}

static fmu_status fail(fmu_instance *inst, int status, const char *text, double time_s)
{
    double *v = inst->s.values;
    v[FMU_VR_FEASIBLE] = 0.0;
    v[FMU_VR_PRESSURES_WITHIN_LIMITS] = 0.0;
    v[FMU_VR_ITERATIONS] = 0.0;
    return set_status(inst, status, text, time_s);
}

/* The first limit of the first arm outside its limits, worded as twin.arm.limits words it
 * (its first clause: the remedies, bore, lever ratio and stiffness, are the Python API's). */
static void limit_text(const twin_arm *arm, const twin_arm_statics *st, int i, char *text,
                       size_t size)
{
    static const char *const JOINTS[4] = {"swing", "adapt", "tilt", "felt"};
    const char *name = twin_fmu_clamp_names[i];
    int j;
    if (!st->converged) {
        snprintf(text, size, "%s: pose: no equilibrium with the pad on the surface was found",
                 name);
        return;
    }
    if (st->over_supply) {
        snprintf(text, size,
                 "%s: pressure: %.3f bar needed in the %s chamber > %.3f bar supply "
                 "(cylinder force %.3f kN)", name, st->pressure / 1e5,
                 st->clamping ? "clamping" : "return", arm->supply / 1e5,
                 st->cylinder_force / 1e3);
        return;
    }
    if (st->over_rating) {
        snprintf(text, size, "%s: cylinder force: |%.3f| kN > rating %.3f kN", name,
                 st->cylinder_force / 1e3,
                 (st->clamping ? arm->rated_clamp : arm->rated_return) / 1e3);
        return;
    }
    for (j = 0; j < 4; ++j)
        if (st->q[j] < arm->lower[j] || st->q[j] > arm->upper[j]) {
            snprintf(text, size, "%s: %s travel: %.4f %s outside [%.4f, %.4f]", name,
                     JOINTS[j], st->q[j], j < 3 ? "rad" : "m", arm->lower[j], arm->upper[j]);
            return;
        }
    text[0] = '\0';
}

/* --- one step ------------------------------------------------------------------------------- */

/* what a step publishes besides the forces */
typedef struct published {
    const double *x;            /* the forces [objective unit] */
    double phi, kkt;            /* phi of Eq. 14 at x, the solve's KKT residual */
    double min_supply_Pa, margin_N;
    int converged, iterations;
    const char *why;            /* not converged: why (NULL: Newton's message) */
    const double *pressures;    /* objective_kind 3: the set pressures [Pa] (NULL: statics) */
} published;

static fmu_status publish(fmu_instance *inst, const double w[6], const double w_obj[6],
                          const published *p, double time_s)
{
    work *wk = WORK(inst);
    fmu_model_state *m = &inst->s.model;
    double *v = inst->s.values, out[TWIN_FMU_COUNT * 5 + 11], g[3], min_margin = HUGE_VAL;
    double max_pressure = 0.0;
    const double *x = p->x, mu = wk->fixture.mu;
    const int pressures = v[FMU_VR_COMPUTE_PRESSURES] != 0.0;
    int i, j, within = pressures, feasible;
    char limit[256] = "";
    fmu_arm_gravity(v, g);
    for (i = 0; i < TWIN_FMU_COUNT; ++i) {
        const double *xi = x + i * TWIN_FMU_SIZE, *n = twin_fmu_normals + 3 * i;
        const double *t1 = twin_fmu_tangents + 6 * i, *t2 = t1 + 3;
        double *o = out + 5 * i, f[3];
        for (j = 0; j < 3; ++j)
            f[j] = twin_fmu_scale * (xi[0] * n[j] + (TWIN_FMU_SIZE > 1 ? xi[1] * t1[j] : 0.0)
                                     + (TWIN_FMU_SIZE > 2 ? xi[2] * t2[j] : 0.0));
        o[0] = f[0], o[1] = f[1], o[2] = f[2];
        o[3] = xi[0] * twin_fmu_scale;
        o[4] = 0.0;
        if (margin(xi, mu) * twin_fmu_scale < min_margin)
            min_margin = margin(xi, mu) * twin_fmu_scale;
        if (p->pressures) { /* hold: the setpoints themselves, within the supply */
            o[4] = p->pressures[i];
            if (o[4] > max_pressure)
                max_pressure = o[4];
            within &= o[4] <= wk->arms[i].supply;
        } else if (pressures) {
            twin_arm_statics st;
            twin_arm_solve(&wk->arms[i], f, g, m->have_q ? m->q[i] : NULL, &st);
            if (!st.converged && m->have_q)
                twin_arm_solve(&wk->arms[i], f, g, NULL, &st);
            memcpy(m->q[i], st.q, sizeof st.q);
            o[4] = st.pressure;
            if (st.pressure > max_pressure)
                max_pressure = st.pressure;
            if (!st.within_limits && within) {
                limit_text(&wk->arms[i], &st, i, limit, sizeof limit);
                within = 0;
            }
        }
    }
    out[5 * TWIN_FMU_COUNT] = p->phi;
    out[5 * TWIN_FMU_COUNT + 1] = min_margin;
    out[5 * TWIN_FMU_COUNT + 2] = max_pressure;
    for (j = 0; j < 6; ++j)
        out[5 * TWIN_FMU_COUNT + 3 + j] = w[j];
    out[5 * TWIN_FMU_COUNT + 9] = p->min_supply_Pa;
    out[5 * TWIN_FMU_COUNT + 10] = p->margin_N;
    for (i = 0; i < TWIN_FMU_COUNT * 5 + 11; ++i)
        if (!isfinite(out[i])) {
            m->have_last = 0; /* retry at the next step */
            return fail(inst, TWIN_FMU_STATUS_ERROR,
                        "internal error: the solve gave non-finite outputs; outputs kept", time_s);
        }
    m->have_q = pressures && !p->pressures;
    for (i = 0; i < TWIN_FMU_COUNT * 5; ++i)
        v[FMU_VR_CLAMP_BASE + i] = out[i];
    v[FMU_VR_OBJECTIVE] = out[5 * TWIN_FMU_COUNT];
    v[FMU_VR_MIN_CONE_MARGIN] = min_margin;
    v[FMU_VR_MAX_PRESSURE] = max_pressure;
    for (j = 0; j < 6; ++j)
        v[TOTAL[j]] = w[j];
    v[FMU_VR_MIN_SUPPLY_PRESSURE] = p->min_supply_Pa;
    v[FMU_VR_DISTURBANCE_MARGIN] = p->margin_N;
    memcpy(m->x, x, sizeof m->x);
    m->have_x = 1;
    feasible = min_margin > 0.0 && (p->pressures ? twin_fmu_hold_feasible
                                    : residual_N(x, w_obj) <= 1e-6 * load_norm_N(w));
    v[FMU_VR_FEASIBLE] = feasible;
    v[FMU_VR_PRESSURES_WITHIN_LIMITS] = within;
    v[FMU_VR_ITERATIONS] = p->iterations;
    if (p->converged)
        return set_status(inst, TWIN_FMU_STATUS_OK, limit, time_s);
    if (p->why != NULL)
        snprintf(wk->text, sizeof wk->text, "%s%s%s", p->why, limit[0] ? "; " : "", limit);
    else
        snprintf(wk->text, sizeof wk->text,
                 "newton stopped after %d iterations with relative KKT residual %.1e >= %g%s%s",
                 p->iterations, p->kkt, wk->options.tol, limit[0] ? "; " : "", limit);
    return set_status(inst, TWIN_FMU_STATUS_NOT_CONVERGED, wk->text, time_s);
}

static void settled_arrays(answer_arrays *a, twin_settled *out)
{
    out->x = a->x;
    out->q_map = a->q_map;
    out->q = a->q;
}

/* The worst-direction margin of the forces x [N], settled (0 when the load is not held at
 * the supply); the direction is kept for the next step's start. */
static double disturbance_margin(fmu_instance *inst, const double w_obj[6], const double *x)
{
    work *wk = WORK(inst);
    fmu_model_state *m = &inst->s.model;
    const double r = twin_fmu_part_radius;
    const double weight[6] = {1.0, 1.0, 1.0, 1.0 / r, 1.0 / r, 1.0 / r};
    twin_margin_info info;
    twin_settled ray;
    int status;
    settled_arrays(&wk->ray, &ray);
    status = twin_margin_settled(&wk->fixture, &wk->hardware, w_obj, weight, x, NULL,
                                 m->have_direction ? m->direction : NULL, &wk->margin, &info,
                                 &ray, wk->objective);
    if (status != TWIN_OBJECTIVE_OK && status != TWIN_OBJECTIVE_NOT_SETTLED) {
        m->have_direction = 0;
        return 0.0;
    }
    memcpy(m->direction, info.direction, sizeof m->direction);
    m->have_direction = 1;
    return info.value * twin_fmu_scale;
}

/* After the Eq. 14 solve (into wk->start): the objective kind's forces, the least supply
 * pressure and the margin, then publish. */
static fmu_status objectives(fmu_instance *inst, const double w[6], const double w_obj[6],
                             const twin_info *eq14, int converged, int iterations,
                             double time_s)
{
    work *wk = WORK(inst);
    double *v = inst->s.values;
    const int kind = (int)v[FMU_VR_OBJECTIVE_KIND], capacity = v[FMU_VR_COMPUTE_CAPACITY] != 0.0;
    twin_settled least, answer;
    published p;
    int status = TWIN_OBJECTIVE_OK;
    p.x = wk->start;
    p.phi = eq14->phi;
    p.kkt = eq14->kkt;
    p.converged = converged;
    p.iterations = iterations;
    p.why = NULL;
    p.pressures = NULL;
    p.min_supply_Pa = p.margin_N = 0.0;
    settled_arrays(&wk->least, &least);
    settled_arrays(&wk->answer, &answer);
    fmu_arm_gravity(v, wk->hardware.gravity);
    if (kind != TWIN_KIND_PAPER) {
        /* from this step's Eq. 14 answer (itself warm from the last step's forces): inside
         * every cone with every clamp loaded, so no path starts next to a cone's apex */
        status = twin_solve_objective(&wk->fixture, &wk->hardware, w_obj, kind, wk->start, NULL,
                                      &wk->barrier, &least, &answer, wk->objective);
        p.min_supply_Pa = least.t_star * least.reference_Pa;
        if (status == TWIN_OBJECTIVE_OVER_CAPACITY) {
            v[FMU_VR_MIN_SUPPLY_PRESSURE] = p.min_supply_Pa;
            v[FMU_VR_DISTURBANCE_MARGIN] = 0.0;
            snprintf(wk->text, sizeof wk->text,
                     "paper-limited: no clamp forces the arms can deliver at the %.3f bar supply "
                     "hold the load: the least supply pressure that holds it is %.4f bar%s",
                     least.reference_Pa / 1e5, p.min_supply_Pa / 1e5,
                     answer.rating_limited ? " (and a cylinder's rod-force rating binds)" : "");
            return fail(inst, TWIN_FMU_STATUS_INFEASIBLE, wk->text, time_s);
        }
        if (status == TWIN_OBJECTIVE_FAILED || status == TWIN_OBJECTIVE_INVALID) {
            /* the driver that stopped: the least pressure's, or paper-limited's after it */
            const int core = least.core_status != TWIN_CONVERGED ? least.core_status
                                                                 : answer.core_status;
            snprintf(wk->text, sizeof wk->text,
                     "%s: the core's solve stopped (driver status %d, %s) after %d Newton "
                     "iterations; feasible = 0, the last outputs kept",
                     kind == TWIN_KIND_MIN_PRESSURE ? "min-pressure" : "paper-limited", core,
                     core == TWIN_MAX_ITER ? "iteration limit" : core == TWIN_STALLED ? "stalled"
                                                                                    : "refused",
                     least.iterations + (kind == TWIN_KIND_MIN_PRESSURE ? 0 : answer.iterations));
            return fail(inst, TWIN_FMU_STATUS_NOT_CONVERGED, wk->text, time_s);
        }
        p.x = kind == TWIN_KIND_MIN_PRESSURE ? least.x : answer.x;
        p.phi = (kind == TWIN_KIND_MIN_PRESSURE ? least : answer).phi;
        p.kkt = (kind == TWIN_KIND_MIN_PRESSURE ? least : answer).kkt;
        p.iterations = least.iterations + (kind == TWIN_KIND_MIN_PRESSURE ? 0 : answer.iterations);
        p.converged = status == TWIN_OBJECTIVE_OK;
        if (!p.converged) {
            const twin_settled *s = kind == TWIN_KIND_MIN_PRESSURE ? &least : &answer;
            snprintf(wk->why, sizeof wk->why,
                     "%s: the arms' capacity did not settle at the answer's own pose (pressure "
                     "difference %.3g Pa after %d rounds%s)",
                     kind == TWIN_KIND_MIN_PRESSURE ? "min-pressure" : "paper-limited",
                     s->error_Pa, s->rounds,
                     s->rounds < TWIN_OBJECTIVE_MAX_ROUNDS ? ", an arm pose not found" : "");
            p.why = wk->why;
        }
    } else if (capacity) {
        status = twin_least_pressure(&wk->fixture, &wk->hardware, w_obj, wk->start, NULL,
                                     &wk->barrier, &least, wk->objective);
        if (status == TWIN_OBJECTIVE_OK || status == TWIN_OBJECTIVE_NOT_SETTLED)
            p.min_supply_Pa = least.t_star * least.reference_Pa;
    }
    if (capacity)
        p.margin_N = disturbance_margin(inst, w_obj, p.x);
    return publish(inst, w, w_obj, &p, time_s);
}

/* --- objective_kind 3: the hold setpoints ---------------------------------------------------- */

/* The roll angle read off gravity_dir: theta = phi0 - phi, phi = atan2(g_z, g_y) (of the
 * scenario's gravity for phi0), g(theta) = R_x(-theta) g0; 0 without a Y0Z0 component. */
static double hold_angle(const double *v)
{
    const double *g0 = twin_fmu_hold_g0;
    const double gy = v[FMU_VR_GRAVITY_DIR_Y], gz = v[FMU_VR_GRAVITY_DIR_Z];
    if (hypot(gy, gz) == 0.0 || hypot(g0[1], g0[2]) == 0.0)
        return 0.0;
    return atan2(g0[2], g0[1]) - atan2(gz, gy);
}

/* The table at the angle theta, linearly (periodic over a full turn, else held at its ends):
 * the set pressures p (N) [Pa] and the forces f (3 N) [N] (twin.setpoints.fmu.interpolate). */
static void hold_row(double theta, double *p, double *f)
{
    const int K = twin_fmu_hold_count, N = TWIN_FMU_COUNT;
    const double *a = twin_fmu_hold_angles, two_pi = 2.0 * acos(-1.0);
    int k = 0, k1 = 0, i;
    double u = 0.0;
    if (K > 1 && twin_fmu_hold_periodic) {
        double t = a[0] + fmod(theta - a[0], two_pi);
        if (t < a[0])
            t += two_pi;
        while (k + 1 < K && a[k + 1] <= t)
            ++k;
        k1 = (k + 1) % K;
        u = (t - a[k]) / ((k1 ? a[k1] : a[0] + two_pi) - a[k]);
    } else if (K > 1) {
        const double t = theta < a[0] ? a[0] : (theta > a[K - 1] ? a[K - 1] : theta);
        while (k + 2 < K && a[k + 1] <= t)
            ++k;
        k1 = k + 1;
        u = (t - a[k]) / (a[k1] - a[k]);
    }
    for (i = 0; i < N; ++i)
        p[i] = (1.0 - u) * twin_fmu_hold_pressures[k * N + i]
               + u * twin_fmu_hold_pressures[k1 * N + i];
    for (i = 0; i < 3 * N; ++i)
        f[i] = (1.0 - u) * twin_fmu_hold_forces[3 * k * N + i]
               + u * twin_fmu_hold_forces[3 * k1 * N + i];
}

/* Publish the setpoints at this step's roll angle: the forces in the contact frames, phi of
 * Eq. 14 there, the setpoints as the pressure outputs; status 3 when they do not hold every
 * case within the supply (the table then holds the least supply's setpoints). */
static fmu_status hold_step(fmu_instance *inst, const double w[6], const double w_obj[6],
                            double time_s)
{
    work *wk = WORK(inst);
    double pressures[TWIN_FMU_COUNT], f[3 * TWIN_FMU_COUNT];
    published p;
    fmu_status result;
    int i, j;
    hold_row(hold_angle(inst->s.values), pressures, f);
    for (i = 0; i < TWIN_FMU_COUNT; ++i) {
        const double *fi = f + 3 * i, *n = twin_fmu_normals + 3 * i;
        const double *t1 = twin_fmu_tangents + 6 * i, *t2 = t1 + 3;
        double *xi = wk->start + i * TWIN_FMU_SIZE;
        xi[0] = (fi[0] * n[0] + fi[1] * n[1] + fi[2] * n[2]) / twin_fmu_scale;
        for (j = 1; j < TWIN_FMU_SIZE; ++j) {
            const double *t = j == 1 ? t1 : t2;
            xi[j] = j < 3 ? (fi[0] * t[0] + fi[1] * t[1] + fi[2] * t[2]) / twin_fmu_scale : 0.0;
        }
    }
    p.x = wk->start;
    p.phi = twin_phi(&wk->fixture, wk->start);
    p.kkt = 0.0;
    p.min_supply_Pa = p.margin_N = 0.0;
    p.converged = 1;
    p.iterations = 0;
    p.why = NULL;
    p.pressures = pressures;
    result = publish(inst, w, w_obj, &p, time_s);
    inst->s.model.have_x = 0; /* the table's forces are no warm start for Eq. 14 */
    if (!twin_fmu_hold_feasible)
        return set_status(inst, TWIN_FMU_STATUS_INFEASIBLE, twin_fmu_hold_message, time_s);
    return result;
}

fmu_status fmu_model_update(fmu_instance *inst, double time_s, double step_end_s)
{
    work *wk = WORK(inst);
    fmu_model_state *m = &inst->s.model;
    const double *v = inst->s.values;
    double w[6], w_obj[6];
    twin_info info;
    const char *problem;
    int j, converged, iterations;
    (void)step_end_s;
    if (m->have_last && memcmp(m->last, v, sizeof m->last) == 0)
        return (fmu_status)m->result; /* nothing changed: the same answer */
    memcpy(m->last, v, sizeof m->last);
    m->have_last = 1;
    problem = fmu_check_parameters(v, wk->text, sizeof wk->text);
    if (!problem)
        problem = fmu_check_inputs(v, wk->text, sizeof wk->text);
    if (problem)
        return fail(inst, TWIN_FMU_STATUS_BAD_INPUT, problem, time_s);
    fmu_total_wrench(v, w);
    for (j = 0; j < 6; ++j)
        if (!(fabs(w[j]) <= TWIN_FMU_MAX_LOAD)) {
            snprintf(wk->text, sizeof wk->text,
                     "load out of range: total wrench component %d is %g %s; the FMU solves "
                     "loads up to %g N (N m)", j + 1, w[j], j < 3 ? "N" : "N m",
                     TWIN_FMU_MAX_LOAD);
            return fail(inst, TWIN_FMU_STATUS_BAD_INPUT, wk->text, time_s);
        }
    wk->fixture.mu = v[FMU_VR_MU];
    wk->fixture.wp = v[FMU_VR_WP];
    wk->fixture.wi = v[FMU_VR_WI];
    if (m->key[0] != v[FMU_VR_MU] || m->key[1] != v[FMU_VR_WP] || m->key[2] != v[FMU_VR_WI]) {
        m->have_x = 0; /* a warm start for another mu or weights is not valid */
        m->key[0] = v[FMU_VR_MU], m->key[1] = v[FMU_VR_WP], m->key[2] = v[FMU_VR_WI];
    }
    wk->options.tol = v[FMU_VR_TOLERANCE];
    wk->options.max_iter = (int)v[FMU_VR_MAX_ITERATIONS];
    for (j = 0; j < TWIN_FMU_COUNT; ++j)
        wk->arms[j].supply = v[FMU_VR_SUPPLY_PRESSURE];
    for (j = 0; j < 6; ++j)
        w_obj[j] = w[j] / twin_fmu_scale;
    if ((int)v[FMU_VR_OBJECTIVE_KIND] == 3) /* hold: the baked setpoints, nothing solved */
        return hold_step(inst, w, w_obj, time_s);
    converged = solve(inst, w_obj, &info, &iterations);
    if (info.status == TWIN_NOT_INTERIOR
        || (!converged && residual_N(wk->start, w_obj) > 1e-6 * load_norm_N(w))) {
        snprintf(wk->text, sizeof wk->text,
                 "infeasible load: no clamp forces inside the friction cones (mu = %g) "
                 "balance w = (%g, %g, %g) N, (%g, %g, %g) N m: Newton from a start inside "
                 "the cones left %.4g N unbalanced after %d iterations%s",
                 wk->fixture.mu, w[0], w[1], w[2], w[3], w[4], w[5],
                 residual_N(wk->start, w_obj), iterations,
                 twin_fmu_has_squeeze ? "" : " (this fixture has no force closure)");
        return fail(inst, TWIN_FMU_STATUS_INFEASIBLE, wk->text, time_s);
    }
    return objectives(inst, w, w_obj, &info, converged, iterations, time_s);
}
