"""The front of speed against cost of transport, by the epsilon-constraint method.

One coarse search (grid) serves every point of the front: the cheapest gait
(least cost of transport) and the fastest (most speed) end it, and between them, for
each speed v_i of an increasing grid, the least cost subject to speed >= v_i, started
from the optimum of v_(i-1) (warm start along the front) and from the best feasible grid
point. A speed no gait reaches under the constraints is left out of the front.
"""
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..core.params import Params
from ..util import checks
from ..util.progress import Progress
from ..util.reprs import brief_repr
from .grid import axes_of, grid_search
from .optimizer import FINISH, GRID, STARTS, NoFeasibleDesign, Optimum, optimize
from .problem import Constraints, problem, unit

#: Speeds of the front, cheapest to fastest included, by default.
N_SPEEDS = 6

#: The columns of Front.table() besides the varied parameters: the least speed asked,
#: then the quantities of its optimum (units: problem.unit).
COLUMNS = ("speed_min", "speed", "cost_of_transport", "specific_resistance",
           "total_cost_of_transport", "mean_power", "u_peak", "lambda2_min")


@dataclass(frozen=True)
class Front:
    """The Pareto front: ``optima`` of least cost at each ``speeds_min`` (increasing), the
    ``cheapest`` and ``fastest`` gaits, and the speeds no gait reached (``missed``)."""

    __repr__ = brief_repr

    optima: tuple[Optimum, ...]
    speeds_min: tuple[float, ...]
    cheapest: Optimum
    fastest: Optimum
    missed: tuple[float, ...]

    def table(self) -> np.ndarray:
        """One row per point of the front: COLUMNS and the varied parameters."""
        names = list(self.cheapest.x)
        dtype = [(c, float) for c in [*COLUMNS, *names]]
        rows = [(v, *(getattr(o.efficiency, c) for c in COLUMNS[1:]),
                 *(o.x[n] for n in names)) for v, o in zip(self.speeds_min, self.optima)]
        return np.array(rows, dtype=dtype)


def pareto(vary: Mapping[str, tuple[float, float]], *, speeds: int | Sequence[float] = N_SPEEDS,
           constraints: Constraints | Mapping[str, float] | None = None,
           gait: int | tuple[int, int] = (1, 1), base: Params | None = None,
           grid: int | Sequence[int] = GRID, workers: int | None = None, executor=None,
           progress: bool = False) -> Front:
    """Least cost of transport against speed over ``vary``.

    Parameters
    ----------
    vary, constraints, gait, base, grid, workers, executor, progress
        As design.optimize (``constraints`` must not bound the speed: the front does).
    speeds : int or sequence of float, optional
        The number of speeds from the cheapest gait's to the fastest's (>= 2), or the
        speeds themselves [m/s]; default N_SPEEDS.

    Returns
    -------
    Front

    Raises
    ------
    ValueError
        As design.optimize, or ``speeds`` < 2, no speed, more speeds than
        checks.limit("points"), or a limit on the speed in ``constraints``.
    NoFeasibleDesign
        No gait meets the constraints anywhere.
    """
    cost = problem("cost_of_transport", vary, constraints, gait,
                   Params() if base is None else base)
    if cost.constraints.speed_min:
        raise ValueError(f"constraints: speed_min = {cost.constraints.speed_min!r}: the "
                         "front bounds the speed itself; leave it out")
    # Sized and checked before the first grid point, as every argument.
    if isinstance(speeds, numbers.Number) or isinstance(speeds, str):
        n_speeds = checks.integer("speeds", speeds, 2)
        checks.within_limit(f"speeds = {n_speeds}", n_speeds, "points", "the front")
    else:
        speeds = [checks.real(f"speeds[{k}]", v, 0.0, unit=unit("speed")) for k, v in
                  enumerate(checks.collected("speeds", speeds, "speeds"))]
        if not speeds:
            raise ValueError("speeds = []: must name at least one speed [m/s]")
        n_speeds = len(speeds)
    bar: bool | Progress = progress
    if progress is True:            # one bar: the grid, both ends, each speed's two starts
        levels_n = n_speeds         # and its warm one, each optimum's finish
        points = int(np.prod([len(a) for a in axes_of(cost.bounds, grid)]))
        bar = Progress(points + 2 * (STARTS + FINISH) + (3 + FINISH) * levels_n, "pareto",
                       unit="steps")
    found = grid_search(cost.base, cost.bounds, cost.gait, grid, workers=workers,
                        executor=executor, progress=bar)
    run = {"gait": gait, "base": cost.base, "grid": found, "workers": workers,
           "executor": executor, "progress": bar}
    limits = cost.constraints.record()
    cheapest = optimize("cost_of_transport", vary, constraints=limits, **run)
    fastest = optimize("speed", vary, constraints=limits, **run)
    if isinstance(speeds, (int, np.integer)):
        levels = [float(v) for v in
                  np.linspace(cheapest.efficiency.speed, fastest.value, int(speeds))]
    else:
        levels = sorted(float(v) for v in speeds)
    optima, reached, missed = [], [], []
    previous = cheapest
    for v in levels:
        try:
            previous = optimize("cost_of_transport", vary,
                                constraints={**limits, "speed_min": v}, starts=2,
                                warm=previous, **run)
        except NoFeasibleDesign:
            missed.append(v)
            continue
        optima.append(previous)
        reached.append(v)
    return Front(tuple(optima), tuple(reached), cheapest, fastest, tuple(missed))
