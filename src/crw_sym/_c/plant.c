/* The plant on each integration path; see plant.h. */
#include <math.h>
#include <string.h>
#include "augment.h"
#include "crw_model.h"
#include "mode.h"
#include "plant.h"
#include "saltation.h"

void crw_plant_init(plant_t *c, const double *p, int mode, double t0, int variational)
{
    memset(c, 0, sizeof *c);
    c->p = p;
    c->mode = mode;
    c->t_a = c->t_r = t0;
    c->t_m = NAN;                       /* nothing remembered yet */
    c->variational = variational;
    if (mode != CRW_MODE_TRACKING_EXACT) return;
    crw_outer_loop_basis(p, &c->VB[0][0]);
    crw_zero_dynamics_taylor_constants(p, c->C);
    if (variational) crw_zero_dynamics_variational_taylor_constants(p, c->tv.C);
}

/* e and e_d at time t from the anchor: e = exp(-zeta s) [e_a C + (e_d_a + zeta e_a) S],
 * e_d = exp(-zeta s) [e_d_a C - (K_P e_a + zeta e_d_a) S], s = t - t_a, zeta = K_D / 2,
 * where C'' = kappa^2 C, S' = C, C(0) = 1, S(0) = 0 and kappa^2 = zeta^2 - K_P
 * (cosh/sinh, cos/sin, or 1 and s at critical damping). Exponentials are
 * combined so that nothing overflows for an overdamped law. */
static void tracking_error_from(const double *p, double s, double e_a, double e_d_a,
                                double *e, double *e_d)
{
    const double zeta = 0.5 * p[CRW_P_K_D], k_p = p[CRW_P_K_P];
    const double kappa2 = zeta * zeta - k_p;
    double ec, es;                          /* exp(-zeta s) C(s) and exp(-zeta s) S(s) */
    if (kappa2 > 0.0) {
        const double kappa = sqrt(kappa2);
        if (kappa * s < 1.0) {
            const double decay = exp(-zeta * s);
            ec = decay * cosh(kappa * s);
            es = decay * sinh(kappa * s) / kappa;
        } else {
            const double slow = exp((kappa - zeta) * s), fast = exp(-(kappa + zeta) * s);
            ec = 0.5 * (slow + fast);
            es = 0.5 * (slow - fast) / kappa;
        }
    } else if (kappa2 < 0.0) {
        const double omega = sqrt(-kappa2), decay = exp(-zeta * s);
        ec = decay * cos(omega * s);
        es = decay * sin(omega * s) / omega;
    } else {
        ec = exp(-zeta * s);
        es = s * ec;
    }
    *e = e_a * ec + (e_d_a + zeta * e_a) * es;
    *e_d = e_d_a * ec - (k_p * e_a + zeta * e_d_a) * es;
}

static void tracking_error(const plant_t *c, double t, double *e, double *e_d)
{
    tracking_error_from(c->p, t - c->t_a, c->e_a, c->e_d_a, e, e_d);
}

/* d(e, e_d)(t)/d(e_a, e_d_a), row-major 2x2: e is linear in its anchor, so the
 * columns are the solutions from the unit anchors. */
static void tracking_error_fundamental(const plant_t *c, double t, double *E)
{
    tracking_error_from(c->p, t - c->t_a, 1.0, 0.0, &E[0], &E[2]);
    tracking_error_from(c->p, t - c->t_a, 0.0, 1.0, &E[1], &E[3]);
}

int crw_plant_forced(const plant_t *c)
{
    return c->mode == CRW_MODE_TRACKING || c->mode == CRW_MODE_TRACKING_EXACT
           || c->mode == CRW_MODE_PHASE_RESET || c->mode == CRW_MODE_FOURIER;
}

int crw_plant_resets(const plant_t *c)
{
    return c->mode == CRW_MODE_PHASE_RESET || c->mode == CRW_MODE_FOURIER;
}

double crw_plant_jerk_corrected(const plant_t *c, const double *x, const double *Ld, int which,
                            double rate)
{
    double gains[2];
    if (c->mode != CRW_MODE_FOURIER) return rate;
    crw_jerk_gains(x, Ld, c->p, gains);
    return rate + gains[which] * c->jerk_m;
}

/* L_d (Eq 26, or restarted at t_r by the phase reset) with its derivatives and, on the
 * exact-tracking path, e and e_d at t; remembered, since each step starts where the last
 * one ended. */
static void forcing(plant_t *c, double t, double *Ld, double *e, double *e_d)
{
    if (t != c->t_m) {
        c->t_m = t;
        if (c->mode == CRW_MODE_PHASE_RESET) {
            crw_desired_phase_reset(t - c->t_r, c->p, c->Ld_m);
        } else if (c->mode == CRW_MODE_FOURIER) {
            double d[4];
            const double omega = 6.283185307179586 * c->p[CRW_P_F_C];   /* 2 pi f_c */
            crw_desired_fourier(t - c->t_r, c->p, d);
            memcpy(c->Ld_m, d, sizeof c->Ld_m);
            c->jerk_m = d[3] + omega * omega * d[1];
        } else {
            crw_desired(t, c->p, c->Ld_m);
        }
        if (c->mode == CRW_MODE_TRACKING_EXACT) tracking_error(c, t, &c->e_m, &c->e_d_m);
    }
    memcpy(Ld, c->Ld_m, sizeof c->Ld_m);
    *e = c->e_m;
    *e_d = c->e_d_m;
}

/* The full state x = (theta1, L_c, theta1_d, L_c_d) at time t from the
 * integrator's own state y (4 numbers, or 2 on the exact-tracking path), and
 * L_d with its derivatives (Eq 26) when a controller runs. */
void crw_plant_desired(plant_t *c, double t, double *Ld)
{
    double e, e_d;
    if (crw_plant_forced(c)) forcing(c, t, Ld, &e, &e_d);
}

void crw_expand(plant_t *c, double t, const double *y, double *x, double *Ld)
{
    double e, e_d;
    if (crw_plant_forced(c)) forcing(c, t, Ld, &e, &e_d);
    if (c->mode != CRW_MODE_TRACKING_EXACT) {
        memcpy(x, y, 4 * sizeof *x);
        return;
    }
    x[0] = y[0];
    x[1] = Ld[0] - e;
    x[2] = y[1];
    x[3] = Ld[1] - e_d;
}

/* u and its gradient in (L_c, L_c_d): the spring-damper's, or zero for the passive walker
 * (the tracking modes do not ask). */
static void unforced(const double *x, const plant_t *c, double *u)
{
    u[0] = u[1] = u[2] = 0.0;
    if (c->mode == CRW_MODE_SPRING) crw_spring(x, c->p, u);
}

/* u of Eqs (24)-(25) for the L_d being tracked; the spring-damper's; or none. */
double crw_actuator(const double *x, const double *Ld, const plant_t *c)
{
    double u[3];
    if (crw_plant_forced(c)) {
        crw_control(x, Ld, c->p, u);
        return u[0];
    }
    unforced(x, c, u);
    return u[0];
}

double crw_actuator_and_rate(const double *x, const double *Ld, const plant_t *c, double *rate)
{
    double u[3], dx[4];
    if (crw_plant_forced(c)) {
        crw_control_rate(x, Ld, c->p, u);
        *rate = crw_plant_jerk_corrected(c, x, Ld, 0, u[1]);
        return u[0];
    }
    unforced(x, c, u);
    crw_flow(x, u[0], c->p, dx);
    *rate = u[1] * x[3] + u[2] * dx[3];
    return u[0];
}

/* d/dt of the full state: Eq (10), closed by the controller when one tracks L_d, or with
 * the spring-damper's u (0 for the passive walker). */
void crw_flow4(const double *x, const double *Ld, const plant_t *c, double *dx)
{
    double u[3];
    if (crw_plant_forced(c)) {
        crw_closed_loop(x, Ld, c->p, dx);
        return;
    }
    unforced(x, c, u);
    crw_flow(x, u[0], c->p, dx);
}

/* Phi' = A Phi, A = d(x-dot)/dx of the closed loop (generated), or of Eq (10) with u's
 * gradient: d(flow)/dx + d(flow)/du du/dx. The variational equations of the return map. */
static void variations(const double *x, const double *Ld, const plant_t *c, const double *Phi,
                       double *dPhi)
{
    double A[16], u[3], J[20];
    if (crw_plant_forced(c)) {
        crw_closed_loop_jacobian(x, Ld, c->p, A);
    } else {
        unforced(x, c, u);
        crw_flow_jacobian(x, u[0], c->p, J);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                A[4 * i + j] = J[4 * i + j] + J[16 + i] * (j == 1 ? u[1] : j == 3 ? u[2] : 0.0);
    }
    memcpy(dPhi, Phi, 16 * sizeof *dPhi);
    crw_mat4_left_multiply(A, dPhi);
}

int crw_plant_anchor(plant_t *c, double t, const double *x, double *y)
{
    if (crw_plant_resets(c)) {                      /* L_d restarts here */
        c->t_r = t;
        c->t_m = NAN;
    }
    if (c->aug) {                               /* the augmented state's next start */
        memcpy(y, c->aug->y, CRW_AUG_NY * sizeof *y);
        memcpy(y, x, 4 * sizeof *y);
        return CRW_AUG_NY;
    }
    if (c->mode != CRW_MODE_TRACKING_EXACT) {
        memcpy(y, x, 4 * sizeof *y);
        if (!c->variational) return 4;
        double Ld[3] = { 0.0, 0.0, 0.0 };
        crw_plant_desired(c, t, Ld);
        crw_flow4(x, Ld, c, c->f0);
        for (int i = 0; i < 16; i++) y[4 + i] = i % 5 == 0;     /* Phi = I */
        return 20;
    }
    double Ld[3], e, e_d;
    forcing(c, t, Ld, &e, &e_d);
    c->t_a = t;
    c->e_m = c->e_a = Ld[0] - x[1];     /* the memo at t follows the new anchor */
    c->e_d_m = c->e_d_a = Ld[1] - x[3];
    if (c->variational) {               /* Phi = I from here, and x-dot for the saltation */
        crw_flow4(x, Ld, c, c->f0);
        crw_taylor_var_reset(&c->tv);
    }
    y[0] = x[0];
    y[1] = x[2];
    return 2;
}

/* DOP853's right-hand side, on the general path: Eq (10) whole, and the variations
 * when the return map asks for them; or the sensitivity run's augmented field. */
void crw_plant_flow(double t, const double *y, double *dy, void *vc)
{
    plant_t *c = (plant_t *)vc;
    double x[4], Ld[3];
    if (c->aug) {
        crw_aug_flow(c->aug, c, t, y, dy);
        return;
    }
    crw_expand(c, t, y, x, Ld);
    crw_flow4(x, Ld, c, dy);
    if (c->variational) variations(x, Ld, c, y + 4, dy + 4);
}

/* The Taylor coefficients of theta1 at (t, y) on the fast path: those of v from the
 * basis and (L_d, L_d', e, e') at t, then the generated recurrence. */
void crw_plant_series_input(plant_t *c, double t, const double *y, int order, double *Y)
{
    double Ld[3], e, e_d;
    forcing(c, t, Ld, &e, &e_d);
    for (int k = 0; k + 2 <= order; k++)
        c->V[k] = Ld[0] * c->VB[0][k] + Ld[1] * c->VB[1][k] + e * c->VB[2][k]
                  + e_d * c->VB[3][k];
    Y[0] = y[0];
    Y[1] = y[1];
}

double crw_plant_series(double t, const double *y, int order, double *Y, void *vc)
{
    plant_t *c = (plant_t *)vc;
    crw_plant_series_input(c, t, y, order, Y);
    if (c->variational) {               /* with the sensitivities, for the return map */
        double E[4];
        tracking_error_fundamental(c, t, E);
        return crw_taylor_var_series(&c->tv, t, c->V, c->VB[2], c->VB[3], E, order, Y);
    }
    crw_zero_dynamics_taylor(c->V, order, c->C, Y);
    return INFINITY;
}

void crw_plant_fundamental(const plant_t *c, double t, double *Phi)
{
    double E[4];
    tracking_error_fundamental(c, t, E);
    crw_taylor_var_phi(&c->tv, t, E, Phi);
}
