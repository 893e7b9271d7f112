/* Brent's method (zeroin) for a scalar function of time, bracketed in [ta, tb]
 * (f(ta), f(tb) of opposite sign or one of them zero), to within tol_t plus a few
 * ulp of t. Shared by the event location of both integrators. */
#ifndef ROOT_H
#define ROOT_H

double root_brent(double (*f)(double t, void *ctx), void *ctx, double ta, double tb,
                  double tol_t);

#endif /* ROOT_H */
