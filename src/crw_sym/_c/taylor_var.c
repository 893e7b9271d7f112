/* The variational equations of the fast path; see taylor_var.h. */
#include "taylor_var.h"

#include <math.h>
#include <string.h>
#include "taylor.h"

void crw_taylor_var_reset(taylor_var_t *tv)
{
    memset(tv->w, 0, sizeof tv->w);
    tv->w[0][0] = 1.0;                  /* dtheta1/dtheta1(t_a) */
    tv->w[2][1] = 1.0;                  /* dtheta1_d/dtheta1_d(t_a) */
    tv->t0 = NAN;
    tv->n = 0;
}

/* Row j of the sensitivities, (w_j, w_j') at t in the last series. */
static void row_at(const taylor_var_t *tv, int j, double t, double *w)
{
    double D[TAYLOR_NMAX];
    crw_taylor_derivative(tv->W + j * TAYLOR_VAR_ROW, tv->n, D);
    crw_taylor_polynomial(tv->W + j * TAYLOR_VAR_ROW, D, tv->n, t - tv->t0, w);
}

double crw_taylor_var_series(taylor_var_t *tv, double t, const double *V, const double *VB_e,
                       const double *VB_e_d, const double *E, int order, double *Y)
{
    double DV[4 * TAYLOR_VAR_ROW];      /* rows theta1, theta1_d unread: v is free of them */
    double *DV_L_c = DV + TAYLOR_VAR_ROW, *DV_L_c_d = DV + 3 * TAYLOR_VAR_ROW;
    for (int j = 0; j < 4 && !isnan(tv->t0); j++)   /* the sensitivities where the last ends */
        row_at(tv, j, t, tv->w[j]);
    tv->t0 = t;
    tv->n = order;
    for (int j = 0; j < 4; j++) {
        tv->W[j * TAYLOR_VAR_ROW] = tv->w[j][0];
        tv->W[j * TAYLOR_VAR_ROW + 1] = tv->w[j][1];
    }
    /* de/dL_c(t_a) = -E[0], de_d/dL_c(t_a) = -E[2]; for L_c_d(t_a), -E[1] and -E[3] */
    for (int k = 0; k + 2 <= order; k++) {
        DV_L_c[k] = -(E[0] * VB_e[k] + E[2] * VB_e_d[k]);
        DV_L_c_d[k] = -(E[1] * VB_e[k] + E[3] * VB_e_d[k]);
    }
    crw_zero_dynamics_variational_taylor(V, DV, order, tv->C, Y, tv->W);
    double h = INFINITY;
    for (int j = 0; j < 4; j++)
        h = fmin(h, crw_taylor_step_size(tv->W + j * TAYLOR_VAR_ROW, order - 1, tv->tol, tv->w[j]));
    return h;
}

void crw_taylor_var_phi(const taylor_var_t *tv, double t, const double *E, double *Phi)
{
    for (int j = 0; j < 4; j++) {
        double w[2];
        row_at(tv, j, t, w);
        Phi[j] = w[0];                  /* row theta1 */
        Phi[8 + j] = w[1];              /* row theta1_d */
        Phi[4 + j] = Phi[12 + j] = 0.0; /* L_c does not depend on theta1 */
    }
    Phi[5] = E[0];                      /* L_c = L_d - e: dL_c/dL_c(t_a) = de/de_a */
    Phi[7] = E[1];
    Phi[13] = E[2];
    Phi[15] = E[3];
}
