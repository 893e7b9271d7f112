/* The variational equations of the fast path, for the return map's Jacobian:
 * Phi = dx(t)/dx(t_a) from the anchor t_a (the last impact), x = (theta1, L_c, theta1_d,
 * L_c_d). Under exact tracking theta1's rows come from the Taylor series of the zero
 * dynamics' variational equations (the generated crw_zero_dynamics_variational_taylor,
 * derive/variational.py), on the steps of theta1's own series; L_c's rows from the
 * tracking error's fundamental matrix E = d(e, e_d)(t)/d(e_a, e_d_a), since
 * L_c = L_d - e and (e_a, e_d_a) = (L_d, L_d_d)(t_a) - (L_c, L_c_d)(t_a). */
#ifndef TAYLOR_VAR_H
#define TAYLOR_VAR_H

#include "crw_model.h"

#define TAYLOR_VAR_ROW (CRW_TAYLOR_MAX + 1)    /* the generated function's row length */

typedef struct {
    double tol;                 /* the Taylor integrator's, for the step the sensitivities allow */
    double t0;                  /* expansion point of the series W (NAN: none since the anchor) */
    int n;                      /* their highest coefficient */
    double w[4][2];             /* (dtheta1, dtheta1_d)/dx0[j] at t0 */
    double W[4 * TAYLOR_VAR_ROW];   /* row j: the Taylor coefficients of dtheta1/dx0[j] */
    double C[CRW_ZERO_DYNAMICS_VARIATIONAL_TAYLOR_NC];  /* the run's constants of the series
                                               (crw_zero_dynamics_variational_taylor_constants) */
} taylor_var_t;

/* Phi = I at the anchor. */
void crw_taylor_var_reset(taylor_var_t *tv);

/* At t, where the last series (if any) ends: theta1's coefficients Y[2..order] from
 * Y[0], Y[1] and v's coefficients V, as crw_zero_dynamics_taylor, and those of the
 * sensitivities. v's coefficients depend on the anchor through e, e_d at t only, as
 * e VB_e + e_d VB_e_d (the Taylor basis of v, paths.c); E (row-major 2x2) is the
 * tracking error's fundamental matrix at t. Returns the step the sensitivities' series
 * allow (crw_taylor_step_size): through dv/dL_c(t_a) they carry the tracking error's fast
 * modes at full weight, where theta1 sees them scaled by the small e. */
double crw_taylor_var_series(taylor_var_t *tv, double t, const double *V, const double *VB_e,
                       const double *VB_e_d, const double *E, int order, double *Y);

/* Phi (row-major 4x4) at t within the last series; E the fundamental matrix at t. */
void crw_taylor_var_phi(const taylor_var_t *tv, double t, const double *E, double *Phi);

#endif /* TAYLOR_VAR_H */
