"""Exact rational-function algebra for the reduction.

Every expression of the paper is rational in the sines and cosines of a few
angles and polynomial in everything else.  Writing sin/cos of each angle as
two polynomial unknowns (s, c) tied by s**2 + c**2 = 1 turns the whole
reduction into linear algebra over a field of rational functions, which sympy
does exactly and fast (``DomainMatrix``), and turns every identity check into
a remainder computation: an expression is zero exactly when the numerator of
its single fraction reduces to 0 modulo the Pythagorean relations, a proof
rather than a ``simplify`` heuristic.
"""
import sympy as sp
from sympy import QQ
from sympy.polys.matrices import DomainMatrix


class DerivationError(ValueError):
    """A derivation entry point was called with arguments it cannot use."""


class TrigField:
    """Rational functions in the symbols ``others`` and in sin/cos of ``angles``.

    ``angles`` are sympy Symbols; each gets a pair of polynomial unknowns
    ``s_<name>, c_<name>``.  Expressions go in with :meth:`element` (after
    ``expand_trig``, so sums and multiples of angles are split) and come out
    with :meth:`expr`, reduced modulo s**2 + c**2 - 1 for every angle.
    """

    def __init__(self, angles, others):
        for sym in (*angles, *others):
            if not isinstance(sym, sp.Symbol):
                raise DerivationError(
                    f"TrigField needs sympy Symbols, got {sym!r} of type {type(sym).__name__}")
        self.angles = tuple(angles)
        self.sin = {a: sp.Symbol(f"s_{a.name}", real=True) for a in self.angles}
        self.cos = {a: sp.Symbol(f"c_{a.name}", real=True) for a in self.angles}
        trig = [x for a in self.angles for x in (self.sin[a], self.cos[a])]
        self.gens = (*trig, *others)
        self.domain = QQ.frac_field(*self.gens)     # for DomainMatrix
        self.field = self.domain.field              # its elements
        self.ring = self.field.ring                 # numerators, denominators
        # Lex order with s before c: the normal form replaces s**2 by 1 - c**2.
        self._pythagoras = [self.ring(self.sin[a] ** 2 + self.cos[a] ** 2 - 1)
                            for a in self.angles]
        self._to_poly = {}
        for a in self.angles:
            self._to_poly[sp.sin(a)] = self.sin[a]
            self._to_poly[sp.cos(a)] = self.cos[a]
            self._to_poly[sp.tan(a)] = self.sin[a] / self.cos[a]
        self._to_trig = {self.sin[a]: sp.sin(a) for a in self.angles}
        self._to_trig.update({self.cos[a]: sp.cos(a) for a in self.angles})

    def element(self, expr):
        """An element of the field for a sympy expression."""
        poly_form = sp.expand_trig(sp.sympify(expr)).xreplace(self._to_poly)
        leftover = poly_form.free_symbols - set(self.gens)
        if leftover or poly_form.has(sp.sin, sp.cos, sp.tan):
            raise DerivationError(
                f"expression {expr} is not rational in {self.gens} (left over: {leftover})")
        return self.domain.from_sympy(poly_form)

    def matrix(self, mat):
        """A ``DomainMatrix`` over the field for a sympy Matrix."""
        mat = sp.Matrix(mat)
        rows = [[self.element(e) for e in mat.row(i)] for i in range(mat.rows)]
        return DomainMatrix(rows, mat.shape, self.domain)

    def normal(self, f):
        """``f`` with numerator and denominator reduced modulo s**2 + c**2 = 1."""
        num = f.numer.rem(self._pythagoras)
        den = f.denom.rem(self._pythagoras)
        return self.field.new(num) / self.field.new(den)

    def is_zero(self, f):
        """Exact zero test on the circle s**2 + c**2 = 1 for every angle."""
        return f.numer.rem(self._pythagoras) == 0

    def expr(self, f, factor=True):
        """Back to a sympy expression in sin/cos, numerator and denominator factored."""
        f = self.normal(f)
        num, den = f.numer.as_expr(), f.denom.as_expr()
        if factor:
            num, den = sp.factor(num), sp.factor(den)
        return (num / den).xreplace(self._to_trig)


def equal_on_circle(a, b, angles):
    """True when two sympy expressions are identical for every value of every symbol.

    Both are mapped into one :class:`TrigField` over ``angles`` and the rest of
    their symbols; a zero remainder of the difference is the proof.
    """
    a, b = sp.sympify(a), sp.sympify(b)
    others = sorted((a.free_symbols | b.free_symbols) - set(angles), key=lambda s: s.name)
    field = TrigField(angles, others)
    return field.is_zero(field.element(a) - field.element(b))


def leading_limit(f, eps, field):
    """lim_{eps -> 0+} of the field element ``f``, as an element free of ``eps``.

    The numerator and the denominator are polynomials in eps; the limit is the
    ratio of their lowest-order coefficients when the orders agree, zero when
    the numerator's order is higher, and it does not exist (raised) otherwise.
    """
    k = field.gens.index(eps)

    def lowest(p):
        order = min(m[k] for m in p.monoms())
        part = {m[:k] + (0,) + m[k + 1:]: c for m, c in p.terms() if m[k] == order}
        return order, field.ring.from_dict(part)

    if f.numer == 0:
        return field.field.zero
    n_order, n_low = lowest(f.numer)
    d_order, d_low = lowest(f.denom)
    if n_order < d_order:
        raise DerivationError(f"the limit {eps} -> 0 diverges (order {n_order - d_order})")
    if n_order > d_order:
        return field.field.zero
    return field.field.new(n_low) / field.field.new(d_low)


def solve(field, A, B, pivots=None):
    """Solve A X = B exactly by Gauss-Jordan, normalising every entry as it goes.

    ``A`` (m x n, m >= n, full column rank) and ``B`` are lists of lists of
    field elements of the :class:`TrigField` ``field``.  ``pivots`` optionally
    names, per column, the original row to eliminate it with: the choice
    decides which quantities end up in denominators (a physical choice, e.g.
    the moment balance of the frame rather than a near-parallel wheel row).
    Returns X (n rows) and the residual rows left after elimination, which
    are all zero exactly when an overdetermined system is consistent.
    """
    rows = [list(a) + list(b) for a, b in zip(A, B)]
    n = len(A[0])
    if pivots is not None:
        order = list(pivots) + [r for r in range(len(rows)) if r not in pivots]
        rows = [rows[r] for r in order]
    for col in range(n):
        pivot = next((r for r in range(col, len(rows)) if not field.is_zero(rows[r][col])), None)
        if pivot is None:
            raise DerivationError(f"singular system: no pivot in column {col}")
        rows[col], rows[pivot] = rows[pivot], rows[col]
        p = rows[col][col]
        rows[col] = [field.normal(e / p) for e in rows[col]]
        for r in range(len(rows)):
            f = rows[r][col]
            if r != col and not field.is_zero(f):
                rows[r] = [field.normal(e - f * pe) for e, pe in zip(rows[r], rows[col])]
    return [row[n:] for row in rows[:n]], [row[n:] for row in rows[n:]]
