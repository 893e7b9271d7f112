/* At most one zero of a polynomial on [0, h]; see bernstein.h. */
/* GCC's vectoriser turns these short loops of dependent sums into shuffles and spills through
 * the stack, whose loads wait on the stores before them: W ran 5% slower with it here
 * (benchmarks/profile_w.c). The rest of the kernel keeps it. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-tree-vectorize")
#endif
#include <math.h>
#include "bernstein.h"
#include "crw_model.h"

/* The degree the first, cheap test truncates to. */
#define LOW_DEGREE 8

/* The Bernstein coefficients b[0..m] on [0, h] of the first m + 1 terms, from those terms
 * at tau = h, t_k = a_k h^k: with c_k = t_k / C(m, k), b_i = sum_{k<=i} C(i, k) c_k, the
 * binomial transform of c (m (m + 1) / 2 additions in Pascal's triangle). */
static inline void bernstein(const double *t, int m, double *b)
{
    double inverse = 1.0;                        /* 1 / C(m, k) */
    for (int k = 0; k <= m; k++) {
        b[k] = t[k] * inverse;
        if (k < m) inverse *= (k + 1) * crw_taylor_recip[m - k];
    }
    /* Each row from the last, left to right, the left neighbour's old value carried along:
     * the same additions as b[i] += b[i - 1] from the right, whose vectorised loads would
     * wait on the stores just before them. */
    for (int j = 1; j <= m; j++) {
        double left = b[j - 1];
        for (int i = j; i <= m; i++) {
            const double here = b[i];
            b[i] = here + left;
            left = here;
        }
    }
}

/* h^k for k = 0..n: the even and the odd powers in two chains (by h^2), so that neither
 * is longer than n / 2. */
static inline void powers(double h, int n, double *hk)
{
    const double h2 = h * h;
    double even = 1.0, odd = h;
    hk[0] = 1.0;
    hk[1] = h;
    int k = 2;
    for (; k + 1 <= n; k += 2) {
        even *= h2;
        odd *= h2;
        hk[k] = even;
        hk[k + 1] = odd;
    }
    if (k == n) hk[k] = even * h2;
}

/* The terms t_k = a_k h^k, k <= m, into t, and the bounds on the others, low = sum over
 * k = 1..m of |t_k| and high = sum over k > m, each sum in two chains. */
static inline void terms(const double *a, int n, double h, int m, double *t, double *low,
                         double *high)
{
    double hk[41], lo0 = 0.0, lo1 = 0.0, hi0 = 0.0, hi1 = 0.0;
    powers(h, n, hk);
    t[0] = a[0];
    int k = 1;
    for (; k + 1 <= m; k += 2) {
        t[k] = a[k] * hk[k];
        t[k + 1] = a[k + 1] * hk[k + 1];
        lo0 += fabs(t[k]);
        lo1 += fabs(t[k + 1]);
    }
    for (; k <= m; k++) {
        t[k] = a[k] * hk[k];
        lo0 += fabs(t[k]);
    }
    for (; k + 1 <= n; k += 2) {
        hi0 += fabs(a[k]) * hk[k];
        hi1 += fabs(a[k + 1]) * hk[k + 1];
    }
    for (; k <= n; k++) hi0 += fabs(a[k]) * hk[k];
    *low = lo0 + lo1;
    *high = hi0 + hi1;
}

/* p keeps its sign on [0, h] if its constant term clears the bound on all the others, or if
 * the Bernstein coefficients of its first m + 1 terms (their range's hull) all lie beyond
 * the bound on the rest (a sufficient condition only). */
static inline int sign_kept(const double *a, int n, double h, int m)
{
    double t[41], b[41], low, high;
    terms(a, n, h, m, t, &low, &high);
    if (fabs(t[0]) > low + high) return 1;
    bernstein(t, m, b);
    int above = 1, below = 1;
    for (int i = 0; i <= m; i++) {
        above = above && b[i] > high;
        below = below && b[i] < -high;
    }
    return above || below;
}

int crw_poly_no_zero(const double *a, int n, double h)
{
    /* LOW_DEGREE written as the constant it is, so that the common test's loops unroll */
    return n < LOW_DEGREE ? sign_kept(a, n, h, n) : sign_kept(a, n, h, LOW_DEGREE);
}

/* Sign variations of the Bernstein coefficients on [0, h]. */
static int variations(const double *a, int n, double h)
{
    double hk[41], t[41], b[41];
    powers(h, n, hk);
    for (int k = 0; k <= n; k++) t[k] = a[k] * hk[k];
    bernstein(t, n, b);
    int count = 0, sign = 0;
    for (int i = 0; i <= n; i++) {
        const int s = (b[i] > 0.0) - (b[i] < 0.0);
        if (s != 0 && sign != 0 && s != sign) count++;
        if (s != 0) sign = s;
    }
    return count;
}

int crw_poly_at_most_one_zero(const double *a, int n, double h)
{
    double d[40];
    if (n < 2 || crw_poly_no_zero(a, n, h)) return 1;
    for (int k = 0; k < n; k++) d[k] = (k + 1) * a[k + 1];
    return crw_poly_no_zero(d, n - 1, h) || variations(a, n, h) <= 1;
}
