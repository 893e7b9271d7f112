/* The stepper over the two integration paths (plant.h): DOP853 on the general
 * path and for the passive walker, the Taylor series of the zero dynamics on the
 * fast path; one step at a time, with dense output over the last step. */
#ifndef STEPPER_H
#define STEPPER_H

#include "dop853.h"
#include "plant.h"
#include "taylor.h"

typedef struct {
    int taylor;
    dop853_t d;
    taylor_t tl;
} stepper_t;

/* Start at (t0, x0); one step, never past t_max (0, or 1 for an underflow, 2 for a
 * non-finite state); y at tt within the last step (the state's own: theta1 and theta1_d
 * on the fast path, x on the general one, its variations left out); restart after an
 * impact at
 * (t, x); the full state and L_d at tt within the last step. */
void crw_st_init(stepper_t *s, plant_t *c, double t0, const double *x0, double rtol, double atol);
int crw_st_step(stepper_t *s, plant_t *c, double t_max);
/* crw_st_step on the fast path of a plain run, once s->tl.Y holds the series at the
 * current point (crw_plant_series_input and the lanes' recurrence) and t_max > t. */
int crw_st_step_from_series(stepper_t *s, plant_t *c, double t_max);
void crw_st_dense(stepper_t *s, double tt, double *y);
void crw_st_reset(stepper_t *s, plant_t *c, double t, const double *x);
void crw_state_at(stepper_t *s, plant_t *c, double tt, double *x, double *Ld);

/* Phi = dx(tt)/dx(t_a) at tt within the last step, from the last anchor t_a (the
 * start or the last impact), when the variational equations run. */
void crw_st_fundamental(stepper_t *s, const plant_t *c, double tt, double *Phi);

static inline double st_t(const stepper_t *s) { return s->taylor ? s->tl.t : s->d.t; }
static inline double st_t_old(const stepper_t *s)
{
    return s->taylor ? s->tl.t_old : s->d.t_old;
}
static inline const double *st_y(const stepper_t *s) { return s->taylor ? s->tl.y : s->d.y; }

#endif /* STEPPER_H */
