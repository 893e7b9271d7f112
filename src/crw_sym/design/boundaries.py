"""The boundaries of question 1's design plane (f_c, A_m), as data for its figure: the 1:1
gait's fold curve, and the stable gait's peak |u| and least lambda2 over a grid.

An optimum on the fold (design.fold) is a point of the fold curve, the set where a Floquet
multiplier of the 1:1 gait reaches +1; gait.tongues.follow_fold continues it in (f_c, A_m)
by pseudo-arclength from there. Inside the fold the stable gait exists; the contour peak
|u| = u_max (u of Eq 25) and lambda2_min = 0 (Section 2.1's rear-tip reaction) bound the
feasible region of each force limit, and the optimum sits where the fold meets the first
of them. plot.answers.boundaries draws it from this module's record alone.
"""
import numpy as np

from ..core.params import Params
from ..gait.continuation import BranchPoint
from ..gait.orbits import GaitError
from ..gait.tongues import follow_fold
from .grid import grid_search
from .optimizer import optimize

#: The grid of the contours (f_c, A_m), the force limit whose optimum starts the fold
#: curve [N], and the fold curve's largest arclength step (scaled) and points each way.
GRID = (37, 23)
START_LIMIT = 58.0
STEP = 0.03
POINTS = 160


def boundaries(vary: dict, workers: int | None = None) -> dict:
    """The fold curve of Table 1's walker's 1:1 gait over ``vary`` (f_c [Hz], A_m [m]),
    continued from the fastest gait under START_LIMIT N, and the grid of peak |u| [N] and
    lambda2_min [N] of the stable gait (None where the grid finds none):
    {"fold": {"f_c", "A_m"}, "grid": {"f_c", "A_m", "u_peak", "lambda2_min"}}."""
    start = optimize("speed", vary, constraints={"u_max": START_LIMIT}, grid=(10, 6),
                     workers=workers)
    found = grid_search(Params(), start.problem.bounds, (1, 1), GRID, workers=workers)
    shape = found.shape

    def field(name):
        return [[_stable(found.points[i * shape[1] + j], name) for j in range(shape[1])]
                for i in range(shape[0])]
    grid = {"f_c": found.axes[0].tolist(), "A_m": found.axes[1].tolist(),
            "u_peak": field("u_peak"), "lambda2_min": field("lambda2_min")}
    g = start.gait
    try:
        curve = follow_fold(BranchPoint(g.params.f_c, g.z, g.multipliers, "fold"), g.params,
                            "A_m", vary["A_m"], h=STEP, max_points=POINTS)
        fold = {"f_c": curve.f_c, "A_m": curve.q}
    except GaitError:           # the optimum does not lie on the fold: no curve to draw
        fold = {"f_c": [], "A_m": []}
    low, high = vary["f_c"]
    kept = [k for k, f in enumerate(fold["f_c"]) if low <= f <= high]
    return {"fold": {name: [float(v[k]) for k in kept] for name, v in fold.items()},
            "grid": grid, "start": {"u_max [N]": START_LIMIT, **start.x}}


def _stable(point, name: str) -> float | None:
    """The quantity ``name`` of the grid point's gait if it is stable (largest |Floquet
    multiplier| below 1), else None."""
    if point.gait is None or not point.quantities["multiplier"] < 1.0:
        return None
    value = float(point.quantities[name])
    return value if np.isfinite(value) else None
