/* The augmented plant of the sensitivity run (sensitivity.h): the state x with
 * Y = dx(t)/d(z0, p), a 4 x NC matrix of NC = 4 + CRW_NS columns (z0's four, then the
 * parameters of crw_sens_param_index), the work W = int P of the power P = u L_c_d and
 * Q = dW/d(z0, p) at fixed t, all integrated by the stepper (stepper.h) on the general
 * path; its events are the table's (events.h), its power split the tally's (tally.h).
 *
 * Between impacts x' = f(x, t - t_r, p) under the drive, Y' = df/dx Y - df/dt dt_r
 * + [0 | df/dp], Q' = dP/dx Y - dP/dt dt_r + [0 | dP/dp], from Y(t0) = [e2 e3 e4 -f(t0) |
 * dx0/dp] (x(t) moves with t0 as -Phi(t, t0) f(t0); dx0/dp is d(theta1+)/dp in the first
 * row) and Q(t0) = -P(t0) e4. t_r is 0 for a drive that does not reset
 * (crw_sens_drive_t.resets); for one that does it is the start t0, then each impact's t_i,
 * with dt_r = dt_i (e4 at the start), so that the field after an impact starts again at
 * time 0.
 *
 * At an impact, when the guard theta1 - theta1_impact(p) of Eq (21) reaches zero, its
 * time varies by dt_i = -(dg/dx Y + [0 | dg/dp]) / (dg/dx f-), the state just before it
 * by dx- = Y + f- dt_i, just after it by dx+ = D dx- + [0 | dx+/dp] (D = d(x+)/dx-, Eqs 16,
 * 20, 21); the flow after it starts from Y = dx+ - f+ dt_i, and Q from Q + (P- - P+) dt_i
 * (the integral's end moves with the impact).
 *
 * W+ = int max(P, 0) and W_abs = int |P| are sums of the pieces of W between the zeros of
 * P that the tally locates: each piece is J_b - J_a of the smooth J = int P, its total
 * derivative D_b - D_a with D = dJ/d(z0, p) as the boundary moves (Q at a zero of P or at
 * a fixed end; at an impact Q(t_i-) + P- dt_i, the same from either side). */
#ifndef CRW_AUGMENT_H
#define CRW_AUGMENT_H

#include "crw_sensitivity.h"
#include "sensitivity.h"
#include "stepper.h"

/* y = (x (4), Y (4 x NC), W (1), Q (NC)). */
enum {
    CRW_AUG_Y = 4,
    CRW_AUG_W = 4 + 4 * CRW_SENS_NC,
    CRW_AUG_Q = CRW_AUG_W + 1,
    CRW_AUG_NY = CRW_AUG_Q + CRW_SENS_NC
};

typedef struct crw_aug {
    const crw_sens_drive_t *drive;      /* generated (derive/sensitivity.py, DRIVES) */
    double y[CRW_AUG_NY];                   /* where the next flow starts */
    double dt_r[CRW_SENS_NC];           /* dt_r/d(z0, p): zero unless the drive resets */
    double t_jump, J_jump, D_jump[CRW_SENS_NC];     /* W and D at the last impact */
    double J_a, D_a[CRW_SENS_NC];       /* W and D at the last piece's end */
    double works[3], dworks[3][CRW_SENS_NC];        /* W, W+, W_abs and their D so far */
    double *impacts;                    /* one row (CRW_SENS_NIMPACT) per impact */
    long n_impacts;
} crw_aug_t;

/* The run from z0 under the drive mode (a crw_mode with sensitivities) with parameters
 * p: the start of y, and x0 (its first four) for crw_run; impacts[] filled as the run
 * goes. */
void crw_aug_begin(crw_aug_t *a, const double *p, int mode, const double *z0, double *impacts,
               double *x0);

/* The augmented right-hand side at (t, y) on plant c. */
void crw_aug_flow(const crw_aug_t *a, const plant_t *c, double t, const double *y, double *dy);

/* The impact at t_i (x just before it, on the guard; the stepper's last step holds t_i):
 * its row of impacts[], the start of the next flow (a->y, x+ in its first four), and the
 * impact's W and D for the tally's last piece. */
void crw_aug_jump(crw_aug_t *a, stepper_t *s, const plant_t *c, double t_i, const double *x);

/* One piece of W, from the last piece's end to t_b within the stepper's last step (P of
 * one sign over it): J_b - J_a, added to the works and their derivatives. */
double crw_aug_piece(crw_aug_t *a, stepper_t *s, double t_b);

/* One row of samples[] at t within the stepper's last step: x and Y. */
void crw_aug_sample(stepper_t *s, double t, double *row);

/* out[CRW_SENS_NOUT] after the last impact. */
void crw_aug_finish(const crw_aug_t *a, double *out);

#endif /* CRW_AUGMENT_H */
