/* At most one zero of a polynomial on [0, h]; see bernstein.h. */
#include <math.h>
#include "bernstein.h"
#include "crw_model.h"

/* The degree the first, cheap test truncates to. */
#define LOW_DEGREE 8

/* The Bernstein coefficients b[0..m] on [0, h] of the first m + 1 terms: with
 * c_k = a_k h^k / C(m, k), b_i = sum_{k<=i} C(i, k) c_k, the binomial transform of c
 * (m (m + 1) / 2 additions in Pascal's triangle). */
static inline void bernstein(const double *a, int m, double h, double *b)
{
    double hk = 1.0, inverse = 1.0;              /* h^k, 1 / C(m, k) */
    for (int k = 0; k <= m; k++) {
        b[k] = a[k] * hk * inverse;
        hk *= h;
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

/* p keeps its sign on [0, h] if the Bernstein coefficients of its first m + 1 terms
 * (their range's hull) all lie beyond the bound sum_{k>m} |a_k| h^k of the rest (a
 * sufficient condition only). */
static inline int sign_kept(const double *a, int n, double h, int m)
{
    double b[41], rest = 0.0, hk = h;
    for (int k = 1; k <= m; k++) hk *= h;
    for (int k = m + 1; k <= n; k++, hk *= h) rest += fabs(a[k]) * hk;
    bernstein(a, m, h, b);
    int above = 1, below = 1;
    for (int i = 0; i <= m; i++) {
        above = above && b[i] > rest;
        below = below && b[i] < -rest;
    }
    return above || below;
}

int crw_poly_no_zero(const double *a, int n, double h)
{
    if (sign_kept(a, n, h, 0)) return 1;
    /* LOW_DEGREE written as the constant it is, so that the common test's loops unroll */
    return n < LOW_DEGREE ? sign_kept(a, n, h, n) : sign_kept(a, n, h, LOW_DEGREE);
}

/* Sign variations of the Bernstein coefficients on [0, h]. */
static int variations(const double *a, int n, double h)
{
    double b[41];
    bernstein(a, n, h, b);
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
