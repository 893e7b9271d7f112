/* The two paths of the hybrid integrator, and the stepper over them: the general
 * path integrates Eq (10) whole with DOP853 (any u; with the variational equations
 * for the return map); the fast path integrates theta1 only, by the Taylor series of
 * the zero dynamics, with the tracking error e = L_d - L_c in closed form. Between
 * the stepper and hybrid.c, which owns the events and the run. */
#ifndef PATHS_H
#define PATHS_H

#include "dop853.h"
#include "taylor.h"

/* The run's context. On the exact-tracking path the integrator carries only
 * y = (theta1, theta1_d); the tracking error e = L_d - L_c is the solution of
 * e'' + K_D e' + K_P e = 0 (Eqs 24-26 give L_c_dd = v exactly) from its value
 * (e_a, e_d_a) at the anchor time t_a, the last impact or the start. */
typedef struct {
    const double *p;
    int control;
    double t_a, e_a, e_d_a;
    double t_m, Ld_m[3], e_m, e_d_m;    /* memo: L_d and e at t_m (the last time asked) */
    double VB[4][TAYLOR_NMAX];          /* the Taylor basis of v; see v_basis */
    int variational;                    /* the general path carries Phi = dx/dx0 too */
    double f0[4];                       /* x-dot at the step's start, for the saltation */
} path_t;

/* The integrator of the run: DOP853 (general path, passive walker), or the
 * Taylor series of the zero dynamics (fast path). */
typedef struct {
    int taylor;
    dop853_t d;
    taylor_t tl;
} stepper_t;

/* The context of a run from t0: parameters p, a crw_control, the variational
 * equations alongside on the general path when variational is nonzero. */
void path_init(path_t *c, const double *p, int control, double t0, int variational);

/* The full state x = (theta1, L_c, theta1_d, L_c_d) at t from the integrator's own y,
 * and L_d with its derivatives (Eq 26) when a controller runs. */
void expand(path_t *c, double t, const double *y, double *x, double *Ld);

/* u of Eqs (24)-(26), or 0 for the passive walker. */
double actuator(const double *x, const double *Ld, const path_t *c);

/* d/dt of the full state: Eq (10), closed by the controller when one runs. */
void flow4(const double *x, const double *Ld, const path_t *c, double *dx);

/* The stepper: start at (t0, x0); one step, never past t_max (0, or 1 for an
 * underflow, 2 for a non-finite state); y at tt within the last step; restart after
 * an impact at (t, x); the full state and L_d at tt within the last step. */
void st_init(stepper_t *s, path_t *c, double t0, const double *x0, double rtol, double atol);
int st_step(stepper_t *s, path_t *c, double t_max);
void st_dense(stepper_t *s, double tt, double *y);
void st_reset(stepper_t *s, path_t *c, double t, const double *x);
void state_at(stepper_t *s, path_t *c, double tt, double *x, double *Ld);

static inline double st_t(const stepper_t *s) { return s->taylor ? s->tl.t : s->d.t; }
static inline double st_t_old(const stepper_t *s)
{
    return s->taylor ? s->tl.t_old : s->d.t_old;
}
static inline const double *st_y(const stepper_t *s) { return s->taylor ? s->tl.y : s->d.y; }

#endif /* PATHS_H */
