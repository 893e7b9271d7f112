/* Workload W without Python: the kernel's C sources linked into a small driver, for
 * the profile of benchmarks/profile_w.py (`make bench`).
 *
 *   profile_w REPEATS T_END TOL p[0] .. p[10] x0[0] .. x0[3]
 *
 * runs crw_run on the fast path REPEATS times and prints "key value" lines: the
 * median CPU time of a run ("wall", as the package's callers see it, less the waits
 * that other load causes), and the run's counts (impacts, Taylor steps).
 * Built with -DPROFILE_EVENTS and linked with --wrap=crw_taylor_step, --wrap=crw_root_newton,
 * --wrap=crw_root_brent and --wrap=crw_lambda2_zero_dynamics (cross-file calls, so the
 * kernel's own code is compiled exactly as in the package), it also times the series
 * steps and each event location by event index (on the time-stamp counter), and
 * counts the evaluations of lambda2 inside and outside the root finders, and the root
 * finders' evaluations.
 * The event is the first member of the context events.c hands its root finders (along_t:
 * a pointer to its row of crw_events); profile_w.py reads the events' names from the
 * enum of events.h. A root finding of another context (DOP853's) counts as row N_EV. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "crw_model.h"
#include "events.h"
#include "hybrid.h"
#include "mode.h"
#include "taylor.h"

#define MAX_REPEATS 4096
#define MAX_EVENTS 16
#define MAX_RECORDS 100000

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The process's CPU time: a run's time without the waits other load causes. */
static double cpu_now(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

static int by_value(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, n, sizeof *v, by_value);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#ifdef PROFILE_EVENTS
static double now(void) { return clock_s(CLOCK_MONOTONIC); }

/* The instrument: the time-stamp counter where there is one (a read costs a few ns,
 * against a clock read's 50-150 ns on a virtual machine), in ticks; else the clock. */
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
static double tick(void) { return (double)__rdtsc(); }
#else
static double tick(void) { return now(); }
#endif

/* Seconds per tick, against the monotonic clock over 20 ms. */
static double tick_seconds(void)
{
    const double t0 = now(), c0 = tick();
    while (now() - t0 < 0.02) continue;
    return (now() - t0) / (tick() - c0);
}

/* Per run: ticks in series steps and in the location of each event; counts. */
static double t_series, t_locate[MAX_EVENTS];
static long n_series, n_capped, n_locate[MAX_EVENTS], n_eval[MAX_EVENTS], n_l2_in, n_l2_out;
static int in_locate;

static int event_index(const void *ctx)
{
    const event_t *e = *(const event_t *const *)ctx;   /* along_t begins with the row */
    return e >= crw_events && e < crw_events + N_EV ? (int)(e - crw_events) : N_EV;
}

int __real_crw_taylor_step(taylor_t *s, taylor_series f, void *ctx, double t_max);
int __wrap_crw_taylor_step(taylor_t *s, taylor_series f, void *ctx, double t_max)
{
    const double t0 = tick();
    const int rc = __real_crw_taylor_step(s, f, ctx, t_max);
    t_series += tick() - t0;
    n_series++;
    if (rc == 0 && t_max - s->t <= 1e-12 * fabs(t_max)) n_capped++;   /* cut at the cap */
    return rc;
}

void __real_crw_lambda2_zero_dynamics(const double *x, const double *Ld, const double *p,
                                      double *out);
void __wrap_crw_lambda2_zero_dynamics(const double *x, const double *Ld, const double *p,
                                      double *out)
{
    if (in_locate) n_l2_in++; else n_l2_out++;
    __real_crw_lambda2_zero_dynamics(x, Ld, p, out);
}

typedef struct { void *ctx; int k; void (*fdf)(double, void *, double *, double *);
                 double (*f)(double, void *); } counted_t;

static void counted_fdf(double t, void *vc, double *f, double *df)
{
    counted_t *c = vc;
    n_eval[c->k]++;
    c->fdf(t, c->ctx, f, df);
}

static double counted_f(double t, void *vc)
{
    counted_t *c = vc;
    n_eval[c->k]++;
    return c->f(t, c->ctx);
}

static double locate_start(void)
{
    in_locate = 1;
    return tick();
}

/* The location of event k that began at tick t0 is done: account for it, pass on its
 * result r. */
static double locate_end(int k, double t0, double r)
{
    t_locate[k] += tick() - t0;
    n_locate[k]++;
    in_locate = 0;
    return r;
}

double __real_crw_root_newton(void (*fdf)(double, void *, double *, double *), void *ctx,
                          double ta, double tb, double fa, double fb, double tol_t);
double __wrap_crw_root_newton(void (*fdf)(double, void *, double *, double *), void *ctx,
                          double ta, double tb, double fa, double fb, double tol_t)
{
    counted_t c = { ctx, event_index(ctx), fdf, NULL };
    const double t0 = locate_start();
    return locate_end(c.k, t0, __real_crw_root_newton(counted_fdf, &c, ta, tb, fa, fb, tol_t));
}

double __real_crw_root_brent(double (*f)(double, void *), void *ctx, double ta, double tb,
                         double fa, double fb, double tol_t);
double __wrap_crw_root_brent(double (*f)(double, void *), void *ctx, double ta, double tb,
                         double fa, double fb, double tol_t)
{
    counted_t c = { ctx, event_index(ctx), NULL, f };
    const double t0 = locate_start();
    return locate_end(c.k, t0, __real_crw_root_brent(counted_f, &c, ta, tb, fa, fb, tol_t));
}

static void clear_counts(void)
{
    t_series = 0.0;
    n_series = n_capped = n_l2_in = n_l2_out = 0;
    for (int k = 0; k < MAX_EVENTS; k++) t_locate[k] = 0.0, n_locate[k] = n_eval[k] = 0;
}

/* The instrument's own share of a timed interval: the median of two reads in a row. */
static double tick_overhead(void)
{
    static double d[1001];
    for (int i = 0; i < 1001; i++) {
        const double a = tick();
        d[i] = tick() - a;
    }
    return median(d, 1001);
}

/* Seconds per lambda2 evaluation (generated compact form) at the start of W: the
 * least disturbed of 10 loops. */
static double lambda2_cost(const double *p, const double *x0)
{
    const int n = 20000;
    double Ld[3], out[2], sum = 0.0, best = INFINITY;
    crw_desired(0.0123, p, Ld);
    for (int loop = 0; loop < 10; loop++) {
        const double t0 = now();
        for (int i = 0; i < n; i++) {
            __real_crw_lambda2_zero_dynamics(x0, Ld, p, out);
            sum += out[0];
        }
        const double dt = (now() - t0) / n;
        if (dt < best) best = dt;
    }
    return sum != sum ? -1.0 : best;        /* the sum keeps the calls */
}
#endif

int main(int argc, char **argv)
{
    if (argc != 4 + CRW_NP + CRW_NX) {
        fprintf(stderr, "usage: %s REPEATS T_END TOL p[%d] x0[%d]\n", argv[0], CRW_NP, CRW_NX);
        return 1;
    }
    const int repeats = atoi(argv[1]);
    const double t_end = atof(argv[2]), tol = atof(argv[3]);
    double p[CRW_NP], x0[CRW_NX];
    for (int i = 0; i < CRW_NP; i++) p[i] = atof(argv[4 + i]);
    for (int i = 0; i < CRW_NX; i++) x0[i] = atof(argv[4 + CRW_NP + i]);
    if (repeats < 1 || repeats > MAX_REPEATS) { fprintf(stderr, "REPEATS?\n"); return 1; }
    const crw_options_t o = { .mode = CRW_MODE_TRACKING_EXACT, .t0 = 0.0, .t_end = t_end,
                              .t_record = 0.0, .rtol = tol, .atol = tol,
                              .max_steps = MAX_RECORDS, .t_max_step = INFINITY,
                              .t_samples = NULL, .n_samples = 0 };
    static crw_step_t steps[MAX_RECORDS];
    static double wall[MAX_REPEATS];
    crw_run_t run;
#ifdef PROFILE_EVENTS
    static double series[MAX_REPEATS], locate[MAX_EVENTS][MAX_REPEATS];
#endif
    for (int r = 0; r < repeats; r++) {
#ifdef PROFILE_EVENTS
        clear_counts();
#endif
        const double t0 = cpu_now();
        crw_run(p, x0, &o, steps, NULL, NULL, &run);
        wall[r] = cpu_now() - t0;
#ifdef PROFILE_EVENTS
        series[r] = t_series;
        for (int k = 0; k < MAX_EVENTS; k++) locate[k][r] = t_locate[k];
#endif
    }
    printf("status %d\nimpacts %ld\ntaylor_steps %ld\nlast_impact %.17g\n", run.status,
           run.n_steps, run.naccept, run.n_steps ? run.last.t_impact : 0.0);
    printf("wall %.9g\n", median(wall, repeats));
#ifdef PROFILE_EVENTS
    /* Seconds, less the instrument's share of each timed call. */
    const double sec = tick_seconds(), over = tick_overhead();
    printf("tick_overhead %.9g\nlambda2_cost %.9g\n", over * sec, lambda2_cost(p, x0));
    printf("series %.9g %ld %ld\nlambda2_evals %ld %ld\n",
           (median(series, repeats) - n_series * over) * sec, n_series, n_capped, n_l2_in,
           n_l2_out);
    for (int k = 0; k < MAX_EVENTS; k++)
        if (n_locate[k])
            printf("locate %d %.9g %ld %ld\n", k,
                   (median(locate[k], repeats) - n_locate[k] * over) * sec, n_locate[k],
                   n_eval[k]);
#endif
    return 0;
}
