/* Forward sensitivities in the initial state and the parameters; see sensitivity.h. */
#include <math.h>
#include <string.h>
#include "crw_model.h"
#include "dop853.h"
#include "root.h"
#include "sensitivity.h"
#include "status.h"

#define NC CRW_SENS_NC
#define NS CRW_NS
/* y = (x (4), Y (4 x NC), W, W+, W_abs (3), Q (3 x NC)). */
#define OFF_Y 4
#define OFF_W (4 + 4 * NC)
#define OFF_Q (OFF_W + 3)
#define NY (OFF_Q + 3 * NC)
/* The impact's time to within this [s] (Newton's last step; the guard is smooth). */
#define TOL_T 1e-13

/* DOP853 must hold the whole augmented state. */
typedef char sens_fits_dop853[NY <= DOP853_NMAX ? 1 : -1];

typedef void (*sens_fn)(const double *x, double t, const double *p, double *out);

/* A drive: its closed loop (f, df/dx, df/dp) and its power (P, dP/dx, dP/dp), both
 * generated (derive/sensitivity.py, DRIVES). */
typedef struct { sens_fn flow, power; } drive_t;
static const drive_t drives[CRW_N_DRIVES] = {
    [CRW_DRIVE_TRACKING] = { crw_sens_tracking_flow, crw_sens_tracking_power },
};

typedef struct {
    const double *p;
    const drive_t *drive;
    double theta1_impact;       /* the guard's level, phi + alpha (Eq 21) */
} sens_ctx_t;

/* The works' integrands q = (P, max(P, 0), |P|) and their slopes s = dq/dP. */
static void integrands(double P, double *q, double *s)
{
    q[0] = P;
    q[1] = P > 0.0 ? P : 0.0;
    q[2] = fabs(P);
    s[0] = 1.0;
    s[1] = P > 0.0;
    s[2] = P > 0.0 ? 1.0 : P < 0.0 ? -1.0 : 0.0;
}

/* v = a^T Y[:, c] + b[c - 4] (b over the parameter columns only): the variation of a
 * scalar whose gradient in x is a and in p is b. */
static double along(const double *a, const double *b, const double *Y, int c)
{
    double s = c >= 4 ? b[c - 4] : 0.0;
    for (int i = 0; i < 4; i++) s += a[i] * Y[NC * i + c];
    return s;
}

static void rhs(double t, const double *y, double *dy, void *vctx)
{
    const sens_ctx_t *ctx = vctx;
    double F[4 + 16 + 4 * NS], Pw[1 + 4 + NS], q[3], s[3];
    ctx->drive->flow(y, t, ctx->p, F);
    ctx->drive->power(y, t, ctx->p, Pw);
    memcpy(dy, F, 4 * sizeof *dy);
    const double *Y = y + OFF_Y;
    for (int i = 0; i < 4; i++)             /* Y' = A Y + [0 | df/dp] */
        for (int c = 0; c < NC; c++)
            dy[OFF_Y + NC * i + c] = along(F + 4 + 4 * i, F + 20 + NS * i, Y, c);
    integrands(Pw[0], q, s);
    for (int k = 0; k < 3; k++) {
        dy[OFF_W + k] = q[k];
        for (int c = 0; c < NC; c++)
            dy[OFF_Q + NC * k + c] = s[k] * along(Pw + 1, Pw + 5, Y, c);
    }
}

static void guard_along(double t, void *vs, double *g, double *dg)
{
    dop853_t *s = vs;
    double y[DOP853_NMAX];
    dop853_dense(s, t, y);
    *g = y[0] - ((const sens_ctx_t *)s->ctx)->theta1_impact;
    *dg = y[2];
}

/* The state just after the impact at t_i from y just before it (dense output): x+ and
 * the new start of Y and Q in y, and this impact's row; the last impact leaves Y and Q
 * as the total derivatives of z_n and the works. */
static void impact(const sens_ctx_t *ctx, double t_i, double *y, int last, double *row)
{
    const double *p = ctx->p;
    double Fm[4 + 16 + 4 * NS], Fp[4 + 16 + 4 * NS], G[4 + 2 * NS], I[4 + 16 + 4 * NS];
    double Pm[1 + 4 + NS], Pp[1 + 4 + NS], qm[3], qp[3], s[3];
    double *x = y, *Y = y + OFF_Y, *Q = y + OFF_Q;
    double *dt = row + 9, *dxm = dt + NC, *dxp = dxm + 4 * NC;
    ctx->drive->flow(x, t_i, p, Fm);
    ctx->drive->power(x, t_i, p, Pm);
    crw_sens_guard(p, G);
    crw_sens_impact(x, p, I);
    const double rate = G[0] * Fm[0] + G[1] * Fm[1] + G[2] * Fm[2] + G[3] * Fm[3];
    for (int c = 0; c < NC; c++) {
        dt[c] = -along(G, G + 4, Y, c) / rate;
        for (int i = 0; i < 4; i++) dxm[NC * i + c] = Y[NC * i + c] + Fm[i] * dt[c];
    }
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < NC; c++)
            dxp[NC * i + c] = along(I + 4 + 4 * i, I + 20 + NS * i, dxm, c);
    row[0] = t_i;
    memcpy(row + 1, x, 4 * sizeof *x);
    memcpy(row + 5, I, 4 * sizeof *I);
    memcpy(x, I, 4 * sizeof *x);
    integrands(Pm[0], qm, s);
    ctx->drive->flow(x, t_i, p, Fp);
    ctx->drive->power(x, t_i, p, Pp);
    integrands(Pp[0], qp, s);
    for (int c = 0; c < NC; c++) {
        for (int k = 0; k < 3; k++) Q[NC * k + c] += (qm[k] - (last ? 0.0 : qp[k])) * dt[c];
        for (int i = 0; i < 4; i++)
            Y[NC * i + c] = dxp[NC * i + c] - (last ? 0.0 : Fp[i] * dt[c]);
    }
}

/* y at the start z0: x0, Y0 and the works' Q0 (see sensitivity.h). */
static void start(const sens_ctx_t *ctx, const double *z0, double *y)
{
    double posture[2], G[4 + 2 * NS], F[4 + 16 + 4 * NS], Pw[1 + 4 + NS], q[3], s[3];
    memset(y, 0, NY * sizeof *y);
    crw_impact_posture(ctx->p, posture);
    crw_sens_guard(ctx->p, G);
    y[0] = posture[1];
    memcpy(y + 1, z0, 3 * sizeof *y);
    ctx->drive->flow(y, z0[3], ctx->p, F);
    ctx->drive->power(y, z0[3], ctx->p, Pw);
    integrands(Pw[0], q, s);
    double *Y = y + OFF_Y;
    for (int i = 0; i < 3; i++) Y[NC * (i + 1) + i] = 1.0;
    for (int i = 0; i < 4; i++) Y[NC * i + 3] = -F[i];
    for (int j = 0; j < NS; j++) Y[4 + j] = G[4 + NS + j];
    for (int k = 0; k < 3; k++) y[OFF_Q + NC * k + 3] = -q[k];
}

/* z_n and the works with their derivatives from y after the last impact. */
static void finish(const double *y, const double *row, double *out)
{
    const double *dt = row + 9, *dxp = dt + 5 * NC;
    for (int i = 0; i < 3; i++) {
        out[i] = y[i + 1];
        memcpy(out + 4 + NC * i, dxp + NC * (i + 1), NC * sizeof *out);
    }
    out[3] = row[0];
    memcpy(out + 4 + 3 * NC, dt, NC * sizeof *out);
    memcpy(out + 4 + 4 * NC, y + OFF_W, (3 + 3 * NC) * sizeof *out);
}

int crw_sensitivity(const double *p, int drive, const double *z0, int n, double rtol,
                    double atol, double t_max_step, const double *t_samples, long n_samples,
                    double *samples, double *impacts, double *out, long *info)
{
    sens_ctx_t ctx = { .p = p, .drive = &drives[drive],
                       .theta1_impact = p[CRW_P_PHI] + p[CRW_P_ALPHA] };
    double y[NY], ys[DOP853_NMAX];
    /* the longest integrator step, a quarter forcing period, as crw_run takes it */
    const double h_max = p[CRW_P_F_C] > 0.0 ? 0.25 / p[CRW_P_F_C] : INFINITY;
    dop853_t s;
    long js = 0;
    int status = CRW_T_END;
    info[0] = 0;
    start(&ctx, z0, y);
    dop853_init(&s, NY, rhs, &ctx, z0[3], y, rtol, atol, 0.0);
    while (info[0] < n) {
        const double t_start = s.t;
        double t_i = NAN;
        while (isnan(t_i)) {
            const double g_old = s.y[0] - ctx.theta1_impact;
            const int rc = dop853_step(&s, rhs, &ctx, s.t + h_max);
            if (rc) { status = rc == 1 ? CRW_UNDERFLOW : CRW_NONFINITE; break; }
            const double g_new = s.y[0] - ctx.theta1_impact;
            if (g_new >= 0.0) t_i = root_newton(guard_along, &s, s.t_old, s.t, g_old, g_new, TOL_T);
            for (; js < n_samples && t_samples[js] <= (isnan(t_i) ? s.t : t_i); js++)
                if (t_samples[js] >= s.t_old) {
                    double *row = samples + CRW_SENS_NSAMPLE * js;
                    dop853_dense(&s, t_samples[js], ys);
                    memcpy(row, ys, CRW_SENS_NSAMPLE * sizeof *row);
                }
            if (isnan(t_i) && s.t - t_start > t_max_step) { status = CRW_STEP_TIME; break; }
        }
        if (status != CRW_T_END) break;
        double *row = impacts + CRW_SENS_NIMPACT * info[0];
        dop853_dense(&s, t_i, y);
        info[0]++;
        impact(&ctx, t_i, y, info[0] == n, row);
        if (info[0] == n) finish(y, row, out);
        else dop853_reset(&s, rhs, &ctx, t_i, y);
    }
    info[1] = s.nfev;
    return status;
}
