"""A start-up schedule that brings the walker from rest (Eq 27) onto an optimal gait.

An optimum on the gait's fold is seldom reached from Eq (27) itself: its basin is thin
there. The schedule starts the walker by Eq (27) at a start design from which it settles
(a grid point of the optimiser's search on the same branch, nearest the optimum first),
lets it settle, and then moves the varied parameters in STAGES equal steps along the
straight path to the optimum, each held for STAGE_PERIODS gait periods, the gait at every
stage continued from the last (orbits.find_gait seeded by it, so the path is known to
stay on the branch), and finally holds the optimum until the run has settled
(reach.settle_time). The forcing's phase f_c t of Eq (26) is kept continuous where f_c
changes: a stage starts at t0 = t f_c,old / f_c,new, the time at which the new forcing has
the old one's phase.
"""
from dataclasses import dataclass, replace

import numpy as np

from ..core.params import Params
from ..core.simulate import Run, simulate
from ..gait.orbits import GaitError, find_gait
from ..util import checks
from ..util.reprs import brief_repr
from . import reach

#: Stages of the ramp from the start design to the optimum, and the gait periods each
#: stage is held.
STAGES = 20
STAGE_PERIODS = 20.0


class NoStartup(GaitError):
    """No start design of the search reaches the optimum's branch by a straight ramp."""


@dataclass(frozen=True)
class Startup:
    """A start-up schedule: the parameters of each stage and how long each is held.

    Attributes
    ----------
    params : tuple of Params
        The stages, the first the start design (run from Eq 27), the last the optimum.
    durations : tuple of float
        Seconds each stage is held [s].
    gaits : tuple of Gait
        The gait at each stage, continued along the path.
    """

    __repr__ = brief_repr

    params: tuple[Params, ...]
    durations: tuple[float, ...]
    gaits: tuple

    def simulate(self) -> list[Run]:
        """The run of the schedule, one Run per stage (each started from the last one's
        end, its time shifted to keep the forcing's phase), the last on the optimum."""
        runs: list[Run] = []
        x0, t0 = None, 0.0
        for params, duration in zip(self.params, self.durations):
            if runs:
                old = runs[-1].params
                t0 = runs[-1].t_final * (old.f_c / params.f_c if params.f_c > 0 else 1.0)
                x0 = runs[-1].x_final
            run = simulate(params, t0 + duration, x0=x0, t0=t0)
            runs.append(run)
            if run.status != "walking":
                break
        return runs

    def settled(self, runs: list[Run]) -> float:
        """The distance (reach.distance) of the last run's last impact state from the
        optimal gait's impact states."""
        final = self.gaits[-1]
        period = final.period
        orbit = reach.impact_states(final, period, True)
        z = runs[-1].z_after_impact()
        return min(reach.distance(z, o, 1.0 / final.params.f_c) for o in orbit)

    def record(self) -> dict:
        """The schedule as JSON-safe data: the stages' records and durations [s]."""
        return {"stages": [{"params": p.record(), "duration": d}
                           for p, d in zip(self.params, self.durations)]}


def startup(optimum) -> Startup:
    """The start-up schedule of ``optimum`` (design.optimize's answer, an n:m gait of the
    tracking drive).

    Parameters
    ----------
    optimum : Optimum

    Returns
    -------
    Startup

    Raises
    ------
    NoStartup
        If no grid point of its search with a gait settles from Eq (27) and ramps to the
        optimum on one branch.
    TypeError
        If ``optimum`` is not an Optimum.
    ValueError
        If the optimum is of an autonomous gait (no forcing to ramp).
    """
    from .optimizer import Optimum
    checks.instance("optimum", optimum, Optimum, "an Optimum (design.optimize's)")
    prob = optimum.problem
    if prob.autonomous:
        raise ValueError("startup: an autonomous gait has no forcing to ramp; start it "
                         "from Eq (27) at its own parameters")
    target = np.array(list(optimum.x.values()))
    scaled = prob.scaled(target)
    candidates = sorted((q for q in optimum.grid.points if q.gait is not None
                         and q.quantities["multiplier"] < 1.0),
                        key=lambda q: float(np.linalg.norm(prob.scaled(q.x) - scaled)))
    for start in candidates:
        stages = _ramp(prob, start, optimum)
        if stages is not None:
            return stages
    raise NoStartup(f"startup: no grid point of the search reaches the optimum "
                    f"{optimum.x} by a straight ramp from Eq (27)")


def _ramp(prob, start, optimum) -> Startup | None:
    """The schedule from the grid point ``start``, or None when Eq (27) does not settle on
    its gait or the continuation along the path loses the optimum's branch."""
    gait = start.gait
    period = gait.period
    if not reach.settles(gait, reach.impact_states(gait, period, True), 1.0 / gait.params.f_c,
                         reach.settle_time(gait, period)):
        return None
    x0, x1 = np.asarray(start.x, dtype=float), np.array(list(optimum.x.values()))
    params, gaits = [start.params], [gait]
    for k in range(1, STAGES + 1):
        x = x0 + (x1 - x0) * k / STAGES
        here = replace(prob.base, **prob.x_dict(x))
        seed = gaits[-1].z.copy()
        seed[3] *= gaits[-1].params.f_c / here.f_c
        try:
            gaits.append(find_gait(here, prob.gait[0], prob.gait[1], seed=seed))
        except GaitError:
            return None
        params.append(here)
    if np.linalg.norm(gaits[-1].z[:3] - optimum.gait.z[:3]) > 1e-6 * (
            1 + np.linalg.norm(optimum.gait.z[:3])):
        return None                 # the path ends on another branch
    gaits[-1] = optimum.gait
    params[-1] = optimum.params
    durations = [reach.settle_time(gait, period)] + \
        [STAGE_PERIODS * g.period for g in gaits[1:-1]] + \
        [reach.settle_time(optimum.gait, optimum.gait.period)]
    return Startup(tuple(params), tuple(durations), tuple(gaits))
