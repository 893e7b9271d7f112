"""An optimum on the gait's fold, located exactly.

Along a branch of gaits every quantity that depends on the gait's state z (the force,
lambda2, the rail, a cost, the other multipliers) varies as the square root of the distance
d to the fold, so its gradient in the parameters grows as 1 / sqrt(d) along the fold's
normal n: at the fold the contour of such a constraint touches the fold curve, and the two
constraints' gradients are parallel there. SLSQP converges slowly into such a seam, so an
optimum it leaves near the fold is finished here on the fold itself, the (k - 1)-dimensional
set of the parameters where D = prod (1 - mu_i) = 0 (problem): each point is projected onto
the fold along its normal (Newton on the first-order distance D / (2 |grad D|), of order
3/2), and SLSQP runs again in the fold's tangent plane, where the quantities' gradients are
those of their values on the fold (the normal part removed).
"""
import numpy as np

from .grid import Point, evaluate
from .problem import ACTIVE, FEASIBLE, Problem

#: The distance to the fold (scaled) at which a point lies on it, and the tangential move
#: (scaled) below which the search on the fold has converged: 1e-8 of the parameters'
#: ranges and better.
TOL = 1e-11
#: Newton steps of a projection onto the fold at most.
PROJECTIONS = 40
#: The shares of the first-order step a projection tries, longest first: the first-order
#: distance errs by a share of order sqrt(d), so a full step may cross the fold.
SHARES = (1.0, 1 - 1e-4, 1 - 1e-3, 1 - 1e-2, 0.9, 0.5)
#: How far inside the fold (scaled) a tangential move lands before its projection, the
#: next tried when one crosses the fold (by its curvature, or the normal's error).
INSIDE = (1e-9, 1e-7, 1e-5, 1e-3)
#: Rounds of SLSQP on the fold at most, and the half-width of each one's box (scaled).
ROUNDS = 6
BOX = 0.02
#: A constraint whose gradient's normal part exceeds SINGULAR times its tangential part is
#: one of the quantities of z, singular at the fold (its contour touches the fold curve).
SINGULAR = 1e3


def normal(prob: Problem, point: Point) -> np.ndarray:
    """The fold's unit normal in the scaled variables, pointing into the gait's existence."""
    _, span = prob._low_span()
    assert point.gradients is not None
    n = point.gradients["fold_test"] * span
    return n / np.linalg.norm(n)


def tangential(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    """v less its part along the unit normal n."""
    return v - (v @ n) * n


def tangent_basis(n: np.ndarray) -> np.ndarray:
    """An orthonormal basis (k x (k - 1)) of the plane orthogonal to the unit vector n."""
    return np.linalg.svd(n[None, :])[2][1:].T


def on_fold(prob: Problem, point: Point) -> bool:
    """The fold binds at ``point``: its distance (scaled) within ACTIVE, no margin asked,
    and no stability margin rho < 1 (which keeps every multiplier, the fold's included,
    off +1: near a steep fold |mu| = rho can lie within ACTIVE of it)."""
    return point.gradients is not None and prob.constraints.fold_margin == 0 \
        and prob.constraints.rho >= 1.0 and abs(prob.g(point)["fold"]) <= ACTIVE


def singular(prob: Problem, point: Point, name: str) -> bool:
    """The constraint ``name`` (not the fold) depends on the gait's state, so that at the
    fold its gradient's normal part dominates (SINGULAR): its contour touches the fold."""
    _, span = prob._low_span()
    n = normal(prob, point)
    grad = prob.gradient(name, point) * span
    return bool(abs(grad @ n) > SINGULAR * float(np.linalg.norm(tangential(grad, n))))


class _Walker:
    """Gaits at scaled points, each seeded by the last one found (its z moved along dz/dx),
    kept only on the stable side of the fold (D > 0: Newton can land on the unstable
    branch of the same n:m gait across the fold). Near the fold dz/dx grows as 1 /
    sqrt(d), so the moved seed can miss; the last z itself lies between the two gaits
    there, and Newton from it can land on the unstable one, z_u: then 2 z_last - z_u, the
    reflection through the last gait (the two branches lie either side of the fold point
    by the same sqrt(d) to first order), seeds the stable one."""

    def __init__(self, prob: Problem, start: Point):
        self.prob, self.last = prob, start

    def at(self, s: np.ndarray) -> Point | None:
        prob, last = self.prob, self.last
        x = prob.unscaled(np.clip(s, 0.0, 1.0))
        assert last.gait is not None and last.dz_dx is not None
        q = None
        for seed in (last.gait.z + last.dz_dx @ (x - last.x), last.gait.z):
            q = evaluate(prob.base, prob.names, x, prob.gait, seed)
            if q.gait is not None and q.quantities["fold_test"] <= 0:
                q = evaluate(prob.base, prob.names, x, prob.gait, 2 * last.gait.z - q.gait.z)
            if q.gait is not None and q.quantities["fold_test"] > 0:
                break
        if q is None or q.gait is None or q.quantities["fold_test"] <= 0:
            return None
        q = evaluate(prob.base, prob.names, x, prob.gait, q.gait.z, sensitivity=True)
        if q.gait is None or q.quantities["fold_test"] <= 0:
            return None
        self.last = q
        return q


def project(walker: _Walker, point: Point) -> Point:
    """``point`` moved onto the fold along its normal, to within TOL (scaled), by Newton
    on the first-order distance, each step the longest of SHARES that keeps a gait."""
    prob = walker.prob
    for _ in range(PROJECTIONS):
        d = prob.g(point)["fold"]
        if abs(d) <= TOL:
            break
        s, n = prob.scaled(point.x), normal(prob, point)
        for share in SHARES:
            moved = walker.at(s - share * d * n)
            if moved is not None:
                point = moved
                break
        else:
            break
    return point


class _OnFold:
    """The problem on the fold near ``here`` for SLSQP: the point s0 + T a (T a basis of
    the fold's tangent plane there) projected onto the fold, the objective and every
    constraint but the fold (bounds included) with their gradients along the fold in the
    tangential coordinates a."""

    def __init__(self, prob: Problem, walker: _Walker, here: Point):
        self.prob, self.walker, self.here = prob, walker, here
        self.s0 = prob.scaled(here.x)
        self.n = normal(prob, here)
        self.T = tangent_basis(self.n)
        self.cache: dict[bytes, Point | None] = {}
        self.names = [n for n in prob.constraints.on() if n != "fold"]

    def point(self, a) -> Point | None:
        key = np.asarray(a, dtype=float).tobytes()
        if not np.any(a):
            return self.here
        if key not in self.cache:
            # a hair inside, so that the fold's curvature (and the normal's error, of the
            # order of the Jacobians' differences) does not carry the point across it
            q = None
            for inside in INSIDE:
                q = self.walker.at(self.s0 + self.T @ a + inside * self.n)
                if q is not None:
                    break
            self.cache[key] = None if q is None else project(self.walker, q)
        return self.cache[key]

    def objective(self, a):
        q = self.point(a) or self.here
        value, grad = self.prob.scaled_objective(q, 1.0)
        return value, tangential(grad, normal(self.prob, q)) @ self.T

    def _constraints(self, a):
        prob, q = self.prob, self.point(a)
        k = len(prob.names)
        if q is None:           # no gait: every constraint negative, pointing back
            size = float(np.linalg.norm(a)) or 1e-12
            m = len(self.names) + 2 * k
            return np.full(m, -size), np.tile(-np.asarray(a) / size, (m, 1))
        _, span = prob._low_span()
        n = normal(prob, q)
        g = prob.g(q)
        d = g["fold"]
        values, rows = [], []
        for name in self.names:
            grad = prob.gradient(name, q) * span / prob.scale(name)
            # g = g_fold + c sqrt(d) near the fold, grad g . n = c / (2 sqrt(d)): its value
            # on the fold itself, which the projection's last 1e-12 would otherwise blur
            values.append(g[name] / prob.scale(name) - 2 * d * float(grad @ n))
            rows.append(tangential(grad, n))
        s = prob.scaled(q.x)
        for j in range(k):
            values += [s[j], 1.0 - s[j]]
            rows += [tangential(np.eye(k)[j], n), tangential(-np.eye(k)[j], n)]
        return np.array(values), np.array(rows) @ self.T

    def constraints(self, a):
        return self._constraints(a)[0]

    def jacobian(self, a):
        return self._constraints(a)[1]


def polish(prob: Problem, point: Point) -> Point:
    """The optimum near ``point`` (an end of SLSQP with its gradients) finished on the
    fold: SLSQP over the fold's tangent plane, each point projected onto the fold,
    restarted about its end (the plane turns with the fold) until the end moves less
    than TOL; ``point`` itself when the fold does not bind there or nothing better is
    found."""
    if not on_fold(prob, point):
        return point
    from scipy.optimize import minimize  # type: ignore[import-untyped]

    walker = _Walker(prob, point)
    here = vertex(prob, walker, project(walker, point))
    k = len(prob.names) - 1
    done = not k or stationary(prob, walker, here)
    if not done:
        # the vertex the linearised problem predicts, or as far towards it as the gait
        # goes: SLSQP starts there, or not at all if it is a KKT point already (the edge
        # found by bisection is not final: a gait can be found again just beyond it)
        binds = predicted(prob, walker, here)
        guess = here if binds is None else vertex(prob, walker, here, binds)
        if _better(prob, guess, here):
            here, done = guess, stationary(prob, walker, guess)
    for _ in range(0 if done else ROUNDS):
        on = _OnFold(prob, walker, here)
        result = minimize(on.objective, np.zeros(k), jac=True, method="SLSQP",
                          bounds=[(-BOX, BOX)] * k,
                          constraints=[{"type": "ineq", "fun": on.constraints,
                                        "jac": on.jacobian}],
                          options={"maxiter": 40, "ftol": 1e-15})
        end = on.point(result.x)
        if end is None or not _better(prob, end, here):
            break
        here = end
        if float(np.linalg.norm(result.x)) <= TOL:
            break
    here = vertex(prob, walker, here)
    return here if _better(prob, here, point, or_equal=True) else point


def vertex(prob: Problem, walker: _Walker, here: Point,
           active: np.ndarray | None = None) -> Point:
    """``here`` moved onto its active constraints by Newton in the fold's tangent plane
    when they fix a point of the fold (k - 1 of them, independent): SLSQP meets its
    constraints only to its tolerance. ``active`` (a mask over _OnFold's constraints, as
    ``predicted`` gives) fixes them; by default those within ACTIVE of binding. A step
    that loses the gait ends at the last gait on its way (last_gait): a grazing (lambda2
    reaching 0 at the lift-off) can end the gait before the constraint's linear model
    reaches 0."""
    for _ in range(VERTEX):
        on = _OnFold(prob, walker, here)
        values, rows = on._constraints(np.zeros(len(prob.names) - 1))
        binds = np.abs(values) <= ACTIVE if active is None else active
        if binds.sum() != len(prob.names) - 1 or np.all(np.abs(values[binds]) <= TOL):
            break
        try:
            a = -np.linalg.solve(rows[binds], values[binds])
        except np.linalg.LinAlgError:
            break
        # a grazing (lambda2 reaching 0, the rail's end) ends the gait just beyond its
        # constraint too, so a full step may overshoot into no gait
        end = next((q for q in map(on.point, (share * a for share in SHARES)) if q), None)
        if end is None:
            return last_gait(on, SHARES[-1] * a)
        here = end
    return here


def last_gait(on: "_OnFold", a: np.ndarray) -> Point:
    """The last gait along the fold from ``on.here`` towards ``on.here`` + ``a`` (where
    there is none): the gait's edge there, by bisection to TOL (scaled)."""
    low, high, here = 0.0, 1.0, on.here
    size = float(np.linalg.norm(a))
    while (high - low) * size > TOL:
        mid = 0.5 * (low + high)
        q = on.point(mid * a)
        if q is None:
            high = mid
        else:
            low, here = mid, q
    return here


def predicted(prob: Problem, walker: _Walker, here: Point) -> np.ndarray | None:
    """The constraints (a mask over _OnFold's) that bind at the best point of the
    problem on the fold linearised at ``here`` (scipy.optimize.linprog over the box of
    half-width BOX): k - 1 of them fix a vertex of the fold for ``vertex``; None when the
    box, not the constraints, ends the linear model's improvement."""
    from scipy.optimize import linprog

    on = _OnFold(prob, walker, here)
    a = np.zeros(len(prob.names) - 1)
    grad = on.objective(a)[1]
    values, rows = on._constraints(a)
    found = linprog(grad, A_ub=-rows, b_ub=values, bounds=[(-BOX, BOX)] * len(a),
                    method="highs")
    if not found.success or np.any(np.abs(np.abs(found.x) - BOX) <= TOL):
        return None
    binds = found.slack <= TOL * (1.0 + np.abs(values))
    return binds if binds.sum() == len(a) else None


#: Newton steps onto a vertex of the fold at most.
VERTEX = 5

#: The share of the objective's tangential gradient that non-negative multipliers of the
#: active constraints may leave unexplained at a point that is already a KKT point on the
#: fold: the rounding of a projection to TOL.
STATIONARY = 1e-9


def stationary(prob: Problem, walker: _Walker, here: Point) -> bool:
    """``here`` (on the fold) is a KKT point of the problem on the fold: the objective's
    gradient along the fold is sum lambda_i grad g_i over the constraints within TOL of
    binding, every lambda_i >= 0 (scipy.optimize.nnls), to STATIONARY; SLSQP from it
    would not move (a vertex that ``vertex`` found, for instance)."""
    from scipy.optimize import nnls

    on = _OnFold(prob, walker, here)
    a = np.zeros(len(prob.names) - 1)
    grad = on.objective(a)[1]
    size = float(np.linalg.norm(grad))
    if size == 0.0:
        return True
    values, rows = on._constraints(a)
    active = np.abs(values) <= TOL
    if not active.any():
        return False
    lam, residual = nnls(rows[active].T, grad)
    return bool(residual <= STATIONARY * size)


def feasible(prob: Problem, point: Point) -> bool:
    """``point`` (on the fold) meets every constraint on the fold: a quantity of the gait's
    state at its value on the fold, g - 2 d (grad g . n), as _OnFold takes it (a point
    1e-12 inside the fold can exceed a force limit by 1e-4 N that the fold meets)."""
    if point.gradients is None or prob.g(point)["fold"] < -FEASIBLE:
        return False
    on = _OnFold(prob, _Walker(prob, point), point)
    return bool(np.all(on.constraints(np.zeros(len(prob.names) - 1)) >= -FEASIBLE))


def _better(prob: Problem, new: Point, old: Point, or_equal: bool = False) -> bool:
    """``new`` is feasible on the fold and lower than ``old`` (or as low, to rounding)."""
    if not feasible(prob, new):
        return False
    a, b = prob.minimised(new.quantities), prob.minimised(old.quantities)
    return a <= b + 1e-12 * abs(b) if or_equal else a < b
