/* The stepper over the two integration paths; see stepper.h. */
#include <math.h>
#include <string.h>
#include "mode.h"
#include "stepper.h"

void st_init(stepper_t *s, plant_t *c, double t0, const double *x0, double rtol, double atol)
{
    double y[DOP853_NMAX];
    const int n = plant_anchor(c, t0, x0, y);
    s->taylor = c->mode == CRW_MODE_TRACKING_EXACT;
    if (s->taylor) {
        taylor_init(&s->tl, t0, y, fmin(rtol, atol));
        c->tv.tol = s->tl.tol;
    }
    else dop853_init(&s->d, n, plant_flow, c, t0, y, rtol, atol, 0.0);
}

int st_step(stepper_t *s, plant_t *c, double t_max)
{
    return s->taylor ? taylor_step(&s->tl, plant_series, c, t_max)
                     : dop853_step(&s->d, plant_flow, c, t_max);
}

void st_dense(stepper_t *s, double tt, double *y)
{
    if (s->taylor) taylor_dense(&s->tl, tt, y);
    else dop853_dense(&s->d, tt, y);
}

/* Restart from (t, x) after an impact: the tracking error re-anchored there. */
void st_reset(stepper_t *s, plant_t *c, double t, const double *x)
{
    double y[DOP853_NMAX];
    plant_anchor(c, t, x, y);
    if (s->taylor) taylor_reset(&s->tl, t, y);
    else dop853_reset(&s->d, plant_flow, c, t, y);
}

/* The state at tt within the last accepted step, by dense output, and L_d there. */
void state_at(stepper_t *s, plant_t *c, double tt, double *x, double *Ld)
{
    double y[DOP853_NMAX];
    st_dense(s, tt, y);
    expand(c, tt, y, x, Ld);
}

void st_fundamental(stepper_t *s, const plant_t *c, double tt, double *Phi)
{
    if (s->taylor) {
        plant_fundamental(c, tt, Phi);
        return;
    }
    double y[DOP853_NMAX];
    dop853_dense(&s->d, tt, y);
    memcpy(Phi, y + 4, 16 * sizeof *Phi);
}
