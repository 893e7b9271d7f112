/* Forward sensitivities of n steps of the general path in the initial state and the
 * parameters (derive/sensitivity.py, generated/crw_sensitivity.h).
 *
 * From z0 = (L_c, theta1_d, L_c_d, t) just after an impact (theta1 = phi - alpha, Eq 21)
 * DOP853 integrates the drive's field x' = f(x, t - t_r, p) with Y = dx(t)/d(z0, p), a
 * 4 x NC matrix of NC = 4 + CRW_NS columns (z0's four, then the parameters of
 * crw_sens_param_index): Y' = df/dx Y - df/dt dt_r + [0 | df/dp], Y(t0) = [e2 e3 e4
 * -f(t0) | dx0/dp] (x(t) moves with t0 as -Phi(t, t0) f(t0); dx0/dp is d(theta1+)/dp in
 * the first row). t_r is 0 for a drive that does not reset (crw_sens_drive_t.resets);
 * for the phase reset it is the start t0, then each impact's t_i, with dt_r = dt_i (e4 at
 * the start), so that the field after an impact starts again at time 0. Alongside, the work W = int P of the power P = u L_c_d and its
 * derivatives Q (NC), Q' = dP/dx Y + [0 | dP/dp]; W+ = int max(P, 0) and
 * W_abs = int |P| are sums of the pieces of W between the zeros of P, located on the dense
 * output, so that no kink is integrated.
 *
 * An impact ends a step when the guard theta1 - theta1_impact(p) of Eq (21) reaches
 * zero, located by Newton on the dense output. Its time varies by
 * dt_i = -(dg/dx Y + [0 | dg/dp]) / (dg/dx f-), the state just before it by
 * dx- = Y + f- dt_i, just after it by dx+ = D dx- + [0 | dx+/dp] (D = d(x+)/dx-, Eqs 16,
 * 20, 21); the flow after it starts from Y = dx+ - f+ dt_i, and Q gains
 * (P- - P+) dt_i (the integral's end moves with the impact; at the start Q = -P0 dt0); P's own
 * explicit time derivative carries -dP/dt dt_r into Q'. */
#ifndef CRW_SENS_H
#define CRW_SENS_H

#include "crw_sensitivity.h"

enum {
    CRW_SENS_NC = 4 + CRW_NS,   /* columns of every derivative: z0's four, then p's */
    /* one row of samples[]: x (4), then dx/d(z0, p) (4 x NC, row-major) */
    CRW_SENS_NSAMPLE = 4 + 4 * CRW_SENS_NC,
    /* one row of impacts[]: t_i, x- (4), x+ (4), dt_i/d(z0, p) (NC), dx-/d(z0, p) and
     * dx+/d(z0, p) (4 x NC each, row-major) */
    CRW_SENS_NIMPACT = 9 + 9 * CRW_SENS_NC,
    /* out[]: z_n (4), dz_n/d(z0, p) (4 x NC), the works W, W+, W_abs [J] (3), their
     * d/d(z0, p) (3 x NC) */
    CRW_SENS_NOUT = 7 + 7 * CRW_SENS_NC
};

/* n steps of the general path from z0 under the drive (a CRW_DRIVE_* of
 * crw_sensitivity.h) with parameters p (layout of crw_model.h), DOP853 at rtol, atol;
 * a step lasts at most t_max_step [s]. Writes out[CRW_SENS_NOUT]; impacts[n *
 * CRW_SENS_NIMPACT], one row per impact; and for the n_samples increasing times
 * t_samples[] within the run, samples[n_samples * CRW_SENS_NSAMPLE] (at an impact
 * instant the state just before it; rows past the run untouched). Returns a crw_status:
 * CRW_T_END once all n steps were made; info[0] the impacts reached, info[1] the
 * right-hand side evaluations. */
int crw_sensitivity(const double *p, int drive, const double *z0, int n, double rtol,
                    double atol, double t_max_step, const double *t_samples, long n_samples,
                    double *samples, double *impacts, double *out, long *info);

#endif /* CRW_SENS_H */
