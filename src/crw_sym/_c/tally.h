/* The efficiency of each step asked for (hybrid.h: a recorded step, when
 * crw_options_t.tally is set), tallied along the flow (derive/energy.py): the
 * actuator's work W = integral of P = u L_c-dot, its positive part and its absolute
 * value (P split at its located zeros, the zeros of u and of L_c-dot), gravity's work
 * V(start) - V(impact), the impact loss T(x-) - T(x+), the peak |u| (its extrema
 * located by du/dt), and the extrema of L_c (the zeros of L_c-dot). Between two zeros
 * of P the integral of P is Gauss-Legendre quadrature on the dense output on the
 * general path; on the fast path it is E's increase over the piece, since dE/dt = P
 * exactly along Eq (10) (derive/energy.py), at no cost. */
#ifndef TALLY_H
#define TALLY_H

#include "hybrid.h"
#include "plant.h"
#include "stepper.h"

typedef struct {
    int on;                     /* whether the step is tallied: its fields NaN if not */
    double t, x[4], u, u_d;     /* at the end of the last span */
    double V0;                  /* the potential at the step's start */
    double E_mark;              /* E at the last zero of P (the fast path's quadrature) */
} tally_t;

/* A step starts at (t, x, L_d): its first instant counts for the peak and the extrema;
 * with ty->on zero, its efficiency is NaN, and crw_tally_span and crw_tally_impact leave it so. */
void crw_tally_begin(tally_t *ty, crw_step_t *step, double t, const double *x, const double *Ld,
                 const plant_t *c);

/* The flow from the last span's end to t_b (x, Ld there), within the integrator's last
 * step: the zeros of P and the extrema of u and L_c located, the work integrated. */
void crw_tally_span(tally_t *ty, crw_step_t *step, stepper_t *s, plant_t *c, double t_b,
                const double *x, const double *Ld);

/* The step's impact, x just before it (on the guard), xp just after: gravity's work over
 * the step and the impact loss. */
void crw_tally_impact(const tally_t *ty, crw_step_t *step, const double *x, const double *xp,
                  const plant_t *c);

#endif /* TALLY_H */
