/* The hybrid integrator: DOP853 over Eq (10) whole (the general path) or the
 * Taylor series of the zero dynamics (the fast path), events located on the dense
 * output to 1e-12 s (Newton where the event's rate is known, else Brent), never
 * stepped over; optionally the variational equations for the return map. See
 * hybrid.h. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "hybrid.h"
#include "paths.h"
#include "root.h"
#include "saltation.h"

#define TOL_T 1e-12
/* A minimum of lambda2 is wanted for its value, which an error dt in its time moves
 * by lambda2'' dt^2 / 2 only: 1e-9 s leaves it exact to about 1e-14 N. An extremum of
 * L_c-dot only splits a step, at a point where L_c-dot has the extremum's sign. */
#define TOL_T_MIN 1e-9
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* lambda2 (Section 2.1) and its rate along the flow. Under exact tracking both come
 * from the generated compact form (u eliminated through L_c-ddot = v); otherwise the
 * rate is a central difference along the flow's tangent (x-dot, and L_d's rates of
 * Eq 26), since dlambda2/dt = grad lambda2 . tangent; its error is O(delta^2). */
#define RATE_DELTA 1e-6             /* [s]; lambda2 varies on 2/K_D, 1/f_c >~ 1e-2 s */
static void lambda2_and_rate(const double *x, const double *Ld, path_t *c, double *l2,
                             double *rate)
{
    double out[2];
    if (c->control == CRW_CONTROL_TRACKING_EXACT) {
        crw_lambda2_zero_dynamics(x, Ld, c->p, out);
        *l2 = out[0];
        if (rate) *rate = out[1];
        return;
    }
    crw_lambda2(x, actuator(x, Ld, c), c->p, l2);
    if (!rate) return;
    const double w = 2.0 * M_PI * c->p[CRW_P_F_C];
    const double Ld_rate[3] = { Ld[1], Ld[2], -w * w * Ld[1] };
    double dx[4], xs[4], Lds[3];
    flow4(x, Ld, c, dx);
    for (int side = 0; side < 2; side++) {
        const double h = side ? -RATE_DELTA : RATE_DELTA;
        for (int i = 0; i < 4; i++) xs[i] = x[i] + h * dx[i];
        for (int i = 0; i < 3; i++) Lds[i] = Ld[i] + h * Ld_rate[i];
        crw_lambda2(xs, actuator(xs, Lds, c), c->p, &out[side]);
    }
    *rate = (out[0] - out[1]) / (2.0 * RATE_DELTA);
}

static double lambda2_at(const double *x, const double *Ld, path_t *c)
{
    double l2;
    lambda2_and_rate(x, Ld, c, &l2, NULL);
    return l2;
}

/* The longest step: L_c_d and lambda2 follow the forcing (period 1/f_c), whose
 * zeros are half a period apart; capping the step at a quarter period keeps two sign
 * changes of their forced part out of a single step, with a factor two to spare. */
static double max_step(const double *p)
{
    return p[CRW_P_F_C] > 0.0 ? 0.25 / p[CRW_P_F_C] : INFINITY;
}

/* Guard and events, each a scalar function of the state (and L_d, for lambda2).
 * EV_L2MIN, the rate of lambda2 going up through zero, marks a minimum of lambda2:
 * there lambda2_min is taken, and lift-off is caught even when lambda2 dips below
 * zero and back within one step. EV_LCD_EXT, L_c-ddot through zero, marks an
 * extremum of L_c-dot, and EV_TH_EXT, theta1-dot through zero, one of theta1: there
 * the step is split, so that a pair of zeros of L_c-dot (the post-impact transient
 * makes them) or of a guard on theta1 (a grazing touch) inside one step is not
 * passed over. */
enum { EV_IMPACT, EV_FALL, EV_LIFT, EV_TW, EV_TC, EV_L2MIN, EV_LCD_EXT, EV_TH_EXT, N_EV };

/* The events on theta1, theta1_d and L_c_d. */
static double guard(int k, const double *x, const double *p)
{
    switch (k) {
    case EV_IMPACT: return x[0] - (p[CRW_P_PHI] + p[CRW_P_ALPHA]);   /* landing leg touches */
    case EV_FALL:   return x[0] - (p[CRW_P_PHI] - p[CRW_P_ALPHA]);   /* back at the start */
    case EV_TW:     return x[0] - p[CRW_P_PHI];                       /* mid-stance */
    case EV_TH_EXT: return x[2];                                      /* theta1: extremum */
    default:        return x[3];                                      /* L_c_d: extremum */
    }
}

/* dg/dt of the guards: theta1-dot for those on theta1, theta1-ddot for the extrema of
 * theta1 and L_c-ddot for those of L_c (under exact tracking from the zero dynamics
 * and v of Eq 25, otherwise from Eq 10). */
static double event_rate(int k, const double *x, const double *Ld, const path_t *c)
{
    if (k != EV_TC && k != EV_TH_EXT) return x[2];
    double dx[4], v;
    if (c->control == CRW_CONTROL_TRACKING_EXACT) {
        crw_outer_loop(x, Ld, c->p, &v);
        if (k == EV_TC) return v;
        crw_zero_dynamics(x, v, c->p, dx);
        return dx[0];
    }
    flow4(x, Ld, c, dx);
    return k == EV_TC ? dx[3] : dx[2];
}

/* Every event at (x, Ld). */
static void events(const double *x, const double *Ld, path_t *c, double *g)
{
    for (int k = 0; k < N_EV; k++)
        if (k != EV_LIFT && k != EV_L2MIN && k != EV_LCD_EXT) g[k] = guard(k, x, c->p);
    lambda2_and_rate(x, Ld, c, &g[EV_LIFT], &g[EV_L2MIN]);
    g[EV_LCD_EXT] = event_rate(EV_TC, x, Ld, c);
}

/* +1: the event fires when g goes up through zero; -1: down; 0: either. */
static const int direction[N_EV] = { +1, -1, -1, +1, +1, +1, 0, 0 };
static const int terminal[N_EV] = { 1, 1, 1, 0, 0, 0, 0, 0 };

typedef struct { int k; path_t *c; stepper_t *s; } evctx_t;

/* lambda2, its rate or L_c-ddot along the dense output (for Brent's method). */
static double event_along(double t, void *vc)
{
    const evctx_t *e = (const evctx_t *)vc;
    double y[DOP853_NMAX], x[4], Ld[3], g[N_EV];
    st_dense(e->s, t, y);
    expand(e->c, t, y, x, Ld);
    if (e->k == EV_LCD_EXT) return event_rate(EV_TC, x, Ld, e->c);
    lambda2_and_rate(x, Ld, e->c, &g[EV_LIFT], e->k == EV_L2MIN ? &g[EV_L2MIN] : NULL);
    return g[e->k];
}

/* The event and its rate along the dense output, for Newton's method. */
static void event_rate_along(double t, void *vc, double *g, double *dg)
{
    const evctx_t *e = (const evctx_t *)vc;
    double y[DOP853_NMAX], x[4], Ld[3];
    const int on_L_c = e->k == EV_TC || e->k == EV_LCD_EXT;
    if (on_L_c && e->s->taylor) y[0] = y[1] = 0.0;     /* L_c in closed form: theta1 unread */
    else st_dense(e->s, t, y);
    if (on_L_c || e->k == EV_TH_EXT) {
        expand(e->c, t, y, x, Ld);
    } else {                        /* theta1 and theta1-dot are the integrator's own */
        x[0] = y[0];
        x[2] = e->s->taylor ? y[1] : y[2];
    }
    if (e->k == EV_LCD_EXT) {       /* L_c-ddot = v and its rate (fast path only) */
        crw_outer_loop(x, Ld, e->c->p, g);
        crw_outer_loop_rate(x, Ld, e->c->p, dg);
        return;
    }
    *g = guard(e->k, x, e->c->p);
    *dg = event_rate(e->k, x, Ld, e->c);
}

static int crossed(int k, double g0, double g1)
{
    if (direction[k] == 0) return (g0 < 0.0) != (g1 < 0.0);
    return direction[k] > 0 ? (g0 < 0.0 && g1 >= 0.0) : (g0 >= 0.0 && g1 < 0.0);
}

/* The zero of event k in [ta, tb] (ga, gb its values there, of opposite signs):
 * Newton where its rate is known, Brent otherwise. */
static double locate(int k, path_t *c, stepper_t *s, double ta, double tb, double ga,
                     double gb)
{
    evctx_t ec = { k, c, s };
    const int rated = k != EV_LIFT && k != EV_L2MIN && (k != EV_LCD_EXT || s->taylor);
    const double tol = k == EV_L2MIN || k == EV_LCD_EXT ? TOL_T_MIN : TOL_T;
    return rated ? root_newton(event_rate_along, &ec, ta, tb, ga, gb, tol)
                 : root_brent(event_along, &ec, ta, tb, ga, gb, tol);
}

/* Event k again, once an extremum at t_x inside [t_old, t] is known (g_x, its value
 * there): the first zero is in [t_old, t_x] if it crosses there (through and back,
 * unseen at the ends), else in [t_x, t] if not found already. */
static double split(int k, path_t *c, stepper_t *s, double t_x, double g_x, const double *g_old,
                    const double *g_new, double t_found)
{
    const double t_old = st_t_old(s), t = st_t(s);
    if (crossed(k, g_old[k], g_x)) return locate(k, c, s, t_old, t_x, g_old[k], g_x);
    if (t_found == INFINITY && crossed(k, g_x, g_new[k]))
        return locate(k, c, s, t_x, t, g_x, g_new[k]);
    return t_found;
}

/* A new step from t, and the events' values there. */
static void begin_step(crw_step_t *s, double t, const double *x, const double *Ld,
                       path_t *c, double *g)
{
    memset(s, 0, sizeof *s);
    s->t_start = t;
    s->t_w = NAN;
    events(x, Ld, c, g);
    s->lambda2_min = g[EV_LIFT];
}

static int finite4(const double *x)
{
    return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) && isfinite(x[3]);
}

/* One row of samples[]: the state by dense output, and what the figures show. */
static void sample(stepper_t *s, path_t *c, double t, double *row)
{
    double Ld[3] = { 0.0, 0.0, 0.0 };
    row[0] = t;
    state_at(s, c, t, row + 1, Ld);
    row[5] = actuator(row + 1, Ld, c);
    row[6] = lambda2_at(row + 1, Ld, c);
    if (c->control == CRW_CONTROL_NONE) crw_desired(t, c->p, Ld);
    row[7] = Ld[0] - row[2];
}

void crw_run(const double *p, int control, const double *x0, double t0, double t_end,
             double t_record, double rtol, double atol, long max_steps, crw_step_t *steps,
             const double *t_samples, long n_samples, double *samples, crw_run_t *run)
{
    crw_integrate(p, control, x0, t0, t_end, t_record, rtol, atol, max_steps, INFINITY, NULL,
                  steps, t_samples, n_samples, samples, run);
}

/* The step's Jacobian at the impact (t_i, x- on the guard, Ld there), into jac. */
static void compose_step_jacobian(stepper_t *s, path_t *c, double t_i, const double *x,
                                  const double *Ld, double *jac)
{
    double y[DOP853_NMAX], fm[4], D[16], J[16];
    st_dense(s, t_i, y);
    flow4(x, Ld, c, fm);
    crw_impact_jacobian(x, c->p, D);
    saltation_step(y + 4, c->f0, fm, D, J);
    mat4_left_multiply(J, jac);
}

void crw_integrate(const double *p, int control, const double *x0, double t0, double t_end,
                   double t_record, double rtol, double atol, long max_steps,
                   double t_max_step, double *jac, crw_step_t *steps,
                   const double *t_samples, long n_samples, double *samples, crw_run_t *run)
{
    long js = 0;
    path_t ctx;
    path_init(&ctx, p, control, t0, jac != NULL && control != CRW_CONTROL_TRACKING_EXACT);
    stepper_t s;
    crw_step_t cur;
    double g_old[N_EV], x[4], Ld[3] = { 0.0, 0.0, 0.0 }, t_fail = NAN;
    memset(run, 0, sizeof *run);
    const double h_max = max_step(p);
    st_init(&s, &ctx, t0, x0, rtol, atol);
    expand(&ctx, t0, st_y(&s), x, Ld);
    begin_step(&cur, t0, x, Ld, &ctx, g_old);
    run->status = CRW_T_END;
    while (st_t(&s) < t_end) {
        int rc = st_step(&s, &ctx, fmin(t_end, st_t(&s) + h_max));
        const double t = st_t(&s), t_old = st_t_old(&s);
        if (rc == 0) expand(&ctx, t, st_y(&s), x, Ld);
        if (rc == 2 || (rc == 0 && !finite4(x))) { run->status = CRW_NONFINITE; break; }
        if (rc == 1) { run->status = CRW_UNDERFLOW; break; }
        /* Every event that changed sign in this step, located on the dense output. */
        double g_new[N_EV], t_ev[N_EV], l2_in = INFINITY;
        events(x, Ld, &ctx, g_new);
        for (int k = 0; k < N_EV; k++) {
            t_ev[k] = INFINITY;
            if (!crossed(k, g_old[k], g_new[k])) continue;
            /* L_c-dot can have a pair of zeros only if it keeps its sign at the ends and
             * turns towards zero: a minimum while positive, a maximum while negative */
            if (k == EV_LCD_EXT && ((g_old[EV_TC] < 0.0) != (g_new[EV_TC] < 0.0)
                                    || (g_old[EV_TC] < 0.0) == (g_old[EV_LCD_EXT] < 0.0)))
                continue;
            t_ev[k] = locate(k, &ctx, &s, t_old, t, g_old[k], g_new[k]);
        }
        if (t_ev[EV_LCD_EXT] < INFINITY) {   /* L_c-dot at its extremum: a pair of zeros? */
            double xe[4], Lde[3];
            state_at(&s, &ctx, t_ev[EV_LCD_EXT], xe, Lde);
            t_ev[EV_TC] = split(EV_TC, &ctx, &s, t_ev[EV_LCD_EXT], guard(EV_TC, xe, p), g_old,
                                g_new, t_ev[EV_TC]);
        }
        if (t_ev[EV_TH_EXT] < INFINITY) {    /* theta1 at its extremum: a guard grazed? */
            double xe[4], Lde[3];
            state_at(&s, &ctx, t_ev[EV_TH_EXT], xe, Lde);
            for (int k = EV_IMPACT; k <= EV_TW; k++)
                if (k != EV_LIFT)
                    t_ev[k] = split(k, &ctx, &s, t_ev[EV_TH_EXT], guard(k, xe, p), g_old, g_new,
                                    t_ev[k]);
        }
        if (t_ev[EV_L2MIN] < INFINITY) {      /* lambda2 at its minimum inside the step */
            double xm[4], Ldm[3];
            state_at(&s, &ctx, t_ev[EV_L2MIN], xm, Ldm);
            l2_in = lambda2_at(xm, Ldm, &ctx);
            t_ev[EV_LIFT] = split(EV_LIFT, &ctx, &s, t_ev[EV_L2MIN], l2_in, g_old, g_new,
                                  t_ev[EV_LIFT]);
        }
        memcpy(g_old, g_new, sizeof g_old);
        int first = -1;
        for (int k = 0; k < N_EV; k++)
            if (terminal[k] && t_ev[k] < INFINITY && (first < 0 || t_ev[k] < t_ev[first]))
                first = k;
        double t_cut = first >= 0 ? t_ev[first] : t;
        for (; js < n_samples && t_samples[js] <= t_cut; js++)
            if (t_samples[js] >= t_old) sample(&s, &ctx, t_samples[js], samples + CRW_NSAMPLE * js);
        /* Markers up to the first terminal event, in time order (each kind once per step). */
        if (t_ev[EV_TW] <= t_cut) cur.t_w = t_ev[EV_TW];
        if (t_ev[EV_TC] <= t_cut && cur.n_tc < CRW_MAX_TC)   /* L_c-dot up through 0 */
            cur.t_c[cur.n_tc++] = t_ev[EV_TC];
        if (t_ev[EV_L2MIN] <= t_cut && l2_in < cur.lambda2_min) cur.lambda2_min = l2_in;
        if (first < 0) {                 /* no terminal event: lambda2 at the step end */
            if (g_old[EV_LIFT] < cur.lambda2_min) cur.lambda2_min = g_old[EV_LIFT];
            if (t - cur.t_start > t_max_step) { run->status = CRW_STEP_TIME; break; }
            continue;
        }
        state_at(&s, &ctx, t_cut, x, Ld);
        double l2 = first == EV_LIFT ? 0.0 : lambda2_at(x, Ld, &ctx);
        if (l2 < cur.lambda2_min) cur.lambda2_min = l2;
        if (first == EV_FALL || first == EV_LIFT) {
            run->status = first == EV_FALL ? CRW_FELL_BACKWARD : CRW_LIFT_OFF;
            t_fail = t_cut;
            break;
        }
        /* The impact: reset by Eqs (16), (20), (21), and a new step begins. */
        double xp[4];
        x[0] = p[CRW_P_PHI] + p[CRW_P_ALPHA];       /* on the guard exactly */
        crw_impact(x, p, xp);
        if (ctx.variational) compose_step_jacobian(&s, &ctx, t_cut, x, Ld, jac);
        cur.t_impact = t_cut;
        cur.theta1_d_minus = x[2];
        cur.theta1_d_plus = xp[2];
        cur.L_c_d_minus = x[3];
        cur.L_c_d_plus = xp[3];
        cur.L_c_impact = x[1];
        run->n_steps++;
        run->last = cur;
        if (cur.t_start >= t_record) {
            if (steps) steps[run->n_recorded] = cur;
            run->n_recorded++;
        }
        memcpy(x, xp, sizeof x);
        st_reset(&s, &ctx, t_cut, xp);
        begin_step(&cur, t_cut, x, Ld, &ctx, g_old);
        if (run->n_recorded >= max_steps) { run->status = CRW_STEP_LIMIT; break; }
    }
    run->t_final = isnan(t_fail) ? st_t(&s) : t_fail;
    memcpy(run->x_final, x, sizeof run->x_final);
    run->nfev = s.taylor ? s.tl.nseries : s.d.nfev;
    run->naccept = s.taylor ? s.tl.nsteps : s.d.naccept;
    run->nreject = s.taylor ? 0 : s.d.nreject;
}
