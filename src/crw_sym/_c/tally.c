/* The efficiency of each step; see tally.h. */
#include <math.h>
#include <string.h>
#include "augment.h"
#include "crw_model.h"
#include "mode.h"
#include "root.h"
#include "tally.h"

/* Gauss-Legendre with 8 nodes on [-1, 1] (exact for degree 15): the positive nodes and
 * their weights (each node stands for itself and its mirror image). */
static const double GL_X[4] = { 0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                0.9602898564975363 };
static const double GL_W[4] = { 0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                0.1012285362903763 };

/* A zero of u or L_c-dot splits P into pieces of one sign, and an extremum of u or L_c
 * is wanted for its value: an error dt in their time moves the integral of |P| by
 * |P'| dt^2 and the extremum by u'' dt^2 / 2 only, so 1e-7 s and 1e-6 s leave them exact
 * to about 1e-12 J and 1e-7 N. */
#define TOL_ZERO 1e-7
#define TOL_PEAK 1e-6
/* On the sensitivity run the derivative of a piece of |P| is D_b - D_a (augment.h), which an
 * error dt in a zero's time moves by dP/d(z0, p) dt, to first order: the zeros are located
 * to within Newton's last step there. */
#define TOL_ZERO_AUGMENTED 1e-13
/* Beyond its ends' values, the cubic of u's values and rates at the ends of a span h
 * reaches at most 4/27 h times the sum of the rates' sizes; the extremum of u is located
 * only where twice that much could pass the peak so far. */
#define EXCURSION (2.0 * 4.0 / 27.0)

/* Along the dense output; x and Ld as last evaluated (at a root found, the root). */
typedef struct { stepper_t *s; plant_t *c; double x[4], Ld[3]; } along_t;

/* L_c-ddot: v of Eq (25) under exact tracking, otherwise Eq (10)'s. */
static double L_c_dd(const double *x, const double *Ld, const plant_t *c)
{
    double dx[4], v;
    if (c->mode == CRW_MODE_TRACKING_EXACT) {
        crw_outer_loop(x, Ld, c->p, &v);
        return v;
    }
    crw_flow4(x, Ld, c, dx);
    return dx[3];
}

static void u_along(double t, void *va, double *f, double *df)
{
    along_t *a = (along_t *)va;
    crw_state_at(a->s, a->c, t, a->x, a->Ld);
    *f = crw_actuator_and_rate(a->x, a->Ld, a->c, df);
}

static void L_c_d_along(double t, void *va, double *f, double *df)
{
    along_t *a = (along_t *)va;
    crw_state_at(a->s, a->c, t, a->x, a->Ld);
    *f = a->x[3];
    *df = L_c_dd(a->x, a->Ld, a->c);
}

static double u_d_along(double t, void *va)
{
    along_t *a = (along_t *)va;
    double u_d;
    crw_state_at(a->s, a->c, t, a->x, a->Ld);
    crw_actuator_and_rate(a->x, a->Ld, a->c, &u_d);
    return u_d;
}

/* On the fast path, L_c and L_c-dot within the last series are polynomials in tau =
 * t - t_old: L_c-ddot = v under exact tracking, whose Taylor coefficients the series holds
 * (plant_t.V), from their values at t_old, the span's start. A zero of L_c-dot is found
 * on them, with no closed form to evaluate. */
typedef struct { const plant_t *c; int order; double t_old, L_c, L_c_d; } series_t;

static void L_c_series(const series_t *sr, double t, double *L_c, double *L_c_d, double *v)
{
    const double tau = t - sr->t_old, *V = sr->c->V;
    double a = 0.0, b = 0.0, w = 0.0;
    for (int k = sr->order - 1; k >= 0; k--) {
        w = w * tau + V[k];
        b = b * tau + V[k] * crw_taylor_recip[k + 1];
        a = a * tau + V[k] * crw_taylor_recip[k + 1] * crw_taylor_recip[k + 2];
    }
    *L_c = sr->L_c + tau * (sr->L_c_d + tau * a);
    *L_c_d = sr->L_c_d + tau * b;
    *v = w;
}

static void L_c_d_series(double t, void *vs, double *f, double *df)
{
    double L_c;
    L_c_series((const series_t *)vs, t, &L_c, f, df);
}

/* A start for Newton: the zero in (t_a, t_b) of the cubic with the values f_a, f_b and
 * the rates d_a, d_b at the ends (opposite signs at the ends: it has one), by Newton on
 * the cubic kept inside its bracket; usually within Newton's last step of the true zero. */
static double hermite_zero(double t_a, double t_b, double f_a, double f_b, double d_a,
                           double d_b)
{
    const double h = t_b - t_a;
    const double c1 = h * d_a, c2 = 3.0 * (f_b - f_a) - h * (2.0 * d_a + d_b);
    const double c3 = 2.0 * (f_a - f_b) + h * (d_a + d_b);
    double lo = 0.0, hi = 1.0, s = f_a / (f_a - f_b);
    for (int i = 0; i < 4; i++) {
        const double p = ((c3 * s + c2) * s + c1) * s + f_a, dp = (3.0 * c3 * s + 2.0 * c2) * s + c1;
        if ((p < 0.0) == (f_a < 0.0)) lo = s;
        else hi = s;
        const double next = s - p / dp;
        s = next > lo && next < hi ? next : 0.5 * (lo + hi);
    }
    return t_a + s * h;
}

static double tol_zero(const plant_t *c) { return c->aug ? TOL_ZERO_AUGMENTED : TOL_ZERO; }

/* The zero of L_c-dot in [t_a, t_b] (values g_a, g_b there) and the state x there. */
static double L_c_d_zero(const tally_t *ty, stepper_t *s, along_t *a, double t_b, double g_b,
                         double *x)
{
    if (!s->taylor) {
        const double t = crw_root_newton(L_c_d_along, a, ty->t, t_b, ty->x[3], g_b, tol_zero(a->c));
        memcpy(x, a->x, 4 * sizeof *x);
        return t;
    }
    const series_t sr = { a->c, s->tl.order, s->tl.t_old, ty->x[1], ty->x[3] };
    double y[2], v, L_c, L_c_d;
    L_c_series(&sr, t_b, &L_c, &L_c_d, &v);
    const double guess = hermite_zero(ty->t, t_b, ty->x[3], g_b, a->c->V[0], v);
    const double t = crw_root_newton_from(L_c_d_series, (void *)&sr, ty->t, t_b, ty->x[3], g_b,
                                      guess, TOL_ZERO);
    crw_taylor_dense(&s->tl, t, y);
    x[0] = y[0];
    x[2] = y[1];
    L_c_series(&sr, t, &x[1], &x[3], &v);
    return t;
}

static double energy(const double *x, const plant_t *c)
{
    double TV[2];
    crw_energy_parts(x, c->p, TV);
    return TV[0] + TV[1];
}

static void peak(crw_step_t *step, double t, double u)
{
    if (fabs(u) > step->u_peak) {
        step->u_peak = fabs(u);
        step->t_u_peak = t;
    }
}

static void travel(crw_step_t *step, double t, double L_c)
{
    if (L_c < step->L_c_min) {
        step->L_c_min = L_c;
        step->t_L_c_min = t;
    }
    if (L_c > step->L_c_max) {
        step->L_c_max = L_c;
        step->t_L_c_max = t;
    }
}

/* The fields of a step not tallied: not computed. */
static void untallied(crw_step_t *step)
{
    step->work = step->work_positive = step->work_absolute = NAN;
    step->gravity_work = step->impact_loss = NAN;
    step->u_peak = step->t_u_peak = NAN;
    step->L_c_min = step->t_L_c_min = step->L_c_max = step->t_L_c_max = NAN;
}

void crw_tally_begin(tally_t *ty, crw_step_t *step, double t, const double *x, const double *Ld,
                 const plant_t *c)
{
    if (!ty->on) {
        untallied(step);
        return;
    }
    double TV[2];
    crw_energy_parts(x, c->p, TV);
    ty->V0 = TV[1];
    ty->E_mark = TV[0] + TV[1];
    ty->t = t;
    ty->u = crw_actuator_and_rate(x, Ld, c, &ty->u_d);
    memcpy(ty->x, x, sizeof ty->x);
    step->u_peak = fabs(ty->u);
    step->t_u_peak = t;
    step->L_c_min = step->L_c_max = x[1];
    step->t_L_c_min = step->t_L_c_max = t;
}

/* The integral of P over [a, b], a piece where P keeps its sign (x at b): Gauss-Legendre
 * on the dense output, on the fast path E(b) - E(a), or on the sensitivity run the
 * integrated W's increase, with its derivatives (augment.h). */
static double piece(tally_t *ty, stepper_t *s, plant_t *c, double a, double b, const double *x)
{
    if (c->aug) return crw_aug_piece(c->aug, s, b);
    if (s->taylor) {
        const double E = energy(x, c), W = E - ty->E_mark;
        ty->E_mark = E;
        return W;
    }
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double sum = 0.0;
    for (int i = 0; i < 8; i++) {
        const double t = mid + (i < 4 ? -half : half) * GL_X[i % 4];
        double xi[4], Ld[3] = { 0.0, 0.0, 0.0 }, P;
        crw_state_at(s, c, t, xi, Ld);
        crw_power(xi, crw_actuator(xi, Ld, c), c->p, &P);
        sum += GL_W[i % 4] * P;
    }
    return half * sum;
}

static void add_work(crw_step_t *step, double W)
{
    step->work += W;
    step->work_absolute += fabs(W);
    if (W > 0.0) step->work_positive += W;
}

void crw_tally_span(tally_t *ty, crw_step_t *step, stepper_t *s, plant_t *c, double t_b,
                const double *x, const double *Ld)
{
    if (!ty->on) return;
    double u_d_b;
    const double u_b = crw_actuator_and_rate(x, Ld, c, &u_d_b);
    along_t a = { .s = s, .c = c, .Ld = { 0.0, 0.0, 0.0 } };
    memcpy(a.x, ty->x, sizeof a.x);         /* a root at the span's start is its state */
    double cut[2], x_cut[2][4];
    int n = 0;
    /* Each zero's state is the last one its root finder evaluated, within the tolerance:
     * the two pieces it separates share it, so the work still adds up exactly. */
    if ((ty->u < 0.0) != (u_b < 0.0)) {
        const double guess = hermite_zero(ty->t, t_b, ty->u, u_b, ty->u_d, u_d_b);
        cut[n] = crw_root_newton_from(u_along, &a, ty->t, t_b, ty->u, u_b, guess, tol_zero(c));
        memcpy(x_cut[n++], a.x, sizeof a.x);
    }
    if ((ty->x[3] < 0.0) != (x[3] < 0.0)) {
        cut[n] = L_c_d_zero(ty, s, &a, t_b, x[3], x_cut[n]);
        travel(step, cut[n], x_cut[n][1]);
        n++;
    }
    const double reach = fmax(fabs(ty->u), fabs(u_b))
                         + EXCURSION * (t_b - ty->t) * (fabs(ty->u_d) + fabs(u_d_b));
    /* The peak of |u| is a record's; the sensitivity run keeps none. */
    if (!c->aug && (ty->u_d < 0.0) != (u_d_b < 0.0) && reach > step->u_peak) {
        const double r = crw_root_brent(u_d_along, &a, ty->t, t_b, ty->u_d, u_d_b, TOL_PEAK);
        peak(step, r, crw_actuator(a.x, a.Ld, c));
    }
    if (n == 2 && cut[1] < cut[0]) {
        const double t = cut[0];
        cut[0] = cut[1];
        cut[1] = t;
        for (int i = 0; i < 4; i++) {
            const double v = x_cut[0][i];
            x_cut[0][i] = x_cut[1][i];
            x_cut[1][i] = v;
        }
    }
    double t_a = ty->t;
    for (int i = 0; i < n; i++) {
        add_work(step, piece(ty, s, c, t_a, cut[i], x_cut[i]));
        t_a = cut[i];
    }
    add_work(step, piece(ty, s, c, t_a, t_b, x));
    peak(step, t_b, u_b);
    travel(step, t_b, x[1]);
    ty->t = t_b;
    ty->u = u_b;
    ty->u_d = u_d_b;
    memcpy(ty->x, x, sizeof ty->x);
}

void crw_tally_impact(const tally_t *ty, crw_step_t *step, const double *x, const double *xp,
                  const plant_t *c)
{
    if (!ty->on) return;
    double minus[2], plus[2];
    crw_energy_parts(x, c->p, minus);
    crw_energy_parts(xp, c->p, plus);
    step->gravity_work = ty->V0 - minus[1];
    step->impact_loss = minus[0] - plus[0];
}
