/* Whether a polynomial can vanish, or vanish more than once, on an interval [0, h]. Its
 * coefficients in the Bernstein basis of [0, h] bound its range (their hull) and, by
 * their sign variations, the number of its real zeros in (0, h) (Descartes' rule of
 * signs in Bernstein form). No zero, for sure: its constant term, or the hull of
 * its first terms' coefficients, clears the bound on the rest; at most one: no zero, or no zero of its
 * derivative, or at most one variation. */
#ifndef BERNSTEIN_H
#define BERNSTEIN_H

/* 1 if p(tau) = sum_{k=0..n} a[k] tau^k surely has no zero in [0, h] (n <= 40); 0 if
 * it may have one. */
int crw_poly_no_zero(const double *a, int n, double h);

/* 1 if p(tau) has at most one zero in (0, h) (n <= 40). */
int crw_poly_at_most_one_zero(const double *a, int n, double h);

#endif /* BERNSTEIN_H */
