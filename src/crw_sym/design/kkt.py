"""The Lagrange multipliers of a design optimum, from the KKT system over its active set.

At a minimum of f subject to g_i >= 0, grad f = sum_i lambda_i grad g_i with lambda_i >= 0
over the constraints that bind (problem.ACTIVE), bounds included; the lambda_i are
its non-negative least-squares solution (scipy.optimize.nnls), in the scaled variables of
the problem (which leave them unchanged). f is the objective as minimised (-speed, or a
cost), so lambda_i is the objective's improvement per unit the limit i is relaxed: m/s per
N of force limit, for instance.
"""
from dataclasses import dataclass

import numpy as np

from ..core.params import RANGES
from .problem import ACTIVE, CONSTRAINTS, OBJECTIVES, Problem

#: A gradient of the objective (per span of the bounds) below FLAT times the objective
#: is none: the optimum is stationary.
FLAT = 1e-6


@dataclass(frozen=True)
class KKT:
    """The active constraints, their multipliers and units, and the share of the
    objective's gradient they leave unexplained, |grad f - sum lambda_i grad g_i| /
    |grad f| (0 where grad f is below FLAT times |f|: an optimum inside the bounds)."""

    active: tuple[str, ...]
    multipliers: dict[str, float]
    units: dict[str, str]
    residual: float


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
    g = prob.g(point.quantities)
    columns, active, units = [], [], {}
    top = OBJECTIVES[prob.objective][1]
    for name in prob.constraints.on():
        if abs(g[name]) / prob.scale(name) <= ACTIVE or name in binding:
            quantity, sign, _, unit = CONSTRAINTS[name]
            columns.append(sign * point.gradients[quantity] * span)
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
    sense = -1.0 if OBJECTIVES[prob.objective][0] == "maximise" else 1.0
    b = sense * point.gradients[prob.objective] * span
    size = float(np.linalg.norm(b))
    flat = size <= FLAT * abs(prob.value(point.quantities))
    if not columns:
        return KKT((), {}, {}, 0.0 if flat else 1.0)
    A = np.array(columns).T
    lam, _ = nnls(A, b)
    unexplained = float(np.linalg.norm(A @ lam - b))
    return KKT(tuple(active), {n: float(v) for n, v in zip(active, lam)}, units,
               0.0 if flat else unexplained / size)
