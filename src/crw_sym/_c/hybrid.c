/* The hybrid integrator: DOP853 over the flow, events located on its dense
 * output to 1e-12 s, never stepped over; see hybrid.h. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "dop853.h"
#include "hybrid.h"

#define TOL_T 1e-12

typedef struct { const double *p; int control; } ctx_t;

/* u of Eqs (24)-(26), L_d running in absolute time; or none. */
static double actuator(double t, const double *x, const ctx_t *c)
{
    double Ld[3], u = 0.0;
    if (c->control == CRW_CONTROL_TRACKING) {
        crw_desired(t, c->p, Ld);
        crw_control(x, Ld, c->p, &u);
    }
    return u;
}

/* Flow: Eq (10) with u as the controller gives it (the general path). */
static void flow(double t, const double *x, double *dx, void *c)
{
    crw_flow(x, actuator(t, x, (const ctx_t *)c), ((const ctx_t *)c)->p, dx);
}

static double lambda2_at(double t, const double *x, const ctx_t *c)
{
    double l2;
    crw_lambda2(x, actuator(t, x, c), c->p, &l2);
    return l2;
}

/* Guard and events, each a scalar function of (t, x). */
enum { EV_IMPACT, EV_FALL, EV_LIFT, EV_TW, EV_TC, N_EV };

static double event(int k, double t, const double *x, const ctx_t *c)
{
    const double *p = c->p;
    switch (k) {
    case EV_IMPACT: return x[0] - (p[CRW_P_PHI] + p[CRW_P_ALPHA]);   /* landing leg touches */
    case EV_FALL:   return x[0] - (p[CRW_P_PHI] - p[CRW_P_ALPHA]);   /* back at the start */
    case EV_LIFT:   return lambda2_at(t, x, c);
    case EV_TW:     return x[0] - p[CRW_P_PHI];                       /* mid-stance */
    default:        return x[3];                                      /* L_c_d: extremum */
    }
}

/* +1: the event fires when g goes up through zero; -1: down. */
static const int direction[N_EV] = { +1, -1, -1, +1, +1 };
static const int terminal[N_EV] = { 1, 1, 1, 0, 0 };

typedef struct { int k; const ctx_t *c; } evctx_t;

static double event_cb(double t, const double *x, void *c)
{
    const evctx_t *e = (const evctx_t *)c;
    return event(e->k, t, x, e->c);
}

static int crossed(int k, double g0, double g1)
{
    return direction[k] > 0 ? (g0 < 0.0 && g1 >= 0.0) : (g0 >= 0.0 && g1 < 0.0);
}

static void begin_step(crw_step_t *s, double t)
{
    memset(s, 0, sizeof *s);
    s->t_start = t;
    s->t_w = NAN;
    s->lambda2_min = INFINITY;
}

static int finite4(const double *x)
{
    return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) && isfinite(x[3]);
}

/* One row of samples[]: the state by dense output, and what the figures show. */
static void sample(const dop853_t *s, const ctx_t *c, double t, double *row)
{
    double Ld[3], l2;
    row[0] = t;
    dop853_dense(s, t, row + 1);
    row[5] = actuator(t, row + 1, c);
    crw_lambda2(row + 1, row[5], c->p, &l2);
    row[6] = l2;
    crw_desired(t, c->p, Ld);
    row[7] = Ld[0] - row[2];
}

void crw_run(const double *p, int control, const double *x0, double t0, double t_end,
             double rtol, double atol, long max_steps, crw_step_t *steps,
             const double *t_samples, long n_samples, double *samples, crw_run_t *run)
{
    long js = 0;
    ctx_t ctx = { p, control };
    dop853_t s;
    crw_step_t cur;
    double g_old[N_EV];
    memset(run, 0, sizeof *run);
    dop853_init(&s, 4, flow, &ctx, t0, x0, rtol, atol, 0.0);
    begin_step(&cur, t0);
    for (int k = 0; k < N_EV; k++) g_old[k] = event(k, t0, x0, &ctx);
    cur.lambda2_min = g_old[EV_LIFT];
    run->status = CRW_T_END;
    while (s.t < t_end) {
        int rc = dop853_step(&s, flow, &ctx, t_end);
        if (rc == 2 || (rc == 0 && !finite4(s.y))) { run->status = CRW_NONFINITE; break; }
        if (rc == 1) { run->status = CRW_UNDERFLOW; break; }
        /* Every event that changed sign in this step, located on the dense output. */
        double t_ev[N_EV];
        int first = -1;
        for (int k = 0; k < N_EV; k++) {
            double g_new = event(k, s.t, s.y, &ctx);
            t_ev[k] = INFINITY;
            if (crossed(k, g_old[k], g_new)) {
                evctx_t ec = { k, &ctx };
                t_ev[k] = dop853_root(&s, event_cb, &ec, s.t_old, s.t, TOL_T);
                if (terminal[k] && (first < 0 || t_ev[k] < t_ev[first])) first = k;
            }
            g_old[k] = g_new;
        }
        double t_cut = first >= 0 ? t_ev[first] : s.t;
        for (; js < n_samples && t_samples[js] <= t_cut; js++)
            if (t_samples[js] >= s.t_old) sample(&s, &ctx, t_samples[js], samples + CRW_NSAMPLE * js);
        /* Markers up to the first terminal event, in time order (each kind once per step). */
        if (t_ev[EV_TW] <= t_cut) cur.t_w = t_ev[EV_TW];
        if (t_ev[EV_TC] <= t_cut && cur.n_tc < CRW_MAX_TC) {
            double x[4], dx[4];
            dop853_dense(&s, t_ev[EV_TC], x);
            flow(t_ev[EV_TC], x, dx, &ctx);
            if (dx[3] > 0.0) cur.t_c[cur.n_tc++] = t_ev[EV_TC];   /* a minimum of L_c */
        }
        if (first < 0) {                 /* no terminal event: lambda2 at the step end */
            if (g_old[EV_LIFT] < cur.lambda2_min) cur.lambda2_min = g_old[EV_LIFT];
            continue;
        }
        double x[4];
        dop853_dense(&s, t_cut, x);
        double l2 = first == EV_LIFT ? 0.0 : lambda2_at(t_cut, x, &ctx);
        if (l2 < cur.lambda2_min) cur.lambda2_min = l2;
        if (first == EV_FALL || first == EV_LIFT) {
            run->status = first == EV_FALL ? CRW_FELL_BACKWARD : CRW_LIFT_OFF;
            s.t = t_cut;
            memcpy(s.y, x, sizeof x);
            break;
        }
        /* The impact: reset by Eqs (16), (20), (21), and a new step begins. */
        double xp[4];
        x[0] = p[CRW_P_PHI] + p[CRW_P_ALPHA];       /* on the guard exactly */
        crw_impact(x, p, xp);
        cur.t_impact = t_cut;
        cur.theta1_d_minus = x[2];
        cur.theta1_d_plus = xp[2];
        cur.L_c_d_minus = x[3];
        cur.L_c_d_plus = xp[3];
        cur.L_c_impact = x[1];
        if (run->n_steps < max_steps) steps[run->n_steps] = cur;
        run->n_steps++;
        dop853_reset(&s, flow, &ctx, t_cut, xp);
        begin_step(&cur, t_cut);
        for (int k = 0; k < N_EV; k++) g_old[k] = event(k, t_cut, xp, &ctx);
        cur.lambda2_min = g_old[EV_LIFT];
        if (run->n_steps >= max_steps) { run->status = CRW_STEP_LIMIT; break; }
    }
    run->t_final = s.t;
    memcpy(run->x_final, s.y, sizeof run->x_final);
    run->nfev = s.nfev;
    run->naccept = s.naccept;
    run->nreject = s.nreject;
}
