/* The plant on each integration path: what the general path integrates (Eq 10
 * whole, closed by the controller when one runs, with the variational equations
 * for the return map), and what the fast path integrates (theta1 only, by the
 * Taylor series of the zero dynamics, the tracking error e = L_d - L_c in closed
 * form); and the full state on either, from the integrator's own. */
#ifndef PLANT_H
#define PLANT_H

#include "taylor.h"
#include "taylor_var.h"

/* The run's plant. On the exact-tracking path the integrator carries only
 * y = (theta1, theta1_d); the tracking error e = L_d - L_c is the solution of
 * e'' + K_D e' + K_P e = 0 (Eqs 24-26 give L_c_dd = v exactly) from its value
 * (e_a, e_d_a) at the anchor time t_a, the last impact or the start. */
typedef struct {
    const double *p;
    int mode;                           /* a crw_mode (mode.h) */
    double t_a, e_a, e_d_a;
    double t_r;                         /* the last restart of a resetting drive
                                           (crw_plant_resets) */
    double t_m, Ld_m[3], e_m, e_d_m;    /* memo: L_d and e at t_m (the last time asked) */
    double jerk_m;                      /* memo: L_d's jerk beyond Eq (26)'s, L_d_ddd + (2 pi
                                           f_c)^2 L_d_d at t_m (CRW_MODE_FOURIER; else 0) */
    double VB[4][TAYLOR_NMAX];          /* v's Taylor basis (crw_outer_loop_basis) */
    double C[CRW_ZERO_DYNAMICS_TAYLOR_NC];  /* the series' constants
                                               (crw_zero_dynamics_taylor_constants) */
    double V[TAYLOR_NMAX];              /* v's Taylor coefficients at the last series' start */
    int variational;                    /* Phi = dx/dx0 too: in y (general path), or tv */
    double f0[4];                       /* x-dot at the step's start, for the saltation */
    taylor_var_t tv;                    /* the fast path's variations (taylor_var.h) */
    struct crw_aug *aug;                /* the sensitivity run's augmented plant (augment.h),
                                           or NULL: the general path integrates its y */
} plant_t;

/* The plant of a run from t0: parameters p, a crw_mode, the variational equations
 * alongside when variational is nonzero (aug NULL: set by the sensitivity run). */
void crw_plant_init(plant_t *c, const double *p, int mode, double t0, int variational);

/* The full state x = (theta1, L_c, theta1_d, L_c_d) at t from the integrator's own y,
 * and L_d with its derivatives (Eq 26) when a controller runs. */
void crw_expand(plant_t *c, double t, const double *y, double *x, double *Ld);

/* Whether a controller tracks an L_d (the tracking modes, the phase reset, the Fourier drive). */
int crw_plant_forced(const plant_t *c);

/* Whether the drive's L_d restarts at every impact (the phase reset, the Fourier drive): its
 * flow depends on t only through the time since the last impact. */
int crw_plant_resets(const plant_t *c);

/* The rate of a quantity under the tracking, generated with Eq (26)'s jerk, corrected for
 * L_d's own (the Fourier drive): rate + gain * jerk excess at the memo's time; which = 0 for
 * u (crw_control_rate), 1 for lambda2 (crw_lambda2_zero_dynamics). */
double crw_plant_jerk_corrected(const plant_t *c, const double *x, const double *Ld, int which,
                            double rate);

/* L_d with its derivatives at t when a controller tracks one (Eq 26, or the phase reset's
 * from its last restart); Ld is left alone otherwise. */
void crw_plant_desired(plant_t *c, double t, double *Ld);

/* u: of Eqs (24)-(25) when a controller tracks L_d, the spring-damper's, or 0 for the
 * passive walker. */
double crw_actuator(const double *x, const double *Ld, const plant_t *c);

/* u (as actuator) and du/dt along the flow into *rate (generated: Eqs 24-26 under
 * tracking, the spring's gradient; 0 for the passive walker). */
double crw_actuator_and_rate(const double *x, const double *Ld, const plant_t *c, double *rate);

/* d/dt of the full state: Eq (10), closed by the controller when one runs. */
void crw_flow4(const double *x, const double *Ld, const plant_t *c, double *dx);

/* Make (t, x) the start of a flow (the run's start, or just after an impact): the
 * anchor of the tracking error, the phase reset's restart, and the integrator's state y;
 * returns its length. */
int crw_plant_anchor(plant_t *c, double t, const double *x, double *y);

/* The general path's right-hand side (dop853_rhs): Eq (10) whole, and the
 * variations when the return map asks for them. */
void crw_plant_flow(double t, const double *y, double *dy, void *c);

/* The fast path's series (taylor_series): the Taylor coefficients of theta1, and of
 * its sensitivities when the variations run (their bound on the step returned). */
double crw_plant_series(double t, const double *y, int order, double *Y, void *c);

/* What the plain series starts from at (t, y): v's coefficients V[0..order - 2] into c->V,
 * and Y[0], Y[1] = y; the rest is the generated recurrence's (crw_plant_series runs it for
 * one run, hybrid.c's lanes for several at once). */
void crw_plant_series_input(plant_t *c, double t, const double *y, int order, double *Y);

/* The fast path's Phi = dx(t)/dx(t_a) within the last series, from the last anchor
 * t_a (variational runs only). */
void crw_plant_fundamental(const plant_t *c, double t, double *Phi);

#endif /* PLANT_H */
