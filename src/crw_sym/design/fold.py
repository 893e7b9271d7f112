"""An optimum on the gait's fold, located exactly.

Along a branch of gaits every quantity that depends on the gait's state z (the force, lambda2,
the rail, a cost, the other multipliers) varies as the square root of the distance d to the
fold, so its gradient in the parameters grows as 1 / sqrt(d) along the fold's normal n: at
the fold the contour of such a constraint touches the fold curve, and the two constraints'
gradients are parallel there. SLSQP converges slowly along such a seam, so an optimum it
leaves near the fold is finished here on the fold itself, the (k - 1)-dimensional set of the
parameters where D = prod (1 - mu_i) = 0 (problem): each iterate is projected onto the fold
along its normal (Newton on the first-order distance D / (2 |grad D|), which converges with
order 3/2), and then moved within the fold's tangent plane, where the quantities' gradients
are those of their values on the fold (the normal part removed): by Newton onto the active
constraints at a vertex, or by the secant method onto the objective's stationary point
along a fold curve (two varied parameters, no other constraint binding).
"""
import numpy as np

from .grid import Point, evaluate
from .problem import ACTIVE, Problem

#: The distance to the fold (scaled) at which a point lies on it, and the tangential step
#: (scaled) below which the iteration has converged: 1e-8 of the parameters' ranges and
#: better.
TOL = 1e-11
#: Iterations of the tangential Newton (or secant) at most, and of each projection.
ITERATIONS = 30
PROJECTIONS = 40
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


class _Walker:
    """Gaits at scaled points, each seeded by the last one found (its z moved along dz/dx),
    kept only on the stable side of the fold (D > 0: Newton can land on the unstable
    branch of the same n:m gait across the fold)."""

    def __init__(self, prob: Problem, start: Point):
        self.prob, self.last = prob, start

    def at(self, s: np.ndarray) -> Point | None:
        prob, last = self.prob, self.last
        x = prob.unscaled(np.clip(s, 0.0, 1.0))
        assert last.gait is not None and last.dz_dx is not None
        seed = last.gait.z + last.dz_dx @ (x - last.x)
        q = evaluate(prob.base, prob.names, x, prob.gait, seed, sensitivity=True)
        if q.gait is None or q.quantities["fold_test"] <= 0:
            q = evaluate(prob.base, prob.names, x, prob.gait, last.gait.z, sensitivity=True)
        if q.gait is None or q.quantities["fold_test"] <= 0:
            return None
        self.last = q
        return q


def project(walker: _Walker, point: Point) -> Point:
    """``point`` moved onto the fold along its normal, to within TOL (scaled); a step that
    crosses the fold (no gait, or the unstable branch) is halved."""
    prob = walker.prob
    for _ in range(PROJECTIONS):
        d = prob.g(point)["fold"] + prob.constraints.fold_margin
        if abs(d) <= TOL:
            return point
        step = d
        while True:
            moved = walker.at(prob.scaled(point.x) - step * normal(prob, point))
            if moved is not None:
                point = moved
                break
            step /= 2
            if step < TOL:
                return point
    return point


def _rows(prob: Problem, point: Point, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The active constraints but the fold, and the active bounds, as (values, rows) in the
    scaled variables, their gradients' normal parts removed."""
    _, span = prob._low_span()
    values, rows = [], []
    g = prob.g(point)
    for name in prob.constraints.on():
        if name != "fold" and abs(g[name]) / prob.scale(name) <= ACTIVE:
            values.append(g[name] / prob.scale(name))
            rows.append(tangential(prob.gradient(name, point) * span / prob.scale(name), n))
    s = prob.scaled(point.x)
    for j in range(len(s)):
        for at, sign in ((s[j], 1.0), (1.0 - s[j], -1.0)):
            if at <= ACTIVE:
                values.append(at)
                rows.append(tangential(sign * np.eye(len(s))[j], n))
    return np.array(values), np.array(rows).reshape(len(rows), len(s))


def objective_slope(prob: Problem, point: Point) -> np.ndarray:
    """The gradient of the minimised objective in the scaled variables."""
    return prob.scaled_objective(point, 1.0)[1]


def on_fold(prob: Problem, point: Point) -> bool:
    """The fold binds at ``point``."""
    return point.gradients is not None and abs(prob.g(point)["fold"]) <= ACTIVE


def polish(prob: Problem, point: Point) -> Point:
    """The optimum near ``point`` (an end of SLSQP with its gradients) finished on the fold:
    ``point`` itself when the fold does not bind there, or when the active set leaves more
    freedom along the fold than the secant method handles (more than one direction)."""
    if not on_fold(prob, point) or prob.constraints.fold_margin > 0:
        return point
    walker = _Walker(prob, point)
    k = len(prob.names)
    here = project(walker, point)
    previous: tuple[float, float] | None = None      # (position, slope) along the tangent
    for _ in range(ITERATIONS):
        n = normal(prob, here)
        values, rows = _rows(prob, here, n)
        s = prob.scaled(here.x)
        if len(rows) >= k - 1 and len(rows) > 0:    # a vertex on the fold
            step = -np.linalg.lstsq(rows, values, rcond=None)[0]
        elif k == 2 and len(rows) == 0:                # along the fold curve
            t = np.array([-n[1], n[0]])
            slope = float(objective_slope(prob, here) @ t)
            a = float(s @ t)
            if previous is None or previous[1] == slope:
                da = -np.sign(slope) * 1e-4
            else:
                da = -slope * (a - previous[0]) / (slope - previous[1])
            previous = (a, slope)
            step = da * t
        else:
            return here
        size = float(np.linalg.norm(step))
        moved = None
        while moved is None and size > TOL:
            moved = walker.at(s + step)
            if moved is None:
                step, size = step / 2, size / 2
        if moved is None:
            return here
        here = project(walker, moved)
        if size <= TOL:
            break
    return here if prob.feasible(here) or not prob.feasible(point) else point


def singular(prob: Problem, point: Point, name: str) -> bool:
    """The constraint ``name`` (not the fold) depends on the gait's state, so that at the
    fold its gradient's normal part dominates (SINGULAR): its contour touches the fold."""
    _, span = prob._low_span()
    n = normal(prob, point)
    grad = prob.gradient(name, point) * span
    return abs(grad @ n) > SINGULAR * float(np.linalg.norm(tangential(grad, n)))

