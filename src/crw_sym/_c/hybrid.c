/* The hybrid integrator's run: DOP853 over Eq (10) whole (the general path) or the
 * Taylor series of the zero dynamics (the fast path), one integrator step at a time,
 * the events of events.h located in each step and never stepped over; the step
 * records and the samples. The return map and the sensitivity run are runs of it. See
 * hybrid.h and sensitivity.h. */
#include <math.h>
#include <string.h>
#include "augment.h"
#include "crw_model.h"
#include "events.h"
#include "hybrid.h"
#include "mode.h"
#include "plant.h"
#include "sensitivity.h"
#include "status.h"
#include "stepper.h"
#include "tally.h"

const crw_status_text_t crw_status_texts[CRW_N_STATUS] = {
    [CRW_T_END] = { "walking", "reached t_end walking" },
    [CRW_FELL_BACKWARD] = { "fell_backward",
                            "fell backward: theta1 returned to phi - alpha before the next "
                            "impact" },
    [CRW_LIFT_OFF] = { "lift_off",
                       "lifted off: the rear tip's ground reaction lambda2 reached zero" },
    [CRW_STEP_LIMIT] = { "step_limit", "recorded max_steps steps before t_end" },
    [CRW_NONFINITE] = { "non_finite", "a non-finite state appeared" },
    [CRW_UNDERFLOW] = { "step_underflow", "the integrator's step size underflowed" },
    [CRW_STEP_TIME] = { "step_too_long", "a step lasted longer than the longest allowed" },
    [CRW_RAIL_LIMIT] = { "rail_limit",
                         "the wobbling mass reached an end of its rail, |L_c| = L_rail / 2" },
    [CRW_FORCE_LIMIT] = { "force_limit",
                          "the control asked for more force than the actuator's u_max" },
};

/* The longest step: L_c_d and lambda2 follow the forcing (period 1/f_c), whose
 * zeros are half a period apart; capping the step at a quarter period keeps two sign
 * changes of their forced part out of a single step, with a factor two to spare. */
static double max_step(const double *p)
{
    return p[CRW_P_F_C] > 0.0 ? 0.25 / p[CRW_P_F_C] : INFINITY;
}

/* A new step from t, with the events' values there, its markers located and its tally
 * begun if it will be recorded (the tally if asked for); the first terminal event already
 * past zero, or -1. */
static int begin_step(crw_step_t *step, double t, const double *x, const double *Ld,
                      const crw_options_t *o, plant_t *c, events_t *ev, tally_t *ty)
{
    memset(step, 0, sizeof *step);
    step->t_start = t;
    step->t_w = step->t_w_vertical = NAN;
    const int recorded = t >= o->t_record;      /* as end_step records it */
    const int first = crw_events_restart(ev, x, Ld, c, recorded);
    step->lambda2_min = ev->g[EV_LIFT];
    step->t_lambda2_min = t;
    ty->on = o->tally && recorded;
    crw_tally_begin(ty, step, t, x, Ld, c);
    return first;
}

static int finite4(const double *x)
{
    return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) && isfinite(x[3]);
}

/* One row of samples[]: the state by dense output, and what the figures show unless
 * only the state is asked for (the rest of the row then left untouched: u and lambda2
 * are most of a row's cost); on the sensitivity run the state and its sensitivities. */
static void sample(stepper_t *s, plant_t *c, double t, int state_only, double *row)
{
    double Ld[3] = { 0.0, 0.0, 0.0 };
    if (c->aug) {
        crw_aug_sample(s, t, row);
        return;
    }
    row[0] = t;
    crw_state_at(s, c, t, row + 1, Ld);
    if (state_only) return;
    row[5] = crw_actuator(row + 1, Ld, c);
    row[6] = crw_lambda2_at(row + 1, Ld, c);
    if (!crw_plant_forced(c)) crw_desired(t, c->p, Ld);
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

/* A run between two of its integrator steps: all that its loop keeps across them, so that
 * runs can be advanced together, a step of each in turn (crw_run_batch). A flight does not
 * move in memory once launched: its stepper points into its plant. */
typedef struct {
    const crw_options_t *o;
    crw_step_t *steps;
    double *samples, *jac;
    crw_aug_t *aug;
    crw_run_t *run;
    plant_t ctx;
    stepper_t s;
    events_t ev;
    crw_step_t cur;
    tally_t ty;
    double x[4], Ld[3], t_fail, h_max;
    long js, width;
    int first;                  /* the terminal event that ended the flow, or -1 */
    int over;                   /* nonzero: the run has ended (its status set) */
} flight_t;

/* The run from (o->t0, x0) set up to its first step; on the sensitivity run's augmented
 * plant when aug is not NULL. */
static void launch(flight_t *f, const double *p, const double *x0, const crw_options_t *o,
                   crw_step_t *steps, double *samples, double *jac, crw_aug_t *aug,
                   crw_run_t *run)
{
    f->o = o;
    f->steps = steps;
    f->samples = samples;
    f->jac = jac;
    f->aug = aug;
    f->run = run;
    f->js = 0;
    f->over = 0;
    f->t_fail = NAN;
    crw_plant_init(&f->ctx, p, o->mode, o->t0, jac != NULL);
    f->ctx.aug = aug;
    f->width = aug ? CRW_SENS_NSAMPLE : CRW_NSAMPLE;
    f->Ld[0] = f->Ld[1] = f->Ld[2] = 0.0;
    memset(run, 0, sizeof *run);
    f->h_max = max_step(p);
    crw_st_init(&f->s, &f->ctx, o->t0, x0, o->rtol, o->atol);
    crw_expand(&f->ctx, o->t0, st_y(&f->s), f->x, f->Ld);
    crw_events_init(&f->ev, f->x, f->Ld, &f->ctx, steps != NULL);  /* markers only for records */
    f->first = begin_step(&f->cur, o->t0, f->x, f->Ld, o, &f->ctx, &f->ev, &f->ty);
    run->status = CRW_T_END;
    if (f->first >= 0) {
        run->status = crw_events[f->first].ends;
        f->t_fail = o->t0;
    }
}

/* Whether the run takes another integrator step. */
static int flying(const flight_t *f)
{
    return !f->over && f->first < 0 && st_t(&f->s) < f->o->t_end;
}

/* The end of the next integrator step at the latest. */
static double step_end(const flight_t *f)
{
    return fmin(f->o->t_end, st_t(&f->s) + f->h_max);
}

/* After an integrator step (rc: crw_st_step's): the events in it, its samples and markers,
 * then the step record's update, the impact and its reset, or the run's end. */
static void land(flight_t *f, int rc)
{
    const crw_options_t *o = f->o;
    plant_t *c = &f->ctx;
    stepper_t *s = &f->s;
    crw_step_t *cur = &f->cur;
    crw_run_t *run = f->run;
    double *x = f->x, *Ld = f->Ld;
    const double t = st_t(s), t_old = st_t_old(s);
    if (rc == 0) crw_expand(c, t, st_y(s), x, Ld);
    if (rc == 2 || (rc == 0 && !finite4(x))) {
        run->status = CRW_NONFINITE;
        f->over = 1;
        return;
    }
    if (rc == 1) {
        run->status = CRW_UNDERFLOW;
        f->over = 1;
        return;
    }
    f->first = crw_events_scan(&f->ev, c, s, x, Ld);
    const int first = f->first;
    const double t_cut = first >= 0 ? f->ev.t[first] : t;
    for (; f->js < o->n_samples && o->t_samples[f->js] <= t_cut; f->js++)
        if (o->t_samples[f->js] >= t_old)
            sample(s, c, o->t_samples[f->js], o->samples_of_state,
                   f->samples + f->width * f->js);
    /* Markers up to the first terminal event (each kind once per step). */
    for (int k = 0; k < N_EV; k++)
        if (crw_events[k].mark && f->ev.t[k] <= t_cut)
            crw_events[k].mark(cur, f->ev.t[k], f->ev.g_split[k]);
    if (first < 0) {                 /* no terminal event: lambda2 at the step end */
        if (f->ev.g[EV_LIFT] < cur->lambda2_min) {
            cur->lambda2_min = f->ev.g[EV_LIFT];
            cur->t_lambda2_min = t;
        }
        crw_tally_span(&f->ty, cur, s, c, t, x, Ld);
        if (t - cur->t_start > o->t_max_step) {
            run->status = CRW_STEP_TIME;
            f->over = 1;
        }
        return;
    }
    crw_state_at(s, c, t_cut, x, Ld);
    const double l2 = first == EV_LIFT ? 0.0 : crw_lambda2_at(x, Ld, c);
    if (l2 < cur->lambda2_min) {
        cur->lambda2_min = l2;
        cur->t_lambda2_min = t_cut;
    }
    if (crw_events[first].ends != EV_RESETS) {
        run->status = crw_events[first].ends;
        f->t_fail = t_cut;
        f->over = 1;
        return;
    }
    double xp[4];
    crw_impact_reset(s, c, t_cut, x, Ld, f->jac, xp);
    if (f->aug) crw_aug_jump(f->aug, s, c, t_cut, x);
    crw_tally_span(&f->ty, cur, s, c, t_cut, x, Ld);    /* x on the guard, just before */
    crw_tally_impact(&f->ty, cur, x, xp, c);
    end_step(cur, t_cut, x, xp, o, f->steps, run);
    memcpy(x, xp, sizeof xp);
    crw_st_reset(s, c, t_cut, xp);
    crw_plant_desired(c, t_cut, Ld);     /* the phase reset's L_d restarted */
    f->first = begin_step(cur, t_cut, x, Ld, o, c, &f->ev, &f->ty);
    if (f->first >= 0) {                /* a limit passed at the reset itself */
        run->status = crw_events[f->first].ends;
        f->t_fail = t_cut;
    } else if (run->n_recorded >= o->max_steps) {
        run->status = CRW_STEP_LIMIT;
        f->over = 1;
    }
}

/* The run's final state and counts. */
static void finish(flight_t *f)
{
    crw_run_t *run = f->run;
    const stepper_t *s = &f->s;
    run->t_final = isnan(f->t_fail) ? st_t(s) : f->t_fail;
    memcpy(run->x_final, f->x, sizeof run->x_final);
    run->nfev = s->taylor ? s->tl.nseries : s->d.nfev;
    run->naccept = s->taylor ? s->tl.nsteps : s->d.naccept;
    run->nreject = s->taylor ? 0 : s->d.nreject;
}

/* crw_run, on the sensitivity run's augmented plant when aug is not NULL. */
static void run_hybrid(const double *p, const double *x0, const crw_options_t *o,
                       crw_step_t *steps, double *samples, double *jac, crw_aug_t *aug,
                       crw_run_t *run)
{
    flight_t f;
    launch(&f, p, x0, o, steps, samples, jac, aug, run);
    while (flying(&f)) land(&f, crw_st_step(&f.s, &f.ctx, step_end(&f)));
    finish(&f);
}

void crw_run(const double *p, const double *x0, const crw_options_t *o, crw_step_t *steps,
             double *samples, double *jac, crw_run_t *run)
{
    run_hybrid(p, x0, o, steps, samples, jac, NULL, run);
}

/* Whether a run can take a lane: the fast path's plain series (crw_run_batch's runs have
 * no variations). */
static int takes_a_lane(const crw_options_t *o) { return o->mode == CRW_MODE_TRACKING_EXACT; }

/* The next run of the batch that takes a lane (from *next on) launched into f: 1, or 0
 * when none is left. A run that ends at its start is finished on the way. */
static int board(flight_t *f, int n, const double *const *p, const double *const *x0,
                 const crw_options_t *o, crw_step_t *const *steps, double *const *samples,
                 crw_run_t *runs, int *next)
{
    for (; *next < n; ++*next) {
        const int i = *next;
        if (!takes_a_lane(&o[i])) continue;
        launch(f, p[i], x0[i], &o[i], steps ? steps[i] : NULL, samples ? samples[i] : NULL,
               NULL, NULL, &runs[i]);
        if (flying(f)) {
            ++*next;
            return 1;
        }
        finish(f);
    }
    return 0;
}

void crw_run_batch(int n, const double *const *p, const double *const *x0,
                   const crw_options_t *o, crw_step_t *const *steps, double *const *samples,
                   crw_run_t *runs)
{
    enum { L = CRW_LANES, NC = CRW_ZERO_DYNAMICS_TAYLOR_NC };
    for (int i = 0; i < n; i++)         /* the general path's runs, one at a time */
        if (!takes_a_lane(&o[i]))
            run_hybrid(p[i], x0[i], &o[i], steps ? steps[i] : NULL,
                       samples ? samples[i] : NULL, NULL, NULL, &runs[i]);
    flight_t lane[L];
    int busy[L], next = 0;
    for (int l = 0; l < L; l++) busy[l] = board(&lane[l], n, p, x0, o, steps, samples, runs, &next);
    double V[L * TAYLOR_NMAX], Y[L * TAYLOR_NMAX], C[L * NC], t_max[L];
    for (;;) {
        int order = 0, stepping[L], n_stepping = 0, any = 0;
        for (int l = 0; l < L; l++) any |= busy[l];
        if (!any) break;
        for (int l = 0; l < L; l++) {   /* each lane's series input; or its step refused */
            stepping[l] = 0;
            if (!busy[l]) continue;
            flight_t *f = &lane[l];
            taylor_t *tl = &f->s.tl;
            t_max[l] = step_end(f);
            if (!(t_max[l] > tl->t)) {  /* as crw_taylor_step refuses it */
                land(f, 1);
                continue;
            }
            crw_plant_series_input(&f->ctx, tl->t, tl->y, tl->order + 1, tl->Y);
            stepping[l] = 1;
            n_stepping++;
            if (tl->order + 1 > order) order = tl->order + 1;
        }
        if (n_stepping == 1) {          /* one run left stepping: its series alone */
            for (int l = 0; l < L; l++)
                if (stepping[l])
                    crw_zero_dynamics_taylor(lane[l].ctx.V, lane[l].s.tl.order + 1,
                                             lane[l].ctx.C, lane[l].s.tl.Y);
        } else if (n_stepping > 1) {
            /* The lanes' arrays: a run's own V and C, zeros in an idle lane and past a
             * run's own order (the coefficients below it never read them). */
            for (int l = 0; l < L; l++) {
                const plant_t *c = &lane[l].ctx;
                const int own = stepping[l] ? lane[l].s.tl.order + 1 : 0;
                for (int k = 0; k + 2 <= order; k++) V[L * k + l] = k + 2 <= own ? c->V[k] : 0.0;
                for (int i = 0; i < NC; i++) C[L * i + l] = own ? c->C[i] : 0.0;
                Y[l] = own ? lane[l].s.tl.Y[0] : 0.0;
                Y[L + l] = own ? lane[l].s.tl.Y[1] : 0.0;
            }
            crw_zero_dynamics_taylor_lanes(V, order, C, Y);
        }
        for (int l = 0; l < L; l++) {
            if (!busy[l]) continue;
            flight_t *f = &lane[l];
            if (stepping[l]) {
                taylor_t *tl = &f->s.tl;
                if (n_stepping > 1)
                    for (int k = 2; k <= tl->order + 1; k++) tl->Y[k] = Y[L * k + l];
                land(f, crw_st_step_from_series(&f->s, &f->ctx, t_max[l]));
            }
            if (!flying(f)) {
                finish(f);
                busy[l] = board(f, n, p, x0, o, steps, samples, runs, &next);
            }
        }
    }
}

void crw_return_map(const double *p, int mode, const double *z0, int n, double rtol,
                    double atol, double t_max_step, int with_jacobian, crw_map_t *out)
{
    double theta1[2];
    crw_impact_posture(p, theta1);
    const double x0[4] = { theta1[1], z0[0], z0[1], z0[2] };   /* just after an impact */
    crw_run_t run;
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 4; i++) out->jac[5 * i] = 1.0;
    memcpy(out->z, z0, sizeof out->z);
    const crw_options_t o = { .mode = mode, .t0 = z0[3], .t_end = INFINITY,
                              .t_record = z0[3], .rtol = rtol, .atol = atol, .max_steps = n,
                              .t_max_step = t_max_step };
    run_hybrid(p, x0, &o, NULL, NULL, with_jacobian ? out->jac : NULL, NULL, &run);
    out->status = run.status == CRW_STEP_LIMIT ? CRW_T_END : run.status;   /* all n made */
    out->n_done = (int)run.n_steps;
    if (out->n_done > 0) {
        out->z[0] = run.last.L_c_impact;       /* continuous across the impact (Eq 21) */
        out->z[1] = run.last.theta1_d_plus;
        out->z[2] = run.last.L_c_d_plus;
        out->z[3] = run.last.t_impact;
    }
    out->nfev = run.nfev;
}

void crw_sensitivity(const double *p, int mode, const double *z0, int n, double rtol,
                     double atol, double t_max_step, const double *t_samples, long n_samples,
                     double *samples, double *impacts, double *out, crw_run_t *run)
{
    crw_aug_t aug;
    double x0[4];
    crw_aug_begin(&aug, p, mode, z0, impacts, x0);
    /* Every step tallied: the works are the sums of its pieces (augment.h). */
    const crw_options_t o = { .mode = mode, .t0 = z0[3], .t_end = INFINITY,
                              .t_record = z0[3], .tally = 1, .rtol = rtol, .atol = atol,
                              .max_steps = n, .t_max_step = t_max_step,
                              .t_samples = t_samples, .n_samples = n_samples };
    run_hybrid(p, x0, &o, NULL, samples, NULL, &aug, run);
    if (run->status == CRW_STEP_LIMIT) run->status = CRW_T_END;     /* all n made */
    if (run->n_steps == n) crw_aug_finish(&aug, out);
}
