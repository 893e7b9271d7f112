/* Taylor-series integrator; see taylor.h. */
#include "taylor.h"

#include <math.h>

#ifndef M_E
#define M_E 2.7182818284590452354
#endif
#define SAFETY_EXP 0.7             /* Jorba & Zou's safety factor exp(-0.7 / (p - 1)) */

void taylor_init(taylor_t *s, double t0, const double *y0, double tol)
{
    int order = (int)ceil(-log(tol) / 2.0) + 1;   /* Jorba & Zou: p = ceil(-ln(tol)/2) + 1 */
    s->order = order > TAYLOR_NMAX - 2 ? TAYLOR_NMAX - 2 : order;
    s->tol = tol;
    s->nseries = s->nsteps = 0;
    s->t_old = t0;
    s->h_done = 0.0;
    for (int k = 0; k < TAYLOR_NMAX; k++) s->Y[k] = 0.0;
    taylor_reset(s, t0, y0);
}

void taylor_reset(taylor_t *s, double t, const double *y)
{
    s->t = t;
    s->y[0] = y[0];
    s->y[1] = y[1];
}

/* The state's k-th coefficient: theta's Y[k] and theta-dot's (k+1) Y[k+1]. */
static double coefficient(const taylor_t *s, int k)
{
    return fmax(fabs(s->Y[k]), (k + 1) * fabs(s->Y[k + 1]));
}

int taylor_step(taylor_t *s, taylor_series f, void *ctx, double t_max)
{
    const int p = s->order;
    const double min_step = 10.0 * (nextafter(s->t, INFINITY) - s->t);
    if (!(t_max > s->t)) return 1;
    f(s->t, s->y, p + 1, s->Y, ctx);
    s->nseries++;
    /* Jorba & Zou's step: rho from the last two coefficients, with the state's size
     * as the scale (relative error above 1, absolute below). */
    const double scale = fmax(1.0, fmax(fabs(s->y[0]), fabs(s->y[1])));
    double rho = INFINITY;
    for (int k = p - 1; k <= p; k++) {
        const double a = coefficient(s, k);
        if (!isfinite(a)) return 2;
        if (a > 0.0) rho = fmin(rho, pow(scale / a, 1.0 / k));
    }
    double h = rho / (M_E * M_E) * exp(-SAFETY_EXP / (p - 1));
    if (!(h >= min_step)) return 1;
    if (s->t + h > t_max) h = t_max - s->t;
    s->t_old = s->t;
    s->h_done = h;
    s->t = s->t_old + h;
    taylor_dense(s, s->t, s->y);
    if (!(isfinite(s->y[0]) && isfinite(s->y[1]))) return 2;
    s->nsteps++;
    return 0;
}

void taylor_dense(const taylor_t *s, double tt, double *y)
{
    const double tau = tt - s->t_old;
    double v = 0.0, d = 0.0;
    for (int k = s->order + 1; k >= 1; k--) {     /* Horner for theta and theta-dot */
        v = v * tau + s->Y[k];
        d = d * tau + k * s->Y[k];
    }
    y[0] = v * tau + s->Y[0];
    y[1] = d;
}
