/* The return map and its Jacobian; see orbit.h.
 *
 * Between impacts the state x = (theta1, L_c, theta1_d, L_c_d) and the
 * fundamental matrix Phi = dx(t)/dx(t0) obey x' = f(t, x), Phi' = A Phi with
 * A = df/dx (generated crw_closed_loop_jacobian). A start later by dt0 gives
 * dx(t) = -Phi f(t0, x0) dt0. The impact time t_i solves theta1 = phi + alpha,
 * so dt_i = -e1.dx(t_i) / e1.f(t_i-) (the saltation), and the reset of
 * Eqs (16), (20), (21) maps the variation through its Jacobian D (generated
 * crw_impact_jacobian): dx+ = D (dx(t_i) + f(t_i-) dt_i). */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "dop853.h"
#include "hybrid.h"
#include "orbit.h"

#define TOL_T 1e-12
#define NV 20                   /* x (4) and Phi (16, row-major) */

typedef struct { const double *p; int with_jacobian; } mctx_t;

static void field(double t, const double *x, const double *p, double *dx)
{
    double Ld[3];
    crw_desired(t, p, Ld);
    crw_closed_loop(x, Ld, p, dx);
}

/* x' = f and, with the Jacobian, Phi' = A Phi. */
static void rhs(double t, const double *y, double *dy, void *vc)
{
    const mctx_t *c = (const mctx_t *)vc;
    double Ld[3], A[16];
    crw_desired(t, c->p, Ld);
    crw_closed_loop(y, Ld, c->p, dy);
    if (!c->with_jacobian) return;
    crw_closed_loop_jacobian(y, Ld, c->p, A);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += A[4 * i + k] * y[4 + 4 * k + j];
            dy[4 + 4 * i + j] = s;
        }
}

enum { EV_IMPACT, EV_FALL, EV_LIFT, N_EV };

typedef struct { int k; const mctx_t *c; } ectx_t;

static double event(double t, const double *y, void *ve)
{
    const ectx_t *e = (const ectx_t *)ve;
    const double *p = e->c->p;
    double Ld[3], u, l2;
    switch (e->k) {
    case EV_IMPACT: return y[0] - (p[CRW_P_PHI] + p[CRW_P_ALPHA]);
    case EV_FALL:   return y[0] - (p[CRW_P_PHI] - p[CRW_P_ALPHA]);
    default:
        crw_desired(t, p, Ld);
        crw_control(y, Ld, p, &u);
        crw_lambda2(y, u, p, &l2);
        return l2;
    }
}

static const int direction[N_EV] = { +1, -1, -1 };

static int crossed(int k, double g0, double g1)
{
    return direction[k] > 0 ? (g0 < 0.0 && g1 >= 0.0) : (g0 >= 0.0 && g1 < 0.0);
}

/* Start a step from (t0, x0): y = (x0, I). */
static void start(double *y, const double *x0)
{
    memcpy(y, x0, 4 * sizeof *y);
    memset(y + 4, 0, 16 * sizeof *y);
    for (int i = 0; i < 4; i++) y[4 + 5 * i] = 1.0;
}

/* The step's Jacobian in z coordinates from Phi at t_i, f0 = f(t0, x0),
 * fm = f(t_i-, x-) and D = dx+/dx-; see the header comment. */
static void step_jacobian(const double *Phi, const double *f0, const double *fm,
                          const double *D, double *J)
{
    double S[16], M[16], c[4], G[4][4];
    for (int i = 0; i < 4; i++)         /* saltation: I - fm e1^T / (e1 . fm) */
        for (int j = 0; j < 4; j++)
            S[4 * i + j] = (i == j) - (j == 0 ? fm[i] / fm[0] : 0.0);
    for (int i = 0; i < 4; i++)         /* M = D S Phi */
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) {
                double sp = 0.0;
                for (int l = 0; l < 4; l++) sp += S[4 * k + l] * Phi[4 * l + j];
                s += D[4 * i + k] * sp;
            }
            M[4 * i + j] = s;
        }
    for (int i = 0; i < 4; i++) {       /* dx+/dt0 = -M f0 */
        double s = 0.0;
        for (int j = 0; j < 4; j++) s += M[4 * i + j] * f0[j];
        c[i] = -s;
    }
    /* z = (x[1], x[2], x[3], t): rows 1..3 of M and c; the time row from dt_i. */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) G[i][j] = M[4 * (i + 1) + j + 1];
        G[i][3] = c[i + 1];
    }
    double pf = 0.0;
    for (int j = 0; j < 4; j++) pf += Phi[j] * f0[j];
    for (int j = 0; j < 3; j++) G[3][j] = -Phi[j + 1] / fm[0];
    G[3][3] = pf / fm[0];
    memcpy(J, G, sizeof G);
}

static void matmul4(const double *A, double *B)       /* B = A B */
{
    double C[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += A[4 * i + k] * B[4 * k + j];
            C[4 * i + j] = s;
        }
    memcpy(B, C, sizeof C);
}

void crw_return_map(const double *p, const double *z0, int n, double rtol, double atol,
                    double t_max_step, int with_jacobian, crw_map_t *out)
{
    mctx_t ctx = { p, with_jacobian };
    const int nv = with_jacobian ? NV : 4;
    double x0[4] = { p[CRW_P_PHI] - p[CRW_P_ALPHA], z0[0], z0[1], z0[2] };
    double t0 = z0[3], y[NV], f0[4], g[N_EV];
    dop853_t s;
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 4; i++) out->jac[5 * i] = 1.0;
    memcpy(out->z, z0, sizeof out->z);
    out->status = CRW_T_END;
    start(y, x0);
    dop853_init(&s, nv, rhs, &ctx, t0, y, rtol, atol, 0.0);
    field(t0, x0, p, f0);
    for (int k = 0; k < N_EV; k++) { ectx_t e = { k, &ctx }; g[k] = event(t0, y, &e); }
    while (out->n_done < n) {
        if (s.t - t0 > t_max_step) { out->status = CRW_STEP_LIMIT; break; }
        int rc = dop853_step(&s, rhs, &ctx, t0 + t_max_step + 1.0);
        if (rc == 1) { out->status = CRW_UNDERFLOW; break; }
        if (rc == 2) { out->status = CRW_NONFINITE; break; }
        double t_ev[N_EV];
        int first = -1;
        for (int k = 0; k < N_EV; k++) {
            ectx_t e = { k, &ctx };
            double g_new = event(s.t, s.y, &e);
            t_ev[k] = INFINITY;
            if (crossed(k, g[k], g_new)) {
                t_ev[k] = dop853_root(&s, event, &e, s.t_old, s.t, TOL_T);
                if (first < 0 || t_ev[k] < t_ev[first]) first = k;
            }
            g[k] = g_new;
        }
        if (first < 0) continue;
        if (first != EV_IMPACT) {
            out->status = first == EV_FALL ? CRW_FELL_BACKWARD : CRW_LIFT_OFF;
            break;
        }
        double ym[NV], xp[4], fm[4], D[16], J[16];
        const double ti = t_ev[EV_IMPACT];
        dop853_dense(&s, ti, ym);
        ym[0] = p[CRW_P_PHI] + p[CRW_P_ALPHA];         /* on the guard exactly */
        crw_impact(ym, p, xp);
        if (with_jacobian) {
            field(ti, ym, p, fm);
            crw_impact_jacobian(ym, p, D);
            step_jacobian(ym + 4, f0, fm, D, J);
            matmul4(J, out->jac);
        }
        out->n_done++;
        out->z[0] = xp[1];
        out->z[1] = xp[2];
        out->z[2] = xp[3];
        out->z[3] = ti;
        t0 = ti;
        memcpy(x0, xp, sizeof x0);
        field(t0, x0, p, f0);
        start(y, x0);
        dop853_reset(&s, rhs, &ctx, t0, y);
        for (int k = 0; k < N_EV; k++) { ectx_t e = { k, &ctx }; g[k] = event(t0, y, &e); }
    }
    out->nfev = s.nfev;
}
