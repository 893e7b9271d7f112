/* The augmented plant of the sensitivity run; see augment.h. */
#include <math.h>
#include <string.h>
#include "augment.h"
#include "crw_model.h"

#define NC CRW_SENS_NC
#define NS CRW_NS

/* DOP853 must hold the whole augmented state. */
typedef char crw_aug_fits_dop853[CRW_AUG_NY <= DOP853_NMAX ? 1 : -1];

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

const crw_sens_field_t crw_sens_fields[CRW_SENS_N_FIELDS] = {
    { "sample", "x_samples", CRW_SENS_SAMPLE_X, { 4, 0 } },
    { "sample", "dx_samples", CRW_SENS_SAMPLE_DX, { 4, NC } },
    { "impact", "t_impact", CRW_SENS_IMPACT_T, { 0, 0 } },
    { "impact", "x_minus", CRW_SENS_IMPACT_X_MINUS, { 4, 0 } },
    { "impact", "x_plus", CRW_SENS_IMPACT_X_PLUS, { 4, 0 } },
    { "impact", "dt_impact", CRW_SENS_IMPACT_DT, { NC, 0 } },
    { "impact", "dx_minus", CRW_SENS_IMPACT_DX_MINUS, { 4, NC } },
    { "impact", "dx_plus", CRW_SENS_IMPACT_DX_PLUS, { 4, NC } },
    { "out", "z", CRW_SENS_OUT_Z, { 4, 0 } },
    { "out", "dz", CRW_SENS_OUT_DZ, { 4, NC } },
    { "out", "works", CRW_SENS_OUT_WORKS, { 3, 0 } },
    { "out", "dworks", CRW_SENS_OUT_DWORKS, { 3, NC } },
};

/* v = a^T Y[:, c] + b[c - 4] (b over the parameter columns only): the variation of a
 * scalar whose gradient in x is a and in p is b. */
static double along(const double *a, const double *b, const double *Y, int c)
{
    double s = c >= 4 ? b[c - 4] : 0.0;
    for (int i = 0; i < 4; i++) s += a[i] * Y[NC * i + c];
    return s;
}

/* The rate of the variation of a quantity whose rate has the gradient a in x, b in p and
 * the explicit time derivative rate_t: along(a, b, Y, k) - rate_t dt_r[k] for every column
 * k, written out over the columns so that the compiler can vectorise it. */
static void variation_rate(const double *a, const double *b, double rate_t, const double *Y,
                           const double *dt_r, double *out)
{
    for (int k = 0; k < 4; k++)
        out[k] = a[0] * Y[k] + a[1] * Y[NC + k] + a[2] * Y[2 * NC + k] + a[3] * Y[3 * NC + k]
                 - rate_t * dt_r[k];
    for (int k = 4; k < NC; k++)
        out[k] = b[k - 4] + a[0] * Y[k] + a[1] * Y[NC + k] + a[2] * Y[2 * NC + k]
                 + a[3] * Y[3 * NC + k] - rate_t * dt_r[k];
}

static double power_at(const crw_aug_t *a, const double *x, double tau, const double *p)
{
    double Pw[NP];
    a->drive->power(x, tau, p, Pw);
    return Pw[0];
}

void crw_aug_begin(crw_aug_t *a, const double *p, int mode, const double *z0, double *impacts,
                   double *x0)
{
    double posture[2], G[4 + 2 * NS], F[NF];
    memset(a, 0, sizeof *a);
    a->drive = &crw_sens_drives[mode];
    a->impacts = impacts;
    a->t_jump = NAN;
    double *y = a->y, *Y = y + CRW_AUG_Y;
    crw_impact_posture(p, posture);
    crw_sens_guard(p, G);
    y[0] = posture[1];
    memcpy(y + 1, z0, 3 * sizeof *y);
    if (a->drive->resets) a->dt_r[3] = 1.0;     /* the drive's time starts at t0 */
    const double tau = a->drive->resets ? 0.0 : z0[3];
    a->drive->flow(y, tau, p, F);
    for (int i = 0; i < 3; i++) Y[NC * (i + 1) + i] = 1.0;
    for (int i = 0; i < 4; i++) Y[NC * i + 3] = -F[i];
    for (int j = 0; j < NS; j++) Y[4 + j] = G[4 + NS + j];
    y[CRW_AUG_Q + 3] = -power_at(a, y, tau, p);
    memcpy(x0, y, 4 * sizeof *x0);
}

/* The drive's time at t on plant c: t - t_r for a drive that resets, else t. */
static double drive_time(const crw_aug_t *a, const plant_t *c, double t)
{
    return a->drive->resets ? t - c->t_r : t;
}

void crw_aug_flow(const crw_aug_t *a, const plant_t *c, double t, const double *y, double *dy)
{
    double F[NF], Pw[NP];
    const double tau = drive_time(a, c, t);
    a->drive->flow(y, tau, c->p, F);
    a->drive->power(y, tau, c->p, Pw);
    memcpy(dy, F, 4 * sizeof *dy);
    const double *Y = y + CRW_AUG_Y;
    for (int i = 0; i < 4; i++)             /* Y' = A Y - df/dt dt_r + [0 | df/dp] */
        variation_rate(F + F_X(i), F + F_P(i), F[F_T(i)], Y, a->dt_r, dy + CRW_AUG_Y + NC * i);
    dy[CRW_AUG_W] = Pw[0];
    variation_rate(Pw + P_X, Pw + P_P, Pw[P_T], Y, a->dt_r, dy + CRW_AUG_Q);
}

void crw_aug_jump(crw_aug_t *a, stepper_t *s, const plant_t *c, double t_i, const double *x)
{
    const double *p = c->p;
    double y[DOP853_NMAX], Fm[NF], Fp[NF], G[4 + 2 * NS], I[4 + 16 + 4 * NS];
    double *row = a->impacts + CRW_SENS_NIMPACT * a->n_impacts++;
    double *dt = row + CRW_SENS_IMPACT_DT, *dxm = row + CRW_SENS_IMPACT_DX_MINUS;
    double *dxp = row + CRW_SENS_IMPACT_DX_PLUS;
    crw_dop853_dense(&s->d, t_i, y);
    memcpy(y, x, 4 * sizeof *y);            /* on the guard exactly */
    const double *Y = y + CRW_AUG_Y;
    double *Q = y + CRW_AUG_Q;
    const double tau_minus = drive_time(a, c, t_i);
    a->drive->flow(x, tau_minus, p, Fm);
    const double P_minus = power_at(a, x, tau_minus, p);
    crw_sens_guard(p, G);
    crw_sens_impact(x, p, I);
    const double rate = G[0] * Fm[0] + G[1] * Fm[1] + G[2] * Fm[2] + G[3] * Fm[3];
    for (int k = 0; k < NC; k++) {
        dt[k] = -along(G, G + 4, Y, k) / rate;
        for (int i = 0; i < 4; i++) dxm[NC * i + k] = Y[NC * i + k] + Fm[i] * dt[k];
    }
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < NC; k++)
            dxp[NC * i + k] = along(I + 4 + 4 * i, I + 20 + NS * i, dxm, k);
    row[CRW_SENS_IMPACT_T] = t_i;
    memcpy(row + CRW_SENS_IMPACT_X_MINUS, x, 4 * sizeof *row);
    memcpy(row + CRW_SENS_IMPACT_X_PLUS, I, 4 * sizeof *row);
    for (int k = 0; k < NC; k++) Q[k] += P_minus * dt[k];      /* the end of int P moves */
    a->t_jump = t_i;
    a->J_jump = y[CRW_AUG_W];
    memcpy(a->D_jump, Q, sizeof a->D_jump);
    if (a->drive->resets) memcpy(a->dt_r, dt, sizeof a->dt_r);  /* restarted at t_i */
    const double tau_plus = a->drive->resets ? 0.0 : t_i;
    a->drive->flow(I, tau_plus, p, Fp);
    const double P_plus = power_at(a, I, tau_plus, p);
    double *yn = a->y, *Yn = yn + CRW_AUG_Y;
    memcpy(yn, I, 4 * sizeof *yn);
    yn[CRW_AUG_W] = y[CRW_AUG_W];
    for (int k = 0; k < NC; k++) {
        yn[CRW_AUG_Q + k] = Q[k] - P_plus * dt[k];      /* and the start of the next flow's */
        for (int i = 0; i < 4; i++) Yn[NC * i + k] = dxp[NC * i + k] - Fp[i] * dt[k];
    }
}

double crw_aug_piece(crw_aug_t *a, stepper_t *s, double t_b)
{
    double y[DOP853_NMAX];
    const double *J_b = y + CRW_AUG_W, *D_b = y + CRW_AUG_Q;
    if (t_b == a->t_jump) {
        J_b = &a->J_jump;
        D_b = a->D_jump;
    } else if (t_b == s->d.t) {
        J_b = s->d.y + CRW_AUG_W;
        D_b = s->d.y + CRW_AUG_Q;
    } else {
        crw_dop853_dense(&s->d, t_b, y);
    }
    const double W = *J_b - a->J_a;
    const double sign = W > 0.0 ? 1.0 : W < 0.0 ? -1.0 : 0.0;
    a->works[0] += W;
    a->works[1] += W > 0.0 ? W : 0.0;
    a->works[2] += fabs(W);
    for (int k = 0; k < NC; k++) {
        const double d = D_b[k] - a->D_a[k];
        a->dworks[0][k] += d;
        if (W > 0.0) a->dworks[1][k] += d;
        a->dworks[2][k] += sign * d;
    }
    a->J_a = *J_b;
    memcpy(a->D_a, D_b, sizeof a->D_a);
    return W;
}

void crw_aug_sample(stepper_t *s, double t, double *row)
{
    double y[DOP853_NMAX];
    crw_dop853_dense(&s->d, t, y);
    memcpy(row, y, CRW_SENS_NSAMPLE * sizeof *row);
}

void crw_aug_finish(const crw_aug_t *a, double *out)
{
    const double *row = a->impacts + CRW_SENS_NIMPACT * (a->n_impacts - 1);
    const double *dt = row + CRW_SENS_IMPACT_DT, *dxp = row + CRW_SENS_IMPACT_DX_PLUS;
    double *z = out + CRW_SENS_OUT_Z, *dz = out + CRW_SENS_OUT_DZ;
    for (int i = 0; i < 3; i++) {
        z[i] = row[CRW_SENS_IMPACT_X_PLUS + i + 1];
        memcpy(dz + NC * i, dxp + NC * (i + 1), NC * sizeof *out);
    }
    z[3] = row[CRW_SENS_IMPACT_T];
    memcpy(dz + 3 * NC, dt, NC * sizeof *out);
    memcpy(out + CRW_SENS_OUT_WORKS, a->works, sizeof a->works);
    memcpy(out + CRW_SENS_OUT_DWORKS, a->dworks, sizeof a->dworks);
}
