/* Brent's root finder; see root.h. */
#include "root.h"

#include <float.h>
#include <math.h>

/* Brent's method (zeroin): inverse quadratic / secant steps, falling back
 * to bisection whenever they do not shrink the bracket [b, c] fast enough. */
double crw_root_brent(double (*f)(double t, void *ctx), void *ctx, double ta, double tb,
                  double fa, double fb, double tol_t)
{
    double a = ta, b = tb;
    double c = b, fc = fb, d = b - a, e = d;

    if (fa == 0.0)
        return a;
    for (;;) {
        if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
            c = a; /* keep the root bracketed between b and c */
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) { /* b is the best estimate so far */
            a = b; b = c; c = a;
            fa = fb; fb = fc; fc = fa;
        }
        const double tol = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * tol_t;
        const double m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0)
            return b;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double p, q;
            const double sr = fb / fa;
            if (a == c) { /* secant */
                p = 2.0 * m * sr;
                q = 1.0 - sr;
            } else { /* inverse quadratic interpolation */
                const double qa = fa / fc, rb = fb / fc;
                p = sr * (2.0 * m * qa * (qa - rb) - (b - a) * (rb - 1.0));
                q = (qa - 1.0) * (rb - 1.0) * (sr - 1.0);
            }
            if (p > 0.0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = e = m;
            }
        } else {
            d = e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        fb = f(b, ctx);
    }
}

/* Newton's method on [ta, tb], started from the secant point; a Newton step that
 * leaves the bracket is replaced by bisection, and every evaluation narrows the
 * bracket, so it cannot diverge. Done when the Newton step falls below tol_t / 2
 * (or the bracket below tol_t). */
double crw_root_newton(void (*fdf)(double t, void *ctx, double *f, double *df), void *ctx,
                   double ta, double tb, double fa, double fb, double tol_t)
{
    return crw_root_newton_from(fdf, ctx, ta, tb, fa, fb, NAN, tol_t);
}

double crw_root_newton_from(void (*fdf)(double t, void *ctx, double *f, double *df), void *ctx,
                        double ta, double tb, double fa, double fb, double t0, double tol_t)
{
    double a = ta, b = tb;
    if (fa == 0.0) return a;
    if (fb == 0.0) return b;
    double t = t0 > a && t0 < b ? t0 : a - fa * (b - a) / (fb - fa);
    for (int it = 0; it < 100; it++) {
        double f, df;
        fdf(t, ctx, &f, &df);
        if (f == 0.0) return t;
        if ((f < 0.0) == (fa < 0.0)) { a = t; fa = f; } else { b = t; }
        const double step = f / df;
        if (fabs(step) <= 0.5 * tol_t) return fmin(fmax(t - step, a), b);
        t = t - step;
        if (!(t > a && t < b)) t = 0.5 * (a + b);
        if (b - a <= tol_t) return t;
    }
    return t;
}
