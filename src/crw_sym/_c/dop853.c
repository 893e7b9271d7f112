/* Dormand-Prince 8(5,3) integrator; see dop853.h.
 * Hairer, Norsett & Wanner, Solving ODEs I, Sec. II.10; scipy.integrate DOP853. */
#include "dop853.h"
#include "root.h"

#include <float.h>
#include <math.h>

/* Step-size controller constants of scipy's RungeKutta (rk.py). */
#define SAFETY 0.9
#define MIN_FACTOR 0.2
#define MAX_FACTOR 10.0
#define ERROR_EXPONENT (-1.0 / 8.0) /* -1/(error estimator order 7 + 1) */

#define N_STAGES 12   /* stage 12 is f at the step end, A[12] the 8th-order weights B */
#define N_EXTENDED 16 /* stages 13..15 only serve the dense output */

/* Tableau from scipy/integrate/_ivp/dop853_coefficients.py, 17 significant
 * digits (round-trips exactly). A[i] holds row i of the strictly lower
 * triangle; E3 and E5 weight stages 0..12 for the error estimate; D gives
 * the dense output coefficients 4..7. */
static const double C[16] = {
    0, 0.05260015195876773, 0.078900227938151601, 0.1183503419072274, 0.28164965809277259,
    0.33333333333333331, 0.25, 0.30769230769230771, 0.6512820512820513, 0.59999999999999998,
    0.8571428571428571, 1, 1, 0.10000000000000001, 0.20000000000000001, 0.77777777777777779
};
static const double A[16][15] = {
    {0},
    {0.05260015195876773},
    {0.0197250569845379, 0.059175170953613701},
    {0.029587585476806851, 0, 0.088762756430420545},
    {0.24136513415926669, 0, -0.88454947932828609, 0.92483400326179199},
    {0.037037037037037035, 0, 0, 0.17082860872947386, 0.12546768756682242},
    {0.037109375, 0, 0, 0.17025221101954405, 0.060216538980455959, -0.017578125},
    {0.037092000118504789, 0, 0, 0.17038392571223998, 0.10726203044637328,
     -0.015319437748624402, 0.0082737891638140233},
    {0.62411095871607569, 0, 0, -3.3608926294469414, -0.86821934684172597,
     27.59209969944671, 20.154067550477894, -43.489884181069961},
    {0.47766253643826434, 0, 0, -2.4881146199716677, -0.59029082683684297,
     21.230051448181193, 15.279233632882423, -33.288210968984863, -0.020331201708508627},
    {-0.9371424300859873, 0, 0, 5.1863724288440638, 1.0914373489967295, -8.1497870107469268,
     -18.520065659996959, 22.739487099350505, 2.4936055526796523, -3.0467644718982196},
    {2.273310147516538, 0, 0, -10.534495466737249, -2.0008720582248625, -17.958931863118799,
     27.94888452941996, -2.8589982771350235, -8.8728569335306293, 12.360567175794303,
     0.64339274601576357},
    {0.054293734116568765, 0, 0, 0, 0, 4.4503128927524092, 1.8915178993145003,
     -5.8012039600105849, 0.3111643669578199, -0.15216094966251609, 0.20136540080403034,
     0.044710615727772587},
    {0.056167502283047954, 0, 0, 0, 0, 0, 0.25350021021662483, -0.2462390374708025,
     -0.12419142326381637, 0.15329179827876568, 0.0082010522956346907,
     0.0075678976605456994, -0.0082979999999999998},
    {0.031834648163502142, 0, 0, 0, 0, 0.028300909672366776, 0.053541988307438566,
     -0.054923748571390991, 0, 0, -0.00010834732869724932, 0.00038257109083565839,
     -0.00034046500868740456, 0.1413124436746325},
    {-0.42889630158379194, 0, 0, 0, 0, -4.697621415361164, 7.6834211960625991,
     4.0689898183971103, 0.35672718745528109, 0, 0, 0, -0.0013990241651590145,
     2.9475147891527724, -9.1509584721798696},
};
static const double E3[13] = {
    -0.18980075407240762, 0, 0, 0, 0, 4.4503128927524092, 1.8915178993145003,
    -5.8012039600105849, -0.42268232132379191, -0.15216094966251609, 0.20136540080403034,
    0.022651792198360821, 0
};
static const double E5[13] = {
    0.01312004499419488, 0, 0, 0, 0, -1.2251564463762044, -0.4957589496572502,
    1.6643771824549864, -0.35032884874997366, 0.33417911871301748, 0.08192320648511571,
    -0.022355307863886294, 0
};
static const double D[4][16] = {
    {-8.4289382761090135, 0, 0, 0, 0, 0.56671495351937773, -3.0689499459498917,
     2.3846676565120699, 2.1170345824450281, -0.87139158377797299, 2.2404374302607883,
     0.63157877876946877, -0.088990336451333307, 18.148505520854727, -9.194632392478356,
     -4.4360363875948936},
    {10.427508642579134, 0, 0, 0, 0, 242.28349177525817, 165.20045171727028,
     -374.5467547226902, -22.113666853125306, 7.7334326684722638, -30.674084731089398,
     -9.3321305264302286, 15.697238121770845, -31.139403219565178, -9.3529243588444793,
     35.816841486394082},
    {19.985053242002433, 0, 0, 0, 0, -387.03730874935178, -189.17813819516758,
     527.80815920542364, -11.573902539959629, 6.8812326946963003, -1.0006050966910838,
     0.77771377980534429, -2.7782057523535082, -60.196695231264123, 84.320405506677162,
     11.992291136182789},
    {-25.69393346270375, 0, 0, 0, 0, -154.18974869023643, -231.5293791760455,
     357.63911791061412, 93.405324183624316, -37.458323136451632, 104.0996495089623,
     29.840293426660502, -43.533456590011141, 96.324553959188279, -39.177261675615441,
     -149.72683625798564},
};

static int all_finite(int n, const double *v)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* RMS norm of v/scale, as scipy's common.norm. */
static double rms_norm(int n, const double *v, const double *scale)
{
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
        sum += (v[i] / scale[i]) * (v[i] / scale[i]);
    return sqrt(sum) / sqrt((double)n);
}

/* scipy's select_initial_step (Hairer et al. Sec. II.4) for an unbounded
 * interval and max_step; costs one evaluation of f. */
static double initial_step(dop853_t *s, dop853_rhs f, void *ctx)
{
    const int n = s->n;
    /* zero-initialised only because gcc cannot see that n >= 1 */
    double scale[DOP853_NMAX], y_trial[DOP853_NMAX] = {0.0}, f1[DOP853_NMAX];

    for (int i = 0; i < n; ++i)
        scale[i] = s->atol + fabs(s->y[i]) * s->rtol;
    const double d0 = rms_norm(n, s->y, scale);
    const double d1 = rms_norm(n, s->f, scale);
    const double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;

    for (int i = 0; i < n; ++i)
        y_trial[i] = s->y[i] + h0 * s->f[i];
    f(s->t + h0, y_trial, f1, ctx);
    s->nfev++;
    for (int i = 0; i < n; ++i)
        f1[i] -= s->f[i];
    const double d2 = rms_norm(n, f1, scale) / h0;

    const double h1 = (d1 <= 1e-15 && d2 <= 1e-15)
                          ? fmax(1e-6, h0 * 1e-3)
                          : pow(0.01 / fmax(d1, d2), 1.0 / 8.0);
    return fmin(100.0 * h0, h1);
}

/* Stage st: k[st] = f(t + C[st] h, y + h sum_j A[st][j] k[j]), argument left in ytmp. */
static void stage(dop853_t *s, dop853_rhs f, void *ctx, int st, double t, double h,
                  const double *y, double *ytmp)
{
    for (int i = 0; i < s->n; ++i) {
        double dy = 0.0;
        for (int j = 0; j < st; ++j)
            dy += A[st][j] * s->k[j][i];
        ytmp[i] = y[i] + dy * h;
    }
    f(t + C[st] * h, ytmp, s->k[st], ctx);
    s->nfev++;
}

/* scipy's DOP853._estimate_error_norm: the 5th-order estimate, damped by the
 * 3rd-order one where that is much smaller (Hairer et al. Sec. II.10). */
static double error_norm(const dop853_t *s, double h)
{
    double e5sq = 0.0, e3sq = 0.0;
    for (int i = 0; i < s->n; ++i) {
        const double scale = s->atol + s->rtol * fmax(fabs(s->y[i]), fabs(s->y_new[i]));
        double e5 = 0.0, e3 = 0.0;
        for (int j = 0; j <= N_STAGES; ++j) {
            e5 += E5[j] * s->k[j][i];
            e3 += E3[j] * s->k[j][i];
        }
        e5sq += (e5 / scale) * (e5 / scale);
        e3sq += (e3 / scale) * (e3 / scale);
    }
    if (e5sq == 0.0 && e3sq == 0.0)
        return 0.0;
    return h * e5sq / sqrt((e5sq + 0.01 * e3sq) * s->n);
}

void crw_dop853_init(dop853_t *s, int n, dop853_rhs f, void *ctx, double t0,
                 const double *y0, double rtol, double atol, double h0)
{
    s->n = n;
    s->rtol = rtol;
    s->atol = atol;
    s->t = s->t_old = t0;
    s->h_done = 0.0; /* no dense output before the first step; rcont zeroed to be defined */
    s->dense_ready = 1;
    s->rhs = f;
    s->ctx = ctx;
    s->nfev = s->naccept = s->nreject = 0;
    for (int i = 0; i < n; ++i) {
        s->y[i] = y0[i];
        for (int r = 0; r < 8; ++r)
            s->rcont[r][i] = 0.0;
    }
    f(t0, s->y, s->f, ctx);
    s->nfev++;
    s->h = h0 > 0.0 ? h0 : initial_step(s, f, ctx);
}

int crw_dop853_step(dop853_t *s, dop853_rhs f, void *ctx, double t_max)
{
    const int n = s->n;
    const double t = s->t;
    /* scipy's smallest step: 10 units in the last place of t. */
    const double min_step = 10.0 * (nextafter(t, INFINITY) - t);
    double h_abs = s->h < min_step ? min_step : s->h;
    double t_new, h, ytmp[DOP853_NMAX];
    int rejected = 0;

    if (!(t_max > t))
        return 1;
    for (int i = 0; i < n; ++i)
        s->k[0][i] = s->f[i];

    for (;;) {
        if (h_abs < min_step)
            return 1;
        t_new = t + h_abs;
        if (t_new > t_max)
            t_new = t_max;
        h = t_new - t;
        h_abs = h;

        for (int st = 1; st <= N_STAGES; ++st) {
            stage(s, f, ctx, st, t, h, s->y, st == N_STAGES ? s->y_new : ytmp);
            if (!all_finite(n, s->k[st]))
                return 2;
        }
        if (!all_finite(n, s->y_new))
            return 2;

        /* A non-finite err (overflow of finite stages) falls through to a
         * rejection: fmax ignores the NaN and shrinks by MIN_FACTOR. */
        const double err = error_norm(s, h);
        if (err < 1.0) {
            double factor = err == 0.0 ? MAX_FACTOR
                                       : fmin(MAX_FACTOR, SAFETY * pow(err, ERROR_EXPONENT));
            if (rejected) /* do not grow right after a rejection */
                factor = fmin(1.0, factor);
            h_abs *= factor;
            break;
        }
        h_abs *= fmax(MIN_FACTOR, SAFETY * pow(err, ERROR_EXPONENT));
        rejected = 1;
        s->nreject++;
    }

    for (int i = 0; i < n; ++i) {
        const double dy = s->y_new[i] - s->y[i];
        s->rcont[0][i] = s->y[i];
        s->rcont[1][i] = dy;
        s->rcont[2][i] = h * s->k[0][i] - dy;
        s->rcont[3][i] = 2.0 * dy - h * (s->k[N_STAGES][i] + s->k[0][i]);
        s->y[i] = s->y_new[i];
        s->f[i] = s->k[N_STAGES][i];
    }
    s->dense_ready = 0;
    s->rhs = f;
    s->ctx = ctx;
    s->t_old = t;
    s->h_done = h;
    s->t = t_new;
    s->h = h_abs;
    s->naccept++;
    return 0;
}

/* The 3 extra stages of the 7th-order interpolant and rcont[4..7], from the
 * stages the step left in k[] and its initial state rcont[0]. */
static void dense_prepare(dop853_t *s)
{
    const int n = s->n;
    double ytmp[DOP853_NMAX];
    int finite = 1;
    for (int st = N_STAGES + 1; st < N_EXTENDED && finite; ++st) {
        stage(s, s->rhs, s->ctx, st, s->t_old, s->h_done, s->rcont[0], ytmp);
        finite = all_finite(n, s->k[st]);
    }
    for (int i = 0; i < n; ++i)
        for (int r = 0; r < 4; ++r) {
            double sum = 0.0;
            for (int j = 0; j < N_EXTENDED; ++j)
                sum += D[r][j] * s->k[j][i];
            s->rcont[4 + r][i] = finite ? s->h_done * sum : NAN;
        }
    s->dense_ready = 1;
}

void crw_dop853_dense(dop853_t *s, double tt, double *y_out)
{
    crw_dop853_dense_first(s, tt, s->n, y_out);
}

void crw_dop853_dense_first(dop853_t *s, double tt, int m, double *y_out)
{
    if (!s->dense_ready)
        dense_prepare(s);
    const double x = (tt - s->t_old) / s->h_done, x1 = 1.0 - x;
    const double (*r)[DOP853_NMAX] = (const double (*)[DOP853_NMAX])s->rcont;
    /* Nested form of scipy's Dop853DenseOutput (Hairer's CONTD8). */
    for (int i = 0; i < m; ++i)
        y_out[i] = r[0][i] + x * (r[1][i] + x1 * (r[2][i] + x * (r[3][i] + x1 * (r[4][i]
                   + x * (r[5][i] + x1 * (r[6][i] + x * r[7][i]))))));
}

void crw_dop853_reset(dop853_t *s, dop853_rhs f, void *ctx, double t, const double *y)
{
    s->t = t;
    for (int i = 0; i < s->n; ++i)
        s->y[i] = y[i];
    f(t, s->y, s->f, ctx);
    s->nfev++;
    if (!(s->h > 0.0))
        s->h = initial_step(s, f, ctx);
}

typedef struct { dop853_t *s; dop853_event g; void *ctx; } along_t;

/* The event along the dense output. */
static double along(double t, void *c)
{
    along_t *a = (along_t *)c;
    double y[DOP853_NMAX];
    crw_dop853_dense(a->s, t, y);
    return a->g(t, y, a->ctx);
}

double crw_dop853_root(dop853_t *s, dop853_event g, void *ctx, double ta, double tb, double tol_t)
{
    along_t a = { s, g, ctx };
    return crw_root_brent(along, &a, ta, tb, along(ta, &a), along(tb, &a), tol_t);
}
