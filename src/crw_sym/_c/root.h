/* Root finders for a scalar function of time bracketed in [ta, tb] (f(ta), f(tb)
 * of opposite sign or one of them zero), shared by the event location of both
 * integrators, given the end values fa = f(ta), fb = f(tb) already known. Brent's
 * method (zeroin) needs f only and meets tol_t plus a few ulp of t; safeguarded
 * Newton takes f and df/dt together and stops once its step is below tol_t / 2. */
#ifndef ROOT_H
#define ROOT_H

double crw_root_brent(double (*f)(double t, void *ctx), void *ctx, double ta, double tb,
                  double fa, double fb, double tol_t);

double crw_root_newton(void (*fdf)(double t, void *ctx, double *f, double *df), void *ctx,
                   double ta, double tb, double fa, double fb, double tol_t);

/* The same from t0 when it lies inside (ta, tb) (a guess: the secant point otherwise). */
double crw_root_newton_from(void (*fdf)(double t, void *ctx, double *f, double *df), void *ctx,
                        double ta, double tb, double fa, double fb, double t0, double tol_t);

#endif /* ROOT_H */
