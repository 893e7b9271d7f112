/* Dormand-Prince 8(5,3) explicit Runge-Kutta integrator with 7th-order dense
 * output and an event root finder on the dense output.
 *
 * Method: Hairer, Norsett & Wanner, "Solving Ordinary Differential Equations
 * I: Nonstiff Problems", Sec. II.10 (code DOP853); tableau, error estimate,
 * step-size controller and dense output follow scipy.integrate's DOP853
 * (scipy/integrate/_ivp/rk.py, dop853_coefficients.py), so that the same
 * first step gives the same sequence of accepted steps.
 *
 * Integration is forward in time only (h > 0). All storage lives in
 * dop853_t; there are no globals and no allocation. */
#ifndef DOP853_H
#define DOP853_H

/* Largest state dimension supported: the 4 states with their 16 variations (the return
 * map), or with the sensitivities in z0 and every parameter and the work (augment.h:
 * 5 (1 + CRW_SENS_NC), room for CRW_NS up to 20). */
#define DOP853_NMAX 128

typedef void (*dop853_rhs)(double t, const double *y, double *dydt, void *ctx);

typedef struct {
    int n; double rtol, atol;
    double t, h;                 /* current time and the next step size to try */
    double y[DOP853_NMAX], f[DOP853_NMAX];   /* state and derivative at t */
    double t_old, h_done;        /* the last accepted step spans [t_old, t_old + h_done] */
    double rcont[8][DOP853_NMAX];/* dense output coefficients of the last accepted step */
    int dense_ready;             /* rcont[4..7] computed: the 3 extra stages are lazy */
    dop853_rhs rhs; void *ctx;   /* the right-hand side of the last accepted step */
    long nfev, naccept, nreject;
    /* work arrays: the 12 stages, f at the step end, and the 3 dense-output stages */
    double k[16][DOP853_NMAX];
    double y_new[DOP853_NMAX];
} dop853_t;

/* Initialise at (t0, y0). h0 <= 0 means: choose the initial step the way
 * scipy's select_initial_step does (with no bound on the interval or step).
 * Evaluates f(t0, y0). */
void crw_dop853_init(dop853_t *s, int n, dop853_rhs f, void *ctx, double t0,
                 const double *y0, double rtol, double atol, double h0);

/* Take ONE accepted step, never going past t_max (a step that would pass it is
 * clipped to land exactly on t_max). Rejected attempts are retried internally.
 * Returns 0 on success, 1 if the step size underflowed (h below 10 ulp of t,
 * as in scipy; also when t_max <= t), 2 if a non-finite value appeared (the
 * state is then left at the last accepted point). After success s->t, s->y,
 * s->f are the new point and the dense output covers [t_old, t]. */
int crw_dop853_step(dop853_t *s, dop853_rhs f, void *ctx, double t_max);

/* Dense output of the last accepted step at tt in [t_old, t], into y_out[n].
 * The first call after a step evaluates the 3 extra stages of the
 * interpolant (as scipy does, only for steps whose dense output is used); if
 * one of them is not finite, the output is NaN. */
void crw_dop853_dense(dop853_t *s, double tt, double *y_out);

/* The same for the first m components only, into y_out[m]. */
void crw_dop853_dense_first(dop853_t *s, double tt, int m, double *y_out);

/* Restart after a discontinuous reset of the state: s->t = t, s->y = y,
 * re-evaluate f, keep s->h as the next trial step (re-selected as in
 * crw_dop853_init if it is not > 0). The dense output still describes the last
 * accepted step. */
void crw_dop853_reset(dop853_t *s, dop853_rhs f, void *ctx, double t, const double *y);

/* Root of a scalar event function g along the dense output of the last step,
 * bracketed in [ta, tb] (g(ta), g(tb) of opposite sign or one of them zero),
 * to within tol_t (absolute, in units of t; plus a few ulp of t), by Brent's
 * method. */
typedef double (*dop853_event)(double t, const double *y, void *ctx);
double crw_dop853_root(dop853_t *s, dop853_event g, void *ctx,
                   double ta, double tb, double tol_t);

#endif /* DOP853_H */
