/* The hybrid walker of Sections 2-3: flow (Eq 10 closed by Eqs 24-26), guard
 * and reset (impact at theta1 = phi + alpha, Eqs 16, 20, 21), terminal events
 * (falling backward, lift-off) and the markers t_w and t_c of Section 4.1, all
 * located to 1e-12 s; the extrema of theta1, L_c-dot and lambda2 are located too,
 * so that no pair of zeros inside one integrator step is passed over.
 * One call integrates a whole run and fills step records. */
#ifndef CRW_HYBRID_H
#define CRW_HYBRID_H

enum { CRW_MAX_TC = 8 };        /* minima of L_c recorded per step */

enum crw_status {
    CRW_T_END = 0,              /* reached t_end walking */
    CRW_FELL_BACKWARD = 1,      /* theta1 back to phi - alpha: the barrier was not passed */
    CRW_LIFT_OFF = 2,           /* lambda2 <= 0: the unilateral constraint is violated */
    CRW_STEP_LIMIT = 3,         /* max_steps steps recorded before t_end */
    CRW_NONFINITE = 4,          /* a non-finite state appeared */
    CRW_UNDERFLOW = 5,          /* the step size underflowed */
    CRW_STEP_TIME = 6           /* a step lasted longer than t_max_step (crw_integrate) */
};

typedef struct {                /* one step: from an impact to the next */
    double t_start, t_impact;   /* the step's first instant and its ending impact */
    double theta1_d_minus, theta1_d_plus, L_c_d_minus, L_c_d_plus;   /* at t_impact */
    double L_c_impact;          /* L_c at t_impact (continuous, Eq 21) */
    double t_w;                 /* theta1 = phi: the body CoM farthest from the floor */
    double t_c[CRW_MAX_TC];     /* minima of L_c (L_c_d = 0 upward) within the step */
    int n_tc;
    double lambda2_min;         /* smallest lambda2 in the step (its minima are located) */
} crw_step_t;

typedef struct {
    int status;
    double t_final;             /* t_end, or the time of the failure */
    double x_final[4];
    long n_steps, n_recorded;   /* steps completed; of them, recorded in steps[] */
    crw_step_t last;            /* the last step completed (if n_steps > 0) */
    long nfev, naccept, nreject;
} crw_run_t;

enum crw_control {
    CRW_CONTROL_NONE = 0,       /* u = 0: the passive walker with a free wobbling mass */
    CRW_CONTROL_TRACKING = 1,   /* u of Eqs (24)-(26); the general path: Eq (10) integrated whole */
    CRW_CONTROL_TRACKING_EXACT = 2  /* the same u, but with the tracking error e = L_d - L_c
                                       in closed form (e'' + K_D e' + K_P e = 0 between impacts):
                                       only theta1 is integrated, by the Taylor series of the
                                       zero dynamics (taylor.c); nfev counts series */
};

#define CRW_NSAMPLE 8            /* t, theta1, L_c, theta1_d, L_c_d, u, lambda2, L_d - L_c */

/* Integrate from (t0, x0) to t_end with parameters p (layout of crw_model.h)
 * under the given control.  Records the completed steps that start at or after
 * t_record into steps[], and stops (CRW_STEP_LIMIT) once max_steps are
 * recorded; writes the state at the n_samples increasing times t_samples[] into
 * samples[] (CRW_NSAMPLE columns a row, row-major; rows past the end of the
 * run are left untouched); at an impact instant the pre-impact state is given. */
void crw_run(const double *p, int control, const double *x0, double t0, double t_end,
             double t_record, double rtol, double atol, long max_steps, crw_step_t *steps,
             const double *t_samples, long n_samples, double *samples, crw_run_t *run);

/* crw_run with two more options, for the return map (orbit.c): a step may last at
 * most t_max_step seconds (else CRW_STEP_TIME); and when jac is not NULL (general
 * path only), the variational equations are integrated alongside and, at every
 * impact, the step's Jacobian in z = (L_c, theta1_d, L_c_d, t) just after an impact
 * (saltation.h) is multiplied into jac (row-major 4x4). steps may be NULL: the
 * steps are then counted, not stored. */
void crw_integrate(const double *p, int control, const double *x0, double t0, double t_end,
                   double t_record, double rtol, double atol, long max_steps,
                   double t_max_step, double *jac, crw_step_t *steps,
                   const double *t_samples, long n_samples, double *samples, crw_run_t *run);

#endif /* CRW_HYBRID_H */
