"""What ends the gait just beyond a design optimum that lies on the edge of its existence.

Where the active constraints leave the objective's gradient unexplained (design.EDGE),
the optimum sits where its gait ceases to exist: the return map fails just beyond it, so
the limit is physical, not one of the design's constraints. To name it, the walker is
started on the optimal gait (its z just after an impact) with the parameters moved a
little further along the objective's improving direction (the active bounds held), and
run for PERIODS gait periods: the status it ends with (simulate's Run.status, e.g.
"lift_off": lambda2 of Section 2.1 reaches zero; "fell_backward": theta1 returns through
phi - alpha, often only after several steps: the gait is gone and the walker drifts
off it) is the edge's cause. A walker that walks on at every probe has found another
gait or is slow to leave: "walks on".
"""
from dataclasses import replace

import numpy as np

from ..core.simulate import simulate
from .problem import Problem

#: The probes beyond the optimum, in the problem's scaled variables (design.BOX_MIN, the
#: trust region's least size, and larger).
PROBES = (1.0 / 512, 1.0 / 128, 1.0 / 32)
#: Gait periods each probe runs (a walker whose gait has gone can take ten steps or more
#: to fall).
PERIODS = 40


def direction(prob: Problem, point) -> np.ndarray:
    """The objective's improving direction in the scaled variables, the components that
    would leave the bounds removed; unit length (zero if none is left)."""
    span = prob.unscaled(np.ones(len(prob.names))) - prob.unscaled(np.zeros(len(prob.names)))
    d = -prob.sense * point.gradients[prob.objective] * span
    s = prob.scaled(point.x)
    d[((s <= 0.0) & (d < 0)) | ((s >= 1.0) & (d > 0))] = 0.0
    size = float(np.linalg.norm(d))
    return d / size if size > 0 else d


def edge_status(prob: Problem, point) -> str:
    """The status of the first probe beyond ``point`` (a design point with its gait and
    gradients) that does not walk on, or "walks on"."""
    d = direction(prob, point)
    gait = point.gait
    period = point.efficiency.period
    for step in PROBES:
        x = prob.unscaled(np.clip(prob.scaled(point.x) + step * d, 0.0, 1.0))
        try:
            params = replace(point.params, **{n: float(v) for n, v in zip(prob.names, x)})
        except ValueError:
            return "the parameters' range"
        x0, t0 = params.state_after_impact(gait.z)
        run = simulate(params, t0 + PERIODS * period, x0=x0, t0=t0, rtol=1e-12, atol=1e-12,
                       exact_tracking=not prob.autonomous)
        if run.status != "walking":
            return run.status
    return "walks on"


#: The edge where lambda2 reaches 0 on the gait's fold (optimizer._optimum: a "lift_off"
#: edge at an optimum on the fold, lambda2 among the fold's singular constraints).
CUSP = "lift_off on the fold"

#: Why an edge is a condition the optimiser cannot model: the non-smooth end of the gait's
#: existence each status names (the rows of crw questions give it beside a KKT residual
#: above design.EDGE).
WHY = {"lift_off": "lambda2 reaching 0 ends the gait (a grazing of the lift-off guard, "
                   "Section 2.1), so a step across it finds no gait rather than a negative "
                   "lambda2: no smooth constraint, and SLSQP stops short of it",
       CUSP: "the stable gait's lambda2 falls as the square root of the distance from the "
             "fold (its contour touches the fold, design.fold), so the gaits with lambda2 "
             ">= 0 fill a cusp between the fold and lambda2 = 0 that closes where lambda2 "
             "reaches 0 on the fold; along that meeting the cusp is narrower than a gait "
             "solve a hair inside the fold can find, so the direction left free by the "
             "active constraints runs where no gait is found: no smooth constraint, and "
             "the polish on the fold stops short of it",
       "fell_backward": "theta1 returning through phi - alpha ends the gait, so a step "
                        "across finds no gait: no smooth constraint, and SLSQP stops short "
                        "of it"}


def describe(edge: str, why: bool = False) -> str:
    """An edge status as the text the reports show: "the gait's edge (lift_off)", or, for
    "walks on" (no edge found beyond: the local searches stopped short of an optimum),
    "a stall (the walker walks on just beyond)"; with ``why`` the reason it is no smooth
    constraint (WHY), where known."""
    if edge == "walks on":
        return "a stall (the walker walks on just beyond)"
    reason = f": {WHY[edge]}" if why and edge in WHY else ""
    return f"the gait's edge ({edge}{reason})"
