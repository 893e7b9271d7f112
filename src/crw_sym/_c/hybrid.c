/* The hybrid integrator's run: DOP853 over Eq (10) whole (the general path) or the
 * Taylor series of the zero dynamics (the fast path), one integrator step at a time,
 * the events of events.h located in each step and never stepped over; the step
 * records and the samples. See hybrid.h. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "events.h"
#include "hybrid.h"
#include "mode.h"
#include "plant.h"
#include "status.h"
#include "stepper.h"
#include "tally.h"

static const char *const status_names[CRW_N_STATUS] = {
    [CRW_T_END] = "walking", [CRW_FELL_BACKWARD] = "fell_backward",
    [CRW_LIFT_OFF] = "lift_off", [CRW_STEP_LIMIT] = "step_limit",
    [CRW_NONFINITE] = "non_finite", [CRW_UNDERFLOW] = "step_underflow",
    [CRW_STEP_TIME] = "step_too_long", [CRW_RAIL_LIMIT] = "rail_limit",
    [CRW_FORCE_LIMIT] = "force_limit",
};

const char *crw_status_name(int status)
{
    return status >= 0 && status < CRW_N_STATUS ? status_names[status] : NULL;
}

/* The longest step: L_c_d and lambda2 follow the forcing (period 1/f_c), whose
 * zeros are half a period apart; capping the step at a quarter period keeps two sign
 * changes of their forced part out of a single step, with a factor two to spare. */
static double max_step(const double *p)
{
    return p[CRW_P_F_C] > 0.0 ? 0.25 / p[CRW_P_F_C] : INFINITY;
}

/* A new step from t, with the events' values there and its tally begun if it will be
 * recorded and the tally is asked for; the first terminal event already past zero, or
 * -1. */
static int begin_step(crw_step_t *step, double t, const double *x, const double *Ld,
                      const crw_options_t *o, plant_t *c, events_t *ev, tally_t *ty)
{
    memset(step, 0, sizeof *step);
    step->t_start = t;
    step->t_w = step->t_w_vertical = NAN;
    const int first = events_restart(ev, x, Ld, c);
    step->lambda2_min = ev->g[EV_LIFT];
    step->t_lambda2_min = t;
    ty->on = o->tally && t >= o->t_record;      /* as end_step records it */
    tally_begin(ty, step, t, x, Ld, c);
    return first;
}

static int finite4(const double *x)
{
    return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) && isfinite(x[3]);
}

/* One row of samples[]: the state by dense output, and what the figures show. */
static void sample(stepper_t *s, plant_t *c, double t, double *row)
{
    double Ld[3] = { 0.0, 0.0, 0.0 };
    row[0] = t;
    state_at(s, c, t, row + 1, Ld);
    row[5] = actuator(row + 1, Ld, c);
    row[6] = lambda2_at(row + 1, Ld, c);
    if (!plant_forced(c)) crw_desired(t, c->p, Ld);
    row[7] = Ld[0] - row[2];
}

/* The step ends at its impact (t_i; x just before, xp just after): recorded. */
static void end_step(crw_step_t *step, double t_i, const double *x, const double *xp,
                     const crw_options_t *o, crw_step_t *steps, crw_run_t *run)
{
    step->t_impact = t_i;
    step->theta1_d_minus = x[2];
    step->theta1_d_plus = xp[2];
    step->L_c_d_minus = x[3];
    step->L_c_d_plus = xp[3];
    step->L_c_impact = x[1];
    run->n_steps++;
    run->last = *step;
    if (step->t_start >= o->t_record) {
        if (steps) steps[run->n_recorded] = *step;
        run->n_recorded++;
    }
}

void crw_run(const double *p, const double *x0, const crw_options_t *o, crw_step_t *steps,
             double *samples, double *jac, crw_run_t *run)
{
    long js = 0;
    plant_t ctx;
    plant_init(&ctx, p, o->mode, o->t0, jac != NULL);
    stepper_t s;
    events_t ev;
    crw_step_t cur;
    tally_t ty;
    double x[4], Ld[3] = { 0.0, 0.0, 0.0 }, t_fail = NAN;
    memset(run, 0, sizeof *run);
    const double h_max = max_step(p);
    st_init(&s, &ctx, o->t0, x0, o->rtol, o->atol);
    expand(&ctx, o->t0, st_y(&s), x, Ld);
    events_init(&ev, x, Ld, &ctx);
    int first = begin_step(&cur, o->t0, x, Ld, o, &ctx, &ev, &ty);
    run->status = CRW_T_END;
    if (first >= 0) {
        run->status = crw_events[first].ends;
        t_fail = o->t0;
    }
    while (first < 0 && st_t(&s) < o->t_end) {
        int rc = st_step(&s, &ctx, fmin(o->t_end, st_t(&s) + h_max));
        const double t = st_t(&s), t_old = st_t_old(&s);
        if (rc == 0) expand(&ctx, t, st_y(&s), x, Ld);
        if (rc == 2 || (rc == 0 && !finite4(x))) { run->status = CRW_NONFINITE; break; }
        if (rc == 1) { run->status = CRW_UNDERFLOW; break; }
        first = events_scan(&ev, &ctx, &s, x, Ld);
        const double t_cut = first >= 0 ? ev.t[first] : t;
        for (; js < o->n_samples && o->t_samples[js] <= t_cut; js++)
            if (o->t_samples[js] >= t_old)
                sample(&s, &ctx, o->t_samples[js], samples + CRW_NSAMPLE * js);
        /* Markers up to the first terminal event (each kind once per step). */
        for (int k = 0; k < N_EV; k++)
            if (crw_events[k].mark && ev.t[k] <= t_cut)
                crw_events[k].mark(&cur, ev.t[k], ev.g_split[k]);
        if (first < 0) {                 /* no terminal event: lambda2 at the step end */
            if (ev.g[EV_LIFT] < cur.lambda2_min) {
                cur.lambda2_min = ev.g[EV_LIFT];
                cur.t_lambda2_min = t;
            }
            tally_span(&ty, &cur, &s, &ctx, t, x, Ld);
            if (t - cur.t_start > o->t_max_step) { run->status = CRW_STEP_TIME; break; }
            continue;
        }
        state_at(&s, &ctx, t_cut, x, Ld);
        const double l2 = first == EV_LIFT ? 0.0 : lambda2_at(x, Ld, &ctx);
        if (l2 < cur.lambda2_min) {
            cur.lambda2_min = l2;
            cur.t_lambda2_min = t_cut;
        }
        if (crw_events[first].ends != EV_RESETS) {
            run->status = crw_events[first].ends;
            t_fail = t_cut;
            break;
        }
        double xp[4];
        impact_reset(&s, &ctx, t_cut, x, Ld, jac, xp);
        tally_span(&ty, &cur, &s, &ctx, t_cut, x, Ld);     /* x on the guard, just before */
        tally_impact(&ty, &cur, x, xp, &ctx);
        end_step(&cur, t_cut, x, xp, o, steps, run);
        memcpy(x, xp, sizeof x);
        st_reset(&s, &ctx, t_cut, xp);
        plant_desired(&ctx, t_cut, Ld);     /* the phase reset's L_d restarted */
        first = begin_step(&cur, t_cut, x, Ld, o, &ctx, &ev, &ty);
        if (first >= 0) {               /* a limit passed at the reset itself */
            run->status = crw_events[first].ends;
            t_fail = t_cut;
        } else if (run->n_recorded >= o->max_steps) {
            run->status = CRW_STEP_LIMIT;
            break;
        }
    }
    run->t_final = isnan(t_fail) ? st_t(&s) : t_fail;
    memcpy(run->x_final, x, sizeof run->x_final);
    run->nfev = s.taylor ? s.tl.nseries : s.d.nfev;
    run->naccept = s.taylor ? s.tl.nsteps : s.d.naccept;
    run->nreject = s.taylor ? 0 : s.d.nreject;
}
