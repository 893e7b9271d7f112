/* The two paths and the stepper over them; see paths.h. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "hybrid.h"
#include "paths.h"
#include "saltation.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void path_init(path_t *c, const double *p, int control, double t0, int variational)
{
    memset(c, 0, sizeof *c);
    c->p = p;
    c->control = control;
    c->t_a = t0;
    c->t_m = NAN;                       /* nothing remembered yet */
    c->variational = variational;
}

/* e and e_d at time t from the anchor: e = exp(-zeta s) [e_a C + (e_d_a + zeta e_a) S],
 * e_d = exp(-zeta s) [e_d_a C - (K_P e_a + zeta e_d_a) S], s = t - t_a, zeta = K_D / 2,
 * where C'' = kappa^2 C, S' = C, C(0) = 1, S(0) = 0 and kappa^2 = zeta^2 - K_P
 * (cosh/sinh, cos/sin, or 1 and s at critical damping). Exponentials are
 * combined so that nothing overflows for an overdamped law. */
static void tracking_error(const path_t *c, double t, double *e, double *e_d)
{
    const double zeta = 0.5 * c->p[CRW_P_K_D], k_p = c->p[CRW_P_K_P], s = t - c->t_a;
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
    *e = c->e_a * ec + (c->e_d_a + zeta * c->e_a) * es;
    *e_d = c->e_d_a * ec - (k_p * c->e_a + zeta * c->e_d_a) * es;
}

/* L_d (Eq 26) with its derivatives and, on the exact-tracking path, e and e_d at t;
 * remembered, since each step starts where the last one ended. */
static void forcing(path_t *c, double t, double *Ld, double *e, double *e_d)
{
    if (t != c->t_m) {
        c->t_m = t;
        crw_desired(t, c->p, c->Ld_m);
        if (c->control == CRW_CONTROL_TRACKING_EXACT) tracking_error(c, t, &c->e_m, &c->e_d_m);
    }
    memcpy(Ld, c->Ld_m, sizeof c->Ld_m);
    *e = c->e_m;
    *e_d = c->e_d_m;
}

/* The full state x = (theta1, L_c, theta1_d, L_c_d) at time t from the
 * integrator's own state y (4 numbers, or 2 on the exact-tracking path), and
 * L_d with its derivatives (Eq 26) when a controller runs. */
void expand(path_t *c, double t, const double *y, double *x, double *Ld)
{
    double e, e_d;
    if (c->control != CRW_CONTROL_NONE) forcing(c, t, Ld, &e, &e_d);
    if (c->control != CRW_CONTROL_TRACKING_EXACT) {
        memcpy(x, y, 4 * sizeof *x);
        return;
    }
    x[0] = y[0];
    x[1] = Ld[0] - e;
    x[2] = y[1];
    x[3] = Ld[1] - e_d;
}

/* u of Eqs (24)-(26) for L_d of Eq (26), in absolute time; or none. */
double actuator(const double *x, const double *Ld, const path_t *c)
{
    double u = 0.0;
    if (c->control != CRW_CONTROL_NONE) crw_control(x, Ld, c->p, &u);
    return u;
}

/* d/dt of the full state: Eq (10), closed by the controller when one runs. */
void flow4(const double *x, const double *Ld, const path_t *c, double *dx)
{
    if (c->control == CRW_CONTROL_NONE) crw_flow(x, 0.0, c->p, dx);
    else crw_closed_loop(x, Ld, c->p, dx);
}

/* Phi' = A Phi, A = d(x-dot)/dx of the closed loop (generated): the variational
 * equations of the return map. */
static void variations(const double *x, const double *Ld, const path_t *c, const double *Phi,
                       double *dPhi)
{
    double A[16];
    crw_closed_loop_jacobian(x, Ld, c->p, A);
    memcpy(dPhi, Phi, 16 * sizeof *dPhi);
    mat4_left_multiply(A, dPhi);
}

/* Make (t, x) the anchor of the tracking error, and the integrator's state y. */
static int anchor(path_t *c, double t, const double *x, double *y)
{
    if (c->control != CRW_CONTROL_TRACKING_EXACT) {
        memcpy(y, x, 4 * sizeof *y);
        if (!c->variational) return 4;
        double Ld[3] = { 0.0, 0.0, 0.0 };
        crw_desired(t, c->p, Ld);
        flow4(x, Ld, c, c->f0);
        for (int i = 0; i < 16; i++) y[4 + i] = i % 5 == 0;     /* Phi = I */
        return 20;
    }
    double Ld[3], e, e_d;
    forcing(c, t, Ld, &e, &e_d);
    c->t_a = t;
    c->e_m = c->e_a = Ld[0] - x[1];     /* the memo at t follows the new anchor */
    c->e_d_m = c->e_d_a = Ld[1] - x[3];
    y[0] = x[0];
    y[1] = x[2];
    return 2;
}

/* DOP853's right-hand side, on the general path: Eq (10) whole, and the variations
 * when the return map asks for them. (The fast path's integrator takes the Taylor
 * series of zero_dynamics_series instead.) */
static void flow(double t, const double *y, double *dy, void *vc)
{
    path_t *c = (path_t *)vc;
    double x[4], Ld[3];
    expand(c, t, y, x, Ld);
    flow4(x, Ld, c, dy);
    if (c->variational) variations(x, Ld, c, y + 4, dy + 4);
}

/* v of Eq (25) is L_d'' + K_D e' + K_P e, where L_d'' = -(2 pi f_c)^2 L_d (Eq 26) and
 * e'' = -K_D e' - K_P e (Eqs 24-25): linear in (L_d, L_d', e, e') at the expansion
 * point, whatever the point. VB[i] holds the Taylor coefficients of v for the i-th of
 * those four set to one and the others to zero, from the two recurrences; once per run. */
static void v_basis(const double *p, double VB[4][TAYLOR_NMAX])
{
    const double w = 2.0 * M_PI * p[CRW_P_F_C], k_d = p[CRW_P_K_D], k_p = p[CRW_P_K_P];
    for (int i = 0; i < 4; i++) {
        double D[TAYLOR_NMAX + 1] = { i == 0, i == 1 }, E[TAYLOR_NMAX + 1] = { i == 2, i == 3 };
        for (int k = 0; k + 2 <= TAYLOR_NMAX; k++) {
            const double r = crw_taylor_recip[k + 1] * crw_taylor_recip[k + 2];
            D[k + 2] = -w * w * D[k] * r;
            E[k + 2] = -(k_d * (k + 1.0) * E[k + 1] + k_p * E[k]) * r;
        }
        for (int k = 0; k + 2 < TAYLOR_NMAX; k++)       /* v needs order - 1 <= NMAX - 2 */
            VB[i][k] = (k + 1.0) * (k + 2.0) * D[k + 2] + k_d * (k + 1.0) * E[k + 1] + k_p * E[k];
    }
}

/* The Taylor coefficients of theta1 at (t, y) on the fast path: those of v from the
 * basis and (L_d, L_d', e, e') at t, then the generated recurrence. */
static void zero_dynamics_series(double t, const double *y, int order, double *Y, void *vc)
{
    path_t *c = (path_t *)vc;
    double Ld[3], e, e_d, V[TAYLOR_NMAX];
    forcing(c, t, Ld, &e, &e_d);
    for (int k = 0; k + 2 <= order; k++)
        V[k] = Ld[0] * c->VB[0][k] + Ld[1] * c->VB[1][k] + e * c->VB[2][k] + e_d * c->VB[3][k];
    Y[0] = y[0];
    Y[1] = y[1];
    crw_zero_dynamics_taylor(V, order, c->p, Y);
}

void st_init(stepper_t *s, path_t *c, double t0, const double *x0, double rtol, double atol)
{
    double y[DOP853_NMAX];
    const int n = anchor(c, t0, x0, y);
    s->taylor = c->control == CRW_CONTROL_TRACKING_EXACT;
    if (s->taylor) {
        v_basis(c->p, c->VB);
        taylor_init(&s->tl, t0, y, fmin(rtol, atol));
    }
    else dop853_init(&s->d, n, flow, c, t0, y, rtol, atol, 0.0);
}

int st_step(stepper_t *s, path_t *c, double t_max)
{
    return s->taylor ? taylor_step(&s->tl, zero_dynamics_series, c, t_max)
                     : dop853_step(&s->d, flow, c, t_max);
}

void st_dense(stepper_t *s, double tt, double *y)
{
    if (s->taylor) taylor_dense(&s->tl, tt, y);
    else dop853_dense(&s->d, tt, y);
}

/* Restart from (t, x) after an impact: the tracking error re-anchored there. */
void st_reset(stepper_t *s, path_t *c, double t, const double *x)
{
    double y[DOP853_NMAX];
    anchor(c, t, x, y);
    if (s->taylor) taylor_reset(&s->tl, t, y);
    else dop853_reset(&s->d, flow, c, t, y);
}

/* The state at tt within the last accepted step, by dense output, and L_d there. */
void state_at(stepper_t *s, path_t *c, double tt, double *x, double *Ld)
{
    double y[DOP853_NMAX];
    st_dense(s, tt, y);
    expand(c, tt, y, x, Ld);
}
