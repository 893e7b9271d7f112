/* The stepper over the two integration paths; see stepper.h. */
#include <math.h>
#include <string.h>
#include "bernstein.h"
#include "crw_model.h"
#include "mode.h"
#include "stepper.h"

void crw_st_init(stepper_t *s, plant_t *c, double t0, const double *x0, double rtol, double atol)
{
    double y[DOP853_NMAX];
    const int n = crw_plant_anchor(c, t0, x0, y);
    s->taylor = c->mode == CRW_MODE_TRACKING_EXACT;
    if (s->taylor) {
        crw_taylor_init(&s->tl, t0, y, fmin(rtol, atol));
        c->tv.tol = s->tl.tol;
    }
    else crw_dop853_init(&s->d, n, crw_plant_flow, c, t0, y, rtol, atol, 0.0);
}

/* The shortest step the cut below makes [s]. */
#define H_MIN_CUT 1e-6

/* Whether L_c-dot surely keeps its sign over [t_old, t_old + h]: its series from its
 * value at t_old (closed form) and v's coefficients, L_c-ddot = v. */
static int L_c_d_no_zero(const taylor_t *tl, plant_t *c, double h)
{
    const int p = tl->order;
    double L_c_d[TAYLOR_NMAX], x[4], Ld[3];
    const double y_unread[4] = { 0.0, 0.0, 0.0, 0.0 };  /* L_c is in closed form */
    crw_expand(c, tl->t_old, y_unread, x, Ld);
    L_c_d[0] = x[3];
    for (int k = 0; k < p; k++) L_c_d[k + 1] = c->V[k] * crw_taylor_recip[k + 1];
    return crw_poly_no_zero(L_c_d, p, h);
}

/* On the fast path the step is halved (the same series, a shorter step) until theta1-dot
 * has at most one zero in it, and v = L_c-ddot too unless L_c-dot has none
 * (bernstein.h): then theta1 has at most one extremum per step, and L_c-dot too where
 * it can vanish, which the events locate and split at; so no zero of L_c-dot and no
 * touch of a guard on theta1 is passed over. v is tested first: it nearly always passes,
 * and then L_c-dot is not formed. */
static void one_extremum_per_step(taylor_t *tl, plant_t *c)
{
    const int p = tl->order;
    double h = tl->h_done;
    while (h > H_MIN_CUT && !(crw_poly_at_most_one_zero(tl->D, p, h)
                              && (crw_poly_at_most_one_zero(c->V, p - 1, h)
                                  || L_c_d_no_zero(tl, c, h))))
        h *= 0.5;
    if (h < tl->h_done) crw_taylor_truncate(tl, h);
}

int crw_st_step(stepper_t *s, plant_t *c, double t_max)
{
    if (!s->taylor) return crw_dop853_step(&s->d, crw_plant_flow, c, t_max);
    const int rc = crw_taylor_step(&s->tl, crw_plant_series, c, t_max);
    if (rc == 0) one_extremum_per_step(&s->tl, c);
    return rc;
}

int crw_st_step_from_series(stepper_t *s, plant_t *c, double t_max)
{
    const int rc = crw_taylor_step_from(&s->tl, INFINITY, t_max);
    if (rc == 0) one_extremum_per_step(&s->tl, c);
    return rc;
}

void crw_st_dense(stepper_t *s, double tt, double *y)
{
    if (s->taylor) crw_taylor_dense(&s->tl, tt, y);
    else crw_dop853_dense_first(&s->d, tt, 4, y);
}

/* Restart from (t, x) after an impact: the tracking error re-anchored there. */
void crw_st_reset(stepper_t *s, plant_t *c, double t, const double *x)
{
    double y[DOP853_NMAX];
    crw_plant_anchor(c, t, x, y);
    if (s->taylor) crw_taylor_reset(&s->tl, t, y);
    else crw_dop853_reset(&s->d, crw_plant_flow, c, t, y);
}

/* The state at tt within the last accepted step, by dense output, and L_d there. */
void crw_state_at(stepper_t *s, plant_t *c, double tt, double *x, double *Ld)
{
    double y[DOP853_NMAX];
    crw_st_dense(s, tt, y);
    crw_expand(c, tt, y, x, Ld);
}

void crw_st_fundamental(stepper_t *s, const plant_t *c, double tt, double *Phi)
{
    if (s->taylor) {
        crw_plant_fundamental(c, tt, Phi);
        return;
    }
    double y[DOP853_NMAX];
    crw_dop853_dense(&s->d, tt, y);
    memcpy(Phi, y + 4, 16 * sizeof *Phi);
}
