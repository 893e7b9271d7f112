"""The Lagrange multipliers of a design optimum, from the KKT system over its active set.

At a minimum of f subject to g_i >= 0, grad f = sum_i lambda_i grad g_i with lambda_i >= 0
over the constraints that bind (problem.ACTIVE), bounds included; the lambda_i are
its non-negative least-squares solution (scipy.optimize.nnls), in the scaled variables of
the problem (which leave them unchanged). f is the objective as minimised (-speed, or a
cost), so lambda_i is the objective's improvement per unit the limit i is relaxed: m/s per
N of force limit, for instance.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..core import quantities
from ..core.params import RANGES
from ..util.reprs import brief_repr
from . import fold
from .problem import ACTIVE, CONSTRAINTS, Problem

#: A gradient of the objective (per span of the bounds) below FLAT times the objective
#: is none: the optimum is stationary.
FLAT = 1e-6


@dataclass(frozen=True)
class KKT:
    """The active constraints, their multipliers and units, and the share of the
    objective's gradient they leave unexplained, |grad f - sum lambda_i grad g_i| /
    |grad f| (0 where grad f is below FLAT times |f|: an optimum inside the bounds)."""

    __repr__ = brief_repr

    active: tuple[str, ...]
    multipliers: dict[str, float]
    units: dict[str, str]
    residual: float


#: What each constraint's binding means, for the reports.
MEANINGS = {"fold": "the gait's fold", "stability": "stability (|mu| at rho)",
            "lambda2": "lambda2 (lift-off at 0)", "force": "the force limit",
            "rail": "the rail", "speed": "the least speed", "cost": "the largest cost"}


def binding(name: str, multiplier: float, unit: str) -> str:
    """An active constraint as the reports show it: its meaning and multiplier ("the
    gait's fold: unbounded" where a state constraint meets the fold, so that the value
    falls as the square root of a margin to it)."""
    meaning = MEANINGS.get(name, name.replace("bound:", "the bound ").replace(":", " "))
    if not math.isfinite(multiplier):
        return f"{meaning}: unbounded"
    return f"{meaning}: {multiplier:.3g} {unit}"


def _singular(v: np.ndarray, n: np.ndarray) -> bool:
    """v (a gradient in the scaled variables) is dominated by its part along the fold's
    normal n: a quantity of the gait's state at the fold (fold.SINGULAR)."""
    return abs(v @ n) > fold.SINGULAR * float(np.linalg.norm(fold.tangential(v, n)))


def per(top: str, bottom: str) -> str:
    """The unit top / bottom in words: "m/s per N", "per N", "m/s"."""
    if not bottom:
        return top
    return f"{top} per {bottom}" if top else f"per {bottom}"


def multipliers(prob: Problem, point, binding: tuple[str, ...] = ()) -> KKT:
    """The KKT multipliers of ``prob`` at the design point ``point`` (with gradients),
    the constraints of ``binding`` counted as active wherever they are (an edge of the
    gait's existence that one of them reaches just beyond: edge)."""
    from scipy.optimize import nnls

    span = prob.unscaled(np.ones(len(prob.names))) - prob.unscaled(np.zeros(len(prob.names)))
    s = prob.scaled(point.x)
    g = prob.g(point)
    columns, active, units = [], [], {}
    top = quantities.unit(prob.objective)
    on_fold = fold.on_fold(prob, point)
    seams = []
    for name in prob.constraints.on():
        if abs(g[name]) / prob.scale(name) <= ACTIVE or name in binding:
            unit = quantities.unit(CONSTRAINTS[name][0])
            column = prob.gradient(name, point) * span
            if on_fold and name != "fold" and fold.singular(prob, point, name):
                column = fold.tangential(column, fold.normal(prob, point))
                seams.append(name)
            columns.append(column)
            active.append(name)
            units[name] = per(top, unit)
    for j, name in enumerate(prob.names):
        for side, at, sign in (("low", s[j], 1.0), ("high", 1.0 - s[j], -1.0)):
            if at <= ACTIVE:
                column = np.zeros(len(prob.names))
                column[j] = sign * span[j]
                columns.append(column)
                active.append(f"bound:{name}:{side}")
                units[active[-1]] = per(top, RANGES[name][2])
    b = prob.sense * point.gradients[prob.objective] * span
    size = float(np.linalg.norm(b))
    flat = size <= FLAT * abs(prob.value(point.quantities))
    if not columns:
        return KKT((), {}, {}, 0.0 if flat else 1.0)
    A = np.array(columns).T
    lam, _ = nnls(A, b)
    unexplained = float(np.linalg.norm(A @ lam - b))
    found = {n: float(v) for n, v in zip(active, lam)}
    if on_fold and "fold" in found and (any(found[n] > 0 for n in seams) or _singular(
            b, fold.normal(prob, point))):
        found["fold"] = math.inf
    return KKT(tuple(active), found, units, 0.0 if flat else unexplained / size)
