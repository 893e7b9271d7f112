/* A Taylor-series integrator for theta'' = F(t, theta), one scalar second-order
 * equation: the zero dynamics of the fast path. The coefficients come from a
 * callback (the generated crw_zero_dynamics_taylor with the input's series); the
 * step size from the last two of them (the tolerance-based control of Jorba & Zou
 * 2005); the dense output is the Taylor polynomial itself, exact to the tolerance
 * anywhere in the step. */
#ifndef TAYLOR_H
#define TAYLOR_H

#define TAYLOR_NMAX 41              /* coefficients 0..order, order <= 40 */

/* Fill Y[0..order] at (t, y = (theta, theta-dot)): Y[0] = y[0], Y[1] = y[1]. Returns a
 * bound on the step from what else the callback expands alongside (INFINITY: none). */
typedef double (*taylor_series)(double t, const double *y, int order, double *Y, void *ctx);

typedef struct {
    int order; double tol;
    double t, y[2];                 /* current point */
    double t_old, h_done;           /* the last step spans [t_old, t_old + h_done] */
    double Y[TAYLOR_NMAX];          /* its coefficients, about t_old */
    double D[TAYLOR_NMAX];          /* theta-dot's, D[k] = (k + 1) Y[k + 1] */
    long nseries, nsteps;
} taylor_t;

/* Order from the tolerance: round(0.87 (-ln tol)) within [4, 39]; see taylor.c. */
void crw_taylor_init(taylor_t *s, double t0, const double *y0, double tol);

/* One step, never past t_max. Returns 0, 1 if the step underflowed (below 10 ulp
 * of t; also when t_max <= t), 2 if a coefficient is not finite. */
int crw_taylor_step(taylor_t *s, taylor_series f, void *ctx, double t_max);

/* crw_taylor_step once s->Y[0..order + 1] holds the series at the current point (the
 * callback's work done elsewhere, for several runs at once; bound its return), and
 * t_max > t. */
int crw_taylor_step_from(taylor_t *s, double bound, double t_max);

/* (theta, theta-dot) at tt in the last step. */
void crw_taylor_dense(const taylor_t *s, double tt, double *y);

/* The step that the coefficients Y[0..p+1] of theta about y = (theta, theta-dot) allow
 * at tolerance tol (see taylor.c); NAN if a coefficient is not finite. */
double crw_taylor_step_size(const double *Y, int p, double tol, const double *y);

/* theta-dot's coefficients D[0..n-1] from theta's Y[0..n]: D[k] = (k + 1) Y[k + 1]. */
void crw_taylor_derivative(const double *Y, int n, double *D);

/* (theta, theta-dot) at tau from the expansion point of the coefficients Y[0..n] and
 * D[0..n-1] (crw_taylor_derivative). */
void crw_taylor_polynomial(const double *Y, const double *D, int n, double tau, double *y);

/* Cut the last step to length h <= h_done: the same series, a shorter step. */
void crw_taylor_truncate(taylor_t *s, double h);

/* Continue from (t, y) after a reset of the state. */
void crw_taylor_reset(taylor_t *s, double t, const double *y);

#endif /* TAYLOR_H */
