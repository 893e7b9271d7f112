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
/* y = (x (4), Y (4 x NC), W (1), Q = dW/d(z0, p) at fixed t (NC)). */
#define OFF_Y 4
#define OFF_W (4 + 4 * NC)
#define OFF_Q (OFF_W + 1)
#define NY (OFF_Q + NC)
/* The impact's time to within this [s] (Newton's last step; the guard is smooth), and a
 * zero of the power's. */
#define TOL_T 1e-13

/* DOP853 must hold the whole augmented state. */
typedef char sens_fits_dop853[NY <= DOP853_NMAX ? 1 : -1];

/* Offsets in a drive's flow output (4 x (1 + 5 + NS)): row i of df/dx, df_i/dt, row i
 * of df/dp; and in its power output (1 + 5 + NS): dP/dx, dP/dt, dP/dp. */
#define F_X(i) (4 + 5 * (i))
#define F_T(i) (8 + 5 * (i))
#define F_P(i) (24 + NS * (i))
#define NF (24 + 4 * NS)
#define P_X 1
#define P_T 5
#define P_P 6
#define NP (6 + NS)

typedef struct {
    const double *p;
    const crw_sens_drive_t *drive;   /* generated (derive/sensitivity.py, DRIVES) */
    double theta1_impact;       /* the guard's level, phi + alpha (Eq 21) */
    dop853_t *s;                /* for the zeros of P along the dense output */
    /* The drive's time is t - t_r: t_r the last impact (or the start) for a drive that
     * resets there, else 0; dt_r = dt_r/d(z0, p), zero unless it resets. */
    double t_r, dt_r[NC];
} sens_ctx_t;

static double drive_time(const sens_ctx_t *ctx, double t)
{
    return t - ctx->t_r;
}

/* A resetting drive's time starts again at t, which moves by dt (NC). */
static void reset_time(sens_ctx_t *ctx, double t, const double *dt)
{
    if (!ctx->drive->resets) return;
    ctx->t_r = t;
    memcpy(ctx->dt_r, dt, sizeof ctx->dt_r);
}

/* W+ and W_abs: between two zeros of P (or impacts) P keeps its sign sigma, so each
 * piece is sigma (J_b - J_a) of the smooth J = int P; its total derivative is
 * D_b - D_a with D = dJ/d(z0, p) as the boundary moves (Q at a zero of P; at an impact
 * Q(t_i-) + P- dt_i, the same from either side). */
typedef struct {
    double sigma, J_a, D_a[NC];
    double pos, abs, d_pos[NC], d_abs[NC];
} pieces_t;

static double power_at(const sens_ctx_t *ctx, const double *x, double t)
{
    double Pw[NP];
    ctx->drive->power(x, drive_time(ctx, t), ctx->p, Pw);
    return Pw[0];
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
    double F[NF], Pw[NP];
    const double tau = drive_time(ctx, t);
    ctx->drive->flow(y, tau, ctx->p, F);
    ctx->drive->power(y, tau, ctx->p, Pw);
    memcpy(dy, F, 4 * sizeof *dy);
    const double *Y = y + OFF_Y;
    for (int i = 0; i < 4; i++)             /* Y' = A Y - df/dt dt_r + [0 | df/dp] */
        for (int c = 0; c < NC; c++)
            dy[OFF_Y + NC * i + c] = along(F + F_X(i), F + F_P(i), Y, c)
                                     - F[F_T(i)] * ctx->dt_r[c];
    dy[OFF_W] = Pw[0];
    for (int c = 0; c < NC; c++)
        dy[OFF_Q + c] = along(Pw + P_X, Pw + P_P, Y, c) - Pw[P_T] * ctx->dt_r[c];
}

/* The piece up to a boundary where J = J_b and D = D_b; the next from there, of sign
 * sigma. */
static void close_piece(pieces_t *w, double J_b, const double *D_b, double sigma)
{
    const double c = w->sigma * (J_b - w->J_a);
    w->abs += c;
    if (w->sigma > 0.0) w->pos += c;
    for (int k = 0; k < NC; k++) {
        const double d = w->sigma * (D_b[k] - w->D_a[k]);
        w->d_abs[k] += d;
        if (w->sigma > 0.0) w->d_pos[k] += d;
    }
    w->J_a = J_b;
    memcpy(w->D_a, D_b, sizeof w->D_a);
    w->sigma = sigma;
}

static double power_along(double t, void *vctx)
{
    const sens_ctx_t *ctx = vctx;
    double y[DOP853_NMAX];
    dop853_dense(ctx->s, t, y);
    return power_at(ctx, y, t);
}

/* A zero of P in the last step up to t_b, where P = P_b: located, the piece closed there
 * (P changes sign at most once a step: the steps are far shorter than the forcing's
 * quarter period). */
static void split_at_zero(sens_ctx_t *ctx, pieces_t *w, double P_a, double t_b, double P_b)
{
    if (!(w->sigma * P_b < 0.0)) return;
    double y[DOP853_NMAX];
    const double t_z = root_brent(power_along, ctx, ctx->s->t_old, t_b, P_a, P_b, TOL_T);
    dop853_dense(ctx->s, t_z, y);
    close_piece(w, y[OFF_W], y + OFF_Q, -w->sigma);
}

static void guard_along(double t, void *vctx, double *g, double *dg)
{
    const sens_ctx_t *ctx = vctx;
    double y[DOP853_NMAX];
    dop853_dense(ctx->s, t, y);
    *g = y[0] - ctx->theta1_impact;
    *dg = y[2];
}

/* The state just after the impact at t_i from y just before it (dense output): x+ and
 * the new start of Y and Q in y, the pieces of W+ and W_abs, and this impact's row; a
 * resetting drive's time starts again at t_i. The last impact leaves Y and Q as the total
 * derivatives of z_n and W. Returns P+. */
static double impact(sens_ctx_t *ctx, double t_i, double *y, int last, pieces_t *w,
                     double *row)
{
    const double *p = ctx->p;
    double Fm[NF], Fp[NF], G[4 + 2 * NS], I[4 + 16 + 4 * NS];
    double *x = y, *Y = y + OFF_Y, *Q = y + OFF_Q;
    double *dt = row + 9, *dxm = dt + NC, *dxp = dxm + 4 * NC;
    ctx->drive->flow(x, drive_time(ctx, t_i), p, Fm);
    const double P_minus = power_at(ctx, x, t_i);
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
    reset_time(ctx, t_i, dt);
    const double P_plus = power_at(ctx, x, t_i);
    ctx->drive->flow(x, drive_time(ctx, t_i), p, Fp);
    for (int c = 0; c < NC; c++) Q[c] += P_minus * dt[c];      /* the end of int P moves */
    close_piece(w, y[OFF_W], Q, P_plus >= 0.0 ? 1.0 : -1.0);
    if (last) return P_plus;
    for (int c = 0; c < NC; c++) {
        Q[c] -= P_plus * dt[c];                 /* and the start of the next flow's */
        for (int i = 0; i < 4; i++) Y[NC * i + c] = dxp[NC * i + c] - Fp[i] * dt[c];
    }
    return P_plus;
}

/* y at the start z0: x0, Y0 and Q0 (see sensitivity.h), a resetting drive's time
 * started at t0 = z0[3]; returns P there. */
static double start(sens_ctx_t *ctx, const double *z0, double *y)
{
    double posture[2], G[4 + 2 * NS], F[NF], dt0[NC] = { 0.0 };
    memset(y, 0, NY * sizeof *y);
    crw_impact_posture(ctx->p, posture);
    crw_sens_guard(ctx->p, G);
    y[0] = posture[1];
    memcpy(y + 1, z0, 3 * sizeof *y);
    dt0[3] = 1.0;
    reset_time(ctx, z0[3], dt0);
    ctx->drive->flow(y, drive_time(ctx, z0[3]), ctx->p, F);
    const double P0 = power_at(ctx, y, z0[3]);
    double *Y = y + OFF_Y;
    for (int i = 0; i < 3; i++) Y[NC * (i + 1) + i] = 1.0;
    for (int i = 0; i < 4; i++) Y[NC * i + 3] = -F[i];
    for (int j = 0; j < NS; j++) Y[4 + j] = G[4 + NS + j];
    y[OFF_Q + 3] = -P0;
    return P0;
}

/* z_n and the works with their derivatives after the last impact. */
static void finish(const double *y, const pieces_t *w, const double *row, double *out)
{
    const double *dt = row + 9, *dxp = dt + 5 * NC;
    for (int i = 0; i < 3; i++) {
        out[i] = y[i + 1];
        memcpy(out + 4 + NC * i, dxp + NC * (i + 1), NC * sizeof *out);
    }
    out[3] = row[0];
    memcpy(out + 4 + 3 * NC, dt, NC * sizeof *out);
    double *works = out + 4 + 4 * NC, *dworks = works + 3;
    works[0] = y[OFF_W];
    works[1] = w->pos;
    works[2] = w->abs;
    memcpy(dworks, y + OFF_Q, NC * sizeof *out);
    memcpy(dworks + NC, w->d_pos, NC * sizeof *out);
    memcpy(dworks + 2 * NC, w->d_abs, NC * sizeof *out);
}

int crw_sensitivity(const double *p, int drive, const double *z0, int n, double rtol,
                    double atol, double t_max_step, const double *t_samples, long n_samples,
                    double *samples, double *impacts, double *out, long *info)
{
    dop853_t s;
    sens_ctx_t ctx = { .p = p, .drive = &crw_sens_drives[drive],
                       .theta1_impact = p[CRW_P_PHI] + p[CRW_P_ALPHA], .s = &s,
                       .t_r = 0.0, .dt_r = { 0.0 } };
    double y[NY], ys[DOP853_NMAX];
    /* the longest integrator step, a quarter forcing period, as crw_run takes it */
    const double h_max = p[CRW_P_F_C] > 0.0 ? 0.25 / p[CRW_P_F_C] : INFINITY;
    long js = 0;
    int status = CRW_T_END;
    pieces_t w;
    memset(&w, 0, sizeof w);
    info[0] = 0;
    double P = start(&ctx, z0, y);
    w.sigma = P >= 0.0 ? 1.0 : -1.0;
    dop853_init(&s, NY, rhs, &ctx, z0[3], y, rtol, atol, 0.0);
    while (info[0] < n) {
        const double t_start = s.t;
        double t_i = NAN;
        while (isnan(t_i)) {
            const double g_old = s.y[0] - ctx.theta1_impact;
            const int rc = dop853_step(&s, rhs, &ctx, s.t + h_max);
            if (rc) { status = rc == 1 ? CRW_UNDERFLOW : CRW_NONFINITE; break; }
            const double g_new = s.y[0] - ctx.theta1_impact;
            if (g_new >= 0.0) {
                t_i = root_newton(guard_along, &ctx, s.t_old, s.t, g_old, g_new, TOL_T);
                dop853_dense(&s, t_i, y);
            }
            const double t_b = isnan(t_i) ? s.t : t_i;
            const double P_b = power_at(&ctx, isnan(t_i) ? s.y : y, t_b);
            split_at_zero(&ctx, &w, P, t_b, P_b);
            P = P_b;
            for (; js < n_samples && t_samples[js] <= t_b; js++)
                if (t_samples[js] >= s.t_old) {
                    double *row = samples + CRW_SENS_NSAMPLE * js;
                    dop853_dense(&s, t_samples[js], ys);
                    memcpy(row, ys, CRW_SENS_NSAMPLE * sizeof *row);
                }
            if (isnan(t_i) && s.t - t_start > t_max_step) { status = CRW_STEP_TIME; break; }
        }
        if (status != CRW_T_END) break;
        double *row = impacts + CRW_SENS_NIMPACT * info[0];
        info[0]++;
        P = impact(&ctx, t_i, y, info[0] == n, &w, row);
        if (info[0] == n) finish(y, &w, row, out);
        else dop853_reset(&s, rhs, &ctx, t_i, y);
    }
    info[1] = s.nfev;
    return status;
}
