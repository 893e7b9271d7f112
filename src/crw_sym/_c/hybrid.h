/* The hybrid walker of Sections 2-3: one call integrates a whole run, flow (Eq 10
 * closed by Eqs 24-26) and events (events.h: the impact and its reset, Eqs 16, 20,
 * 21; falling backward, lift-off, the rail's ends, the force limit; the markers t_w
 * (under both readings) and t_c of Section 4.1), and fills step records, with each
 * recorded step's efficiency (tally.h) when asked. The return map (below) and the
 * sensitivity run (sensitivity.h) are runs of the same loop. */
#ifndef CRW_HYBRID_H
#define CRW_HYBRID_H

enum { CRW_MAX_TC = 8 };        /* minima of L_c recorded per step */

#define CRW_NSAMPLE 8            /* t, theta1, L_c, theta1_d, L_c_d, u, lambda2, L_d - L_c */

typedef struct {                /* one step: from an impact to the next */
    double t_start, t_impact;   /* the step's first instant and its ending impact */
    double theta1_d_minus, theta1_d_plus, L_c_d_minus, L_c_d_plus;   /* at t_impact */
    double L_c_impact;          /* L_c at t_impact (continuous, Eq 21) */
    double t_w;                 /* theta1 = phi: the body CoM farthest from the floor */
    double t_w_vertical;        /* theta1 = 0: the body CoM highest in the vertical */
    double t_c[CRW_MAX_TC];     /* minima of L_c (L_c_d = 0 upward) within the step */
    int n_tc;
    double lambda2_min;         /* smallest lambda2 in the step (its minima are located) */
    /* The efficiency (tally.h, derive/energy.py), NaN in a step not tallied (see
     * crw_options_t.tally) [J]: the actuator's work, integral of P = u L_c_d, of
     * max(P, 0) and of |P|; gravity's work over the flow; the impact loss T(x-) - T(x+). */
    double work, work_positive, work_absolute, gravity_work, impact_loss;
    double u_peak, t_u_peak;    /* the largest |u| [N] (the first instant included), located */
    double L_c_min, t_L_c_min, L_c_max, t_L_c_max;      /* the rail travel [m], located */
    double t_lambda2_min;       /* the time of lambda2_min */
} crw_step_t;

typedef struct {
    int status;                 /* a crw_status (status.h) */
    double t_final;             /* t_end, or the time of the failure */
    double x_final[4];
    long n_steps, n_recorded;   /* steps completed; of them, recorded in steps[] */
    crw_step_t last;            /* the last step completed (if n_steps > 0) */
    long nfev, naccept, nreject;
} crw_run_t;

typedef struct {
    int mode;                   /* a crw_mode (mode.h) */
    double t0, t_end;           /* [s] the run's start and end */
    double t_record;            /* the steps that start at or after it are recorded */
    int tally;                  /* nonzero: the recorded steps' efficiency is tallied */
    double rtol, atol;
    long max_steps;             /* CRW_STEP_LIMIT once so many steps are recorded */
    double t_max_step;          /* [s] CRW_STEP_TIME for a step longer; INFINITY: none */
    const double *t_samples;    /* n_samples increasing times for samples[] */
    long n_samples;
    int samples_of_state;       /* nonzero: a row of samples[] holds t and the state only */
} crw_options_t;

/* Integrate from (o->t0, x0) with parameters p (layout of crw_model.h). Records the
 * completed steps that start at or after o->t_record into steps[] (which may be NULL:
 * the steps are then counted, not stored, and the markers t_w, t_c not located), their
 * efficiency tallied when o->tally is nonzero (its root finding is a large share of a
 * run's cost, which a step nobody reads, a transient's, need not pay); writes the state
 * at the times o->t_samples[] into samples[] (CRW_NSAMPLE columns a row, row-major, the
 * first five only when o->samples_of_state is nonzero; rows past the end of the run, and
 * columns not asked for, are left untouched; at an impact instant the pre-impact state is
 * given). When jac is not NULL (either path: Eq 10's on the general one, the zero
 * dynamics' on the fast one, taylor_var.h), the variational equations are
 * integrated alongside and, at every impact, the step's Jacobian in z = (L_c,
 * theta1_d, L_c_d, t) just after an impact (saltation.h) is multiplied into jac
 * (row-major 4x4). */
void crw_run(const double *p, const double *x0, const crw_options_t *o, crw_step_t *steps,
             double *samples, double *jac, crw_run_t *run);

/* crw_run for each of n runs, i = 0..n-1: parameters p[i], start x0[i], options o[i],
 * records into steps[i] and samples into samples[i] (steps or samples NULL: none for any
 * run; an entry NULL: none for that run), its end into runs[i]; no variations. The runs on
 * the fast path advance CRW_LANES at a time, a step of each in turn, their series
 * computed together (crw_zero_dynamics_taylor_lanes): each run's records, samples and
 * end are those of crw_run to the bit, whatever the batch. */
void crw_run_batch(int n, const double *const *p, const double *const *x0,
                   const crw_options_t *o, crw_step_t *const *steps, double *const *samples,
                   crw_run_t *runs);

/* The return map of the gait: from just after one impact to just after the n-th next, in
 * the coordinates z = (L_c, theta1_d, L_c_d, t) of the state just after an impact
 * (theta1+ = phi - alpha always, Eq 21) and its time; with its Jacobian from the
 * variational equations (of Eq 10 closed by Eqs 24-26, or of the zero dynamics under
 * exact tracking), and the saltation at every impact. */
typedef struct {
    int status;                 /* a crw_status (status.h): CRW_T_END when all n steps were made */
    int n_done;                 /* impacts reached */
    double z[4];                /* after the last impact reached */
    double jac[16];             /* dz/dz0, row-major, over the impacts reached */
    long nfev;
} crw_map_t;

/* P^n(z0) for parameters p (layout of crw_model.h) under u of Eqs (24)-(26), on the
 * path mode selects (a crw_mode of mode.h: CRW_MODE_TRACKING, the general path, Eq 10
 * integrated whole; CRW_MODE_TRACKING_EXACT, the fast path) at tolerances rtol, atol;
 * the Jacobian is integrated alongside when with_jacobian is nonzero. A step may last
 * at most t_max_step seconds (else status CRW_STEP_TIME). The run is crw_run's. */
void crw_return_map(const double *p, int mode, const double *z0, int n, double rtol,
                    double atol, double t_max_step, int with_jacobian, crw_map_t *out);

#endif /* CRW_HYBRID_H */
