/* Taylor-series integrator; see taylor.h. */
#include "taylor.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* The order from the tolerance: p = round(0.87 (-ln tol)), clamped to [4, NMAX - 2].
 * With the step below, W (Table 1, f_c = 3 Hz) runs fastest near this order at every
 * tolerance from 1e-8 to 1e-12, measured over orders 12 to 28 (benchmarks/). */
#define ORDER_SLOPE 0.87

void crw_taylor_init(taylor_t *s, double t0, const double *y0, double tol)
{
    int order = (int)lround(-ORDER_SLOPE * log(tol));
    s->order = order < 4 ? 4 : order > TAYLOR_NMAX - 2 ? TAYLOR_NMAX - 2 : order;
    s->tol = tol;
    s->nseries = s->nsteps = 0;
    s->t_old = t0;
    s->h_done = 0.0;
    for (int k = 0; k < TAYLOR_NMAX; k++) s->Y[k] = s->D[k] = 0.0;
    crw_taylor_reset(s, t0, y0);
}

void crw_taylor_reset(taylor_t *s, double t, const double *y)
{
    s->t = t;
    s->y[0] = y[0];
    s->y[1] = y[1];
}

/* The state's k-th coefficient: theta's Y[k] and theta-dot's (k+1) Y[k+1]. */
static double coefficient(const double *Y, int k)
{
    return fmax(fabs(Y[k]), (k + 1) * fabs(Y[k + 1]));
}

/* log2 x to within 0.0861 for a positive normal x: its exponent plus its mantissa's
 * fraction (log2(1 + f) - f lies in [0, 0.0861] on [0, 1)); NAN for zero, a subnormal,
 * infinity or NaN. */
static double log2_estimate(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    const int e = (int)((b >> 52) & 0x7ff);
    if (e == 0 || e == 0x7ff || (b >> 63)) return NAN;
    return (e - 1023) + (double)(b & 0xfffffffffffffULL) * 0x1p-52;
}

#define LOG2_ESTIMATE_ERROR 0.0862

double crw_taylor_step_size(const double *Y, int p, double tol, const double *y)
{
    /* The step that makes each of the last two terms tol times the state's size
     * (relative error above 1, absolute below): h = min_k (tol scale / |a_k|)^(1/k),
     * k = p - 1, p (the first control of Jorba & Zou 2005). For the entire functions
     * here the terms fall faster than geometrically, so the first omitted ones are
     * smaller still. Where the two candidates' logarithms, estimated, tell the smaller
     * apart, only that one is raised to its power: the same h, one pow() fewer. */
    const double scale = fmax(1.0, fmax(fabs(y[0]), fabs(y[1])));
    const double a0 = coefficient(Y, p - 1), a1 = coefficient(Y, p);
    if (!isfinite(a0) || !isfinite(a1)) return NAN;
    const double x0 = tol * scale / a0, x1 = tol * scale / a1;
    const double gap = log2_estimate(x0) / (p - 1) - log2_estimate(x1) / p;
    const double margin = LOG2_ESTIMATE_ERROR * (1.0 / (p - 1) + 1.0 / p);
    double h = INFINITY;
    if (a0 > 0.0 && !(gap > margin)) h = pow(x0, 1.0 / (p - 1));
    if (a1 > 0.0 && !(gap < -margin)) h = fmin(h, pow(x1, 1.0 / p));
    return h;
}

/* nextafter(t, INFINITY), inline: the next double up, by its bits. */
static double next_up(double t)
{
    if (t == 0.0) return 0x1p-1074;
    uint64_t b;
    memcpy(&b, &t, sizeof b);
    b += t > 0.0 ? 1 : -1;
    memcpy(&t, &b, sizeof b);
    return t;
}

int crw_taylor_step(taylor_t *s, taylor_series f, void *ctx, double t_max)
{
    if (!(t_max > s->t)) return 1;
    return crw_taylor_step_from(s, f(s->t, s->y, s->order + 1, s->Y, ctx), t_max);
}

int crw_taylor_step_from(taylor_t *s, double bound, double t_max)
{
    const int p = s->order;
    const double min_step = 10.0 * (next_up(s->t) - s->t);
    s->nseries++;
    double h = crw_taylor_step_size(s->Y, p, s->tol, s->y);
    if (isnan(h) || isnan(bound)) return 2;
    crw_taylor_derivative(s->Y, p + 1, s->D);
    h = fmin(h, bound);
    if (!(h >= min_step)) return 1;
    if (s->t + h > t_max) h = t_max - s->t;
    s->t_old = s->t;
    s->h_done = h;
    s->t = s->t_old + h;
    crw_taylor_dense(s, s->t, s->y);
    if (!(isfinite(s->y[0]) && isfinite(s->y[1]))) return 2;
    s->nsteps++;
    return 0;
}

void crw_taylor_truncate(taylor_t *s, double h)
{
    s->h_done = h;
    s->t = s->t_old + h;
    crw_taylor_dense(s, s->t, s->y);
}

void crw_taylor_dense(const taylor_t *s, double tt, double *y)
{
    crw_taylor_polynomial(s->Y, s->D, s->order + 1, tt - s->t_old, y);
}

void crw_taylor_derivative(const double *Y, int n, double *D)
{
    for (int k = 0; k < n; k++) D[k] = (k + 1) * Y[k + 1];
}

void crw_taylor_polynomial(const double *Y, const double *D, int n, double tau, double *y)
{
    /* theta = sum Y_k tau^k and theta-dot = sum D_k tau^k (D_k = (k + 1) Y_(k+1)), each
     * split into its even and odd powers: four short Horner chains in u = tau^2 instead of
     * two long ones, so that they overlap. The chains' first and last links are taken out
     * of the loop, whose links then all have the four terms. */
    const double u = tau * tau;
    double ev = 0.0, od = 0.0, dev = 0.0, dod = 0.0;
    const int top = n / 2;
    const int k_top = 2 * top;
    if (k_top + 1 <= n) {
        od = od * u + Y[k_top + 1];
        dev = dev * u + D[k_top];
    }
    if (k_top >= 2) dod = dod * u + D[k_top - 1];
    ev = ev * u + Y[k_top];
    if (top == 0) {
        y[0] = ev + tau * od;
        y[1] = dev + tau * dod;
        return;
    }
    for (int k = k_top - 2; k >= 2; k -= 2) {
        od = od * u + Y[k + 1];
        dev = dev * u + D[k];
        dod = dod * u + D[k - 1];
        ev = ev * u + Y[k];
    }
    od = od * u + Y[1];
    dev = dev * u + D[0];
    ev = ev * u + Y[0];
    y[0] = ev + tau * od;
    y[1] = dev + tau * dod;
}
