/* The event table and its generic crossing, location and splitting; see events.h. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "events.h"
#include "mode.h"
#include "root.h"
#include "saltation.h"
#include "status.h"

#define TOL_T 1e-12
/* A minimum of lambda2 is wanted for its value, which an error dt in its time moves
 * by lambda2'' dt^2 / 2 only: 1e-9 s leaves it exact to about 1e-14 N. An extremum of
 * L_c-dot only splits a step, at a point where L_c-dot has the extremum's sign. */
#define TOL_T_MIN 1e-9
/* In a step nobody records, a minimum of lambda2 only splits lift-off: what counts is the
 * sign of lambda2 there, which a location to 3e-3 s gives where it is far enough from zero
 * (crw_events_scan; else the minimum is located to TOL_T_MIN again), in fewer evaluations:
 * W recorded from 100 s makes 4.7% fewer instructions. */
#define TOL_T_SIGN 3e-3
/* How far from zero a value at a coarse extremum must lie to keep the sign of the value at
 * the extremum itself: within dt of it, the two differ by about |rate| dt / 2 (the rate
 * vanishes at the extremum), here taken twenty times over. */
#define SIGN_MARGIN 10.0

#define BIT(k) (1u << (k))

static int exact(const plant_t *c) { return c->mode == CRW_MODE_TRACKING_EXACT; }

/* The guards on theta1 (generated: Eq 21 and Section 4.1's two readings of mid-stance),
 * once per point. */
static double guard(event_point_t *pt, int i)
{
    if (!pt->have_guards) {
        crw_guards(pt->x, pt->c->p, pt->guards);
        pt->have_guards = 1;
    }
    return pt->guards[i];
}

static double impact_guard(event_point_t *pt) { return guard(pt, 0); }
static double fall_guard(event_point_t *pt) { return guard(pt, 1); }
static double mid_stance_guard(event_point_t *pt) { return guard(pt, 2); }
static double mid_stance_vertical_guard(event_point_t *pt) { return guard(pt, 3); }
static double theta1_d(event_point_t *pt) { return pt->x[2]; }
static double L_c_d(event_point_t *pt) { return pt->x[3]; }

/* theta1-ddot and L_c-ddot: under exact tracking from the zero dynamics and v of
 * Eq (25), otherwise from Eq (10). */
static double theta1_dd(event_point_t *pt)
{
    double dx[4], v;
    if (exact(pt->c)) {
        crw_outer_loop(pt->x, pt->Ld, pt->c->p, &v);
        crw_zero_dynamics(pt->x, v, pt->c->p, dx);
        return dx[0];
    }
    crw_flow4(pt->x, pt->Ld, pt->c, dx);
    return dx[2];
}

static double L_c_dd(event_point_t *pt)
{
    double dx[4], v;
    if (exact(pt->c)) {
        crw_outer_loop(pt->x, pt->Ld, pt->c->p, &v);
        return v;
    }
    crw_flow4(pt->x, pt->Ld, pt->c, dx);
    return dx[3];
}

/* L_c-dddot = dv/dt under exact tracking (generated). */
static double L_c_ddd(event_point_t *pt)
{
    double v_d;
    crw_outer_loop_rate(pt->x, pt->Ld, pt->c->p, &v_d);
    return v_d;
}

/* lambda2 (Section 2.1) and its rate along the flow, both generated. Under tracking
 * (either path, and the phase reset: the control makes L_c-ddot = v) from the compact
 * form, u eliminated through L_c-ddot = v, whose rate derive/ takes along the closed loop
 * and L_d of Eq (26), once per point; for the passive walker along Eq (10) at u = 0, and
 * for the spring-damper with u's own rate. */
static const double *compact_lambda2(event_point_t *pt)
{
    if (!pt->have_lambda2) {
        crw_lambda2_zero_dynamics(pt->x, pt->Ld, pt->c->p, pt->lambda2);
        pt->lambda2[1] = crw_plant_jerk_corrected(pt->c, pt->x, pt->Ld, 1, pt->lambda2[1]);
        pt->have_lambda2 = 1;
    }
    return pt->lambda2;
}

static double lambda2_value(event_point_t *pt)
{
    double l2;
    if (exact(pt->c)) return compact_lambda2(pt)[0];
    crw_lambda2(pt->x, crw_actuator(pt->x, pt->Ld, pt->c), pt->c->p, &l2);
    return l2;
}

static double lambda2_rate(event_point_t *pt)
{
    double rate, du, u_d;
    if (crw_plant_forced(pt->c)) return compact_lambda2(pt)[1];
    const double u = crw_actuator_and_rate(pt->x, pt->Ld, pt->c, &u_d);
    crw_lambda2_rate(pt->x, u, pt->c->p, &rate);
    if (pt->c->mode == CRW_MODE_PASSIVE) return rate;
    crw_lambda2_du(pt->x, u, pt->c->p, &du);        /* u varies along the flow */
    return rate + du * u_d;
}

/* The machine's limits (generated margins). */
static double rail_margin(event_point_t *pt)
{
    double m[2];
    crw_limits(pt->x, 0.0, pt->c->p, m);
    return m[0];
}

static double force_margin(event_point_t *pt)
{
    double m[2];
    crw_limits(pt->x, crw_actuator(pt->x, pt->Ld, pt->c), pt->c->p, m);
    return m[1];
}

/* The step record's markers (Section 4.1): t_w under both readings, the minima of L_c,
 * lambda2's minimum. */
static void mark_t_w(crw_step_t *step, double t, double g_split)
{
    (void)g_split;
    step->t_w = t;
}

static void mark_t_w_vertical(crw_step_t *step, double t, double g_split)
{
    (void)g_split;
    step->t_w_vertical = t;
}

static void mark_t_c(crw_step_t *step, double t, double g_split)
{
    (void)g_split;
    if (step->n_tc < CRW_MAX_TC) step->t_c[step->n_tc++] = t;
}

static void mark_lambda2_min(crw_step_t *step, double t, double lambda2)
{
    if (lambda2 < step->lambda2_min) {
        step->lambda2_min = lambda2;
        step->t_lambda2_min = t;
    }
}

/* The extrema of lambda2, theta1, L_c and L_c-dot are events so that a dip of
 * lambda2 below zero, a grazing touch of a guard on theta1, the pair of zeros of
 * L_c-dot that the post-impact transient makes, or a touch of a rail's end, inside
 * one integrator step, is split out and not passed over. */
const event_t crw_events[N_EV] = {
    [EV_IMPACT] = { .value = impact_guard, .rate = { theta1_d, theta1_d }, .reads = READS_THETA1,
                    .direction = +1, .ends = EV_RESETS, .tol = TOL_T },
    [EV_FALL] = { .value = fall_guard, .rate = { theta1_d, theta1_d }, .reads = READS_THETA1,
                  .direction = -1, .ends = CRW_FELL_BACKWARD, .tol = TOL_T },
    [EV_LIFT] = { .value = lambda2_value, .reads = READS_ALL, .direction = -1,
                  .ends = CRW_LIFT_OFF, .at_start = 1, .tol = TOL_T },
    [EV_RAIL] = { .value = rail_margin, .reads = READS_ALL, .direction = -1,
                  .ends = CRW_RAIL_LIMIT, .at_start = 1, .tol = TOL_T },
    [EV_FORCE] = { .value = force_margin, .reads = READS_ALL, .direction = -1,
                   .ends = CRW_FORCE_LIMIT, .at_start = 1, .tol = TOL_T },
    [EV_TW] = { .value = mid_stance_guard, .rate = { theta1_d, theta1_d },
                .reads = READS_THETA1, .direction = +1, .tol = TOL_T, .mark = mark_t_w },
    [EV_TW_VERTICAL] = { .value = mid_stance_vertical_guard, .rate = { theta1_d, theta1_d },
                         .reads = READS_THETA1, .direction = +1, .tol = TOL_T,
                         .mark = mark_t_w_vertical },
    [EV_TC] = { .value = L_c_d, .rate = { L_c_dd, L_c_dd }, .reads = READS_L_C, .direction = +1,
                .tol = TOL_T, .mark = mark_t_c },
    [EV_L2MIN] = { .value = lambda2_rate, .reads = READS_ALL, .direction = +1, .tol = TOL_T_MIN,
                   .tol_bare = TOL_T_SIGN, .mark = mark_lambda2_min, .splits = BIT(EV_LIFT) },
    [EV_LCD_EXT] = { .value = L_c_dd, .rate = { NULL, L_c_ddd }, .reads = READS_L_C,
                     .direction = 0, .tol = TOL_T_MIN, .splits = BIT(EV_TC) | BIT(EV_LC_EXT),
                     .pairs_only = 1 },
    [EV_LC_EXT] = { .value = L_c_d, .rate = { L_c_dd, L_c_dd }, .reads = READS_L_C,
                    .direction = 0, .tol = TOL_T_MIN, .splits = BIT(EV_RAIL) },
    [EV_TH_EXT] = { .value = theta1_d, .rate = { theta1_dd, theta1_dd }, .reads = READS_ALL,
                    .direction = 0, .tol = TOL_T,
                    .splits = BIT(EV_IMPACT) | BIT(EV_FALL) | BIT(EV_TW)
                               | BIT(EV_TW_VERTICAL) },
};

static int is_live(const events_t *ev, int k) { return (ev->live >> k) & 1u; }

static event_point_t point(const double *x, const double *Ld, const plant_t *c)
{
    event_point_t pt;
    pt.x = x;
    pt.Ld = Ld;
    pt.c = c;
    pt.have_guards = pt.have_lambda2 = 0;
    return pt;
}

static void values(const events_t *ev, const double *x, const double *Ld, const plant_t *c,
                   double *g)
{
    event_point_t pt = point(x, Ld, c);
    for (int i = 0; i < ev->n_live; i++) g[ev->rows[i]] = crw_events[ev->rows[i]].value(&pt);
}

/* The events that count (`counts`), with every event that splits one of them, in turn. */
static unsigned with_splitters(unsigned counts)
{
    for (int pass = 0; pass < N_EV; pass++)
        for (int k = 0; k < N_EV; k++)
            if (crw_events[k].splits & counts) counts |= BIT(k);
    return counts;
}

void crw_events_init(events_t *ev, const double *x, const double *Ld, const plant_t *c,
                     int marks)
{
    event_point_t pt = point(x, Ld, c);
    unsigned ends = 0, marks_too = 0;
    for (int k = 0; k < N_EV; k++) {    /* an event of its own counts if it can fire */
        ev->g[k] = crw_events[k].value(&pt);
        ev->t[k] = ev->g_split[k] = INFINITY;
        if (!isfinite(ev->g[k])) continue;
        if (crw_events[k].ends) ends |= BIT(k);
        if (marks && crw_events[k].mark) marks_too |= BIT(k);
    }
    ev->bare = with_splitters(ends);
    ev->marked = with_splitters(ends | marks_too);
    ev->live = ev->marked;
    ev->n_live = 0;
}

double crw_lambda2_at(const double *x, const double *Ld, const plant_t *c)
{
    event_point_t pt = point(x, Ld, c);
    return lambda2_value(&pt);
}

/* Past zero: on the side the event crosses to. */
static int beyond(int k, double g) { return crw_events[k].direction > 0 ? g >= 0.0 : g < 0.0; }

int crw_events_restart(events_t *ev, const double *x, const double *Ld, const plant_t *c,
                       int marks)
{
    ev->live = marks ? ev->marked : ev->bare;
    ev->marks = marks;
    ev->n_live = 0;
    for (int k = 0; k < N_EV; k++) {
        ev->t[k] = ev->g_split[k] = INFINITY;
        if (is_live(ev, k)) ev->rows[ev->n_live++] = k;
    }
    values(ev, x, Ld, c, ev->g);
    for (int i = 0; i < ev->n_live; i++)
        if (crw_events[ev->rows[i]].at_start && beyond(ev->rows[i], ev->g[ev->rows[i]]))
            return ev->rows[i];
    return -1;
}

/* A point where an event was evaluated: t, the state and L_d there, and what the event
 * computed of them (lambda2, for a minimum of it). */
typedef struct { double t, x[4], Ld[3]; event_point_t at; } kept_t;

/* An event along the dense output. Brent's evaluations keep their last two points, one of
 * which is the zero it returns (the last one, or the one before it when the last was the
 * step of tol across): a split at that zero reads them again. */
typedef struct {
    const event_t *e; plant_t *c; stepper_t *s;
    kept_t kept[2];             /* t NAN: no point kept */
    int newest;
} along_t;

/* The event along the dense output (Brent's method). */
static double value_along(double t, void *va)
{
    along_t *a = (along_t *)va;
    double y[DOP853_NMAX];
    kept_t *k = &a->kept[a->newest ^= 1];
    crw_st_dense(a->s, t, y);
    crw_expand(a->c, t, y, k->x, k->Ld);
    k->t = t;
    k->at = point(k->x, k->Ld, a->c);
    return a->e->value(&k->at);
}

/* The event and its rate along the dense output (Newton's method), reading only what
 * they need: theta1 and theta1-dot are the integrator's own, and on the fast path L_c
 * is in closed form. */
static void value_rate_along(double t, void *va, double *g, double *dg)
{
    const along_t *a = (const along_t *)va;
    double y[DOP853_NMAX], x[4], Ld[3];
    if (a->e->reads == READS_L_C && a->s->taylor) y[0] = y[1] = 0.0;    /* theta1 unread */
    else crw_st_dense(a->s, t, y);
    if (a->e->reads != READS_THETA1) {
        crw_expand(a->c, t, y, x, Ld);
    } else {
        x[0] = y[0];
        x[2] = a->s->taylor ? y[1] : y[2];
    }
    event_point_t pt = point(x, Ld, a->c);
    *g = a->e->value(&pt);
    *dg = a->e->rate[a->s->taylor](&pt);
}

static int crossed(int k, double g0, double g1)
{
    const int direction = crw_events[k].direction;
    if (direction == 0) return (g0 < 0.0) != (g1 < 0.0);
    return direction > 0 ? (g0 < 0.0 && g1 >= 0.0) : (g0 >= 0.0 && g1 < 0.0);
}

/* The zero of event k in [ta, tb] (ga, gb its values there, of opposite signs) to tol:
 * Newton where its rate is known, Brent otherwise; a the evaluations' context. */
static double locate_to(int k, plant_t *c, stepper_t *s, double ta, double tb, double ga,
                        double gb, along_t *a, double tol)
{
    const event_t *e = &crw_events[k];
    a->e = e;
    a->c = c;
    a->s = s;
    a->kept[0].t = a->kept[1].t = NAN;
    a->newest = 0;
    return e->rate[s->taylor] ? crw_root_newton(value_rate_along, a, ta, tb, ga, gb, tol)
                              : crw_root_brent(value_along, a, ta, tb, ga, gb, tol);
}

/* locate_to at the event's own tolerance. */
static double locate(int k, plant_t *c, stepper_t *s, double ta, double tb, double ga, double gb,
                     along_t *a)
{
    return locate_to(k, c, s, ta, tb, ga, gb, a, crw_events[k].tol);
}

/* Event j again, once an extremum of its g at t_x inside [t_old, t] is known (g_x,
 * its value there): the first zero is in [t_old, t_x] if it crosses there (through
 * and back, unseen at the ends), else in [t_x, t] if not found already. */
static double split(int j, plant_t *c, stepper_t *s, double t_x, double g_x, double g_old,
                    double g_new, double t_found, along_t *a)
{
    if (crossed(j, g_old, g_x)) return locate(j, c, s, st_t_old(s), t_x, g_old, g_x, a);
    if (t_found == INFINITY && crossed(j, g_x, g_new)) return locate(j, c, s, t_x, st_t(s), g_x,
                                                                     g_new, a);
    return t_found;
}

/* Event k is the rate of the events it splits: their pair of zeros can hide in the step
 * only if one keeps its sign at the ends and turns towards zero. */
static int pair_possible(const events_t *ev, int k, const double *g_new)
{
    for (int j = 0; j < N_EV; j++)
        if ((crw_events[k].splits & ev->live & BIT(j)) && (ev->g[j] < 0.0) == (g_new[j] < 0.0)
            && (ev->g[j] < 0.0) != (ev->g[k] < 0.0))
            return 1;
    return 0;
}

/* The point where event k's zero t[k] was located: one of its location's last two, or the
 * state there anew (into xe, Lde). */
static event_point_t point_at(const events_t *ev, int k, const along_t *a, plant_t *c,
                              stepper_t *s, double *xe, double *Lde)
{
    if (a->kept[0].t == ev->t[k]) return a->kept[0].at;
    if (a->kept[1].t == ev->t[k]) return a->kept[1].at;
    crw_state_at(s, c, ev->t[k], xe, Lde);
    return point(xe, Lde, c);
}

/* Whether event k's zero, located to tol_bare only, leaves in doubt what a location to tol
 * would give its split: a split event's value at it (pt) too close to zero to keep the sign
 * it has at k's exact zero, or a zero of that event to locate on either side of it (whose
 * bracket, and so its bits, would move with it). */
static int split_in_doubt(const events_t *ev, int k, event_point_t *pt, const double *g_new)
{
    const double margin = SIGN_MARGIN * fabs(crw_events[k].value(pt)) * crw_events[k].tol_bare;
    for (int j = 0; j < N_EV; j++) {
        if (!(crw_events[k].splits & ev->live & BIT(j))) continue;
        const double g_x = crw_events[j].value(pt);
        if (!(fabs(g_x) > margin) || crossed(j, ev->g[j], g_x)
            || (ev->t[j] == INFINITY && crossed(j, g_x, g_new[j])))
            return 1;
    }
    return 0;
}

int crw_events_scan(events_t *ev, plant_t *c, stepper_t *s, const double *x, const double *Ld)
{
    const double t_old = st_t_old(s), t = st_t(s);
    double g_new[N_EV];
    along_t along[N_EV];        /* each location's last point */
    int coarse[N_EV];           /* located to tol_bare */
    memcpy(g_new, ev->g, sizeof g_new);
    values(ev, x, Ld, c, g_new);
    for (int i = 0; i < ev->n_live; i++) {
        const int k = ev->rows[i];
        ev->t[k] = ev->g_split[k] = INFINITY;
        coarse[k] = 0;
        if (!crossed(k, ev->g[k], g_new[k])) continue;
        if (crw_events[k].pairs_only && !pair_possible(ev, k, g_new)) continue;
        coarse[k] = !ev->marks && crw_events[k].tol_bare > 0.0;
        ev->t[k] = locate_to(k, c, s, t_old, t, ev->g[k], g_new[k], &along[k],
                             coarse[k] ? crw_events[k].tol_bare : crw_events[k].tol);
    }
    for (int i = 0; i < ev->n_live; i++) {  /* in row order: a split event may split in turn */
        const int k = ev->rows[i];
        if (ev->t[k] == INFINITY) continue;
        const unsigned targets = crw_events[k].splits & ev->live;
        if (!targets) continue;
        double xe[4], Lde[3];
        event_point_t pt = point_at(ev, k, &along[k], c, s, xe, Lde);
        if (coarse[k] && split_in_doubt(ev, k, &pt, g_new)) {   /* as if never coarse */
            ev->t[k] = locate(k, c, s, t_old, t, ev->g[k], g_new[k], &along[k]);
            pt = point_at(ev, k, &along[k], c, s, xe, Lde);
        }
        for (int j = N_EV - 1; j >= 0; j--) {
            if (!(targets & BIT(j))) continue;
            const double g_x = crw_events[j].value(&pt);
            ev->g_split[k] = g_x;
            ev->t[j] = split(j, c, s, ev->t[k], g_x, ev->g[j], g_new[j], ev->t[j], &along[j]);
        }
    }
    memcpy(ev->g, g_new, sizeof g_new);
    int first = -1;
    for (int i = 0; i < ev->n_live; i++) {
        const int k = ev->rows[i];
        if (ev->t[k] < INFINITY && crw_events[k].ends && (first < 0 || ev->t[k] < ev->t[first]))
            first = k;
    }
    return first;
}

void crw_impact_reset(stepper_t *s, plant_t *c, double t_i, double *x, const double *Ld,
                  double *jac, double *xp)
{
    double theta1[2];
    crw_impact_posture(c->p, theta1);
    x[0] = theta1[0];                       /* on the guard exactly */
    crw_impact(x, c->p, xp);
    if (!c->variational) return;
    double Phi[16], fm[4], D[16], J[16];
    crw_st_fundamental(s, c, t_i, Phi);
    crw_flow4(x, Ld, c, fm);
    crw_impact_jacobian(x, c->p, D);
    crw_saltation_step(Phi, c->f0, fm, D, J);
    if (crw_plant_resets(c)) {
        /* The flow depends on t only through t - t_r, and t_r is the step's start: a
         * later start shifts the whole step in time (dx+/dt0 = 0, dt_i/dt0 = 1), where
         * crw_saltation_step's -Phi f0 assumes a forcing fixed in absolute time. */
        J[3] = J[7] = J[11] = 0.0;
        J[15] = 1.0;
    }
    crw_mat4_left_multiply(J, jac);
}
