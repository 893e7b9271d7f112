"""Basins of attraction: where runs from a grid of starts end (Section 1's bistability).

A start is the impact posture theta1 = phi - alpha with the wobbling mass on its
desired trajectory, L_c = L_d(t0), L_c_d = L_d-dot(t0) (Eq 27 is the start with
theta1_d = 4 and phase 0), for a grid of theta1_d(0) and of the forcing phase
2 pi f_c t0 at that first impact. Each run walks t_transient seconds and records
n_steps steps (as procedures A and B), and is labelled by its entrainment ("1:1",
"1:2", ..., "unlocked") or by how it failed ("fell_backward", "lift_off", ...).

An autonomous drive (the spring-damper, the phase reset: orbits.AUTONOMOUS) has no
forcing phase to start from: its second axis is the phase of the mass's start on a
sinusoid of amplitude A_m, L_c = A_m sin(phase) at rest (L_c_d = 0), t0 = 0; and with
no forcing to lock to, a walking run is labelled by its own period, "n-step" (every n
consecutive steps alike, descriptors.classify with f_c = 0), or "aperiodic". A start at
which lambda2 < 0 (the rear tip would lift off at once) is "no start".
Work goes through executors.run_batches (a dask.distributed client's executor
included), in batches large enough for the scheduler's cost to vanish.
"""
import math
from contextlib import closing
from dataclasses import asdict, dataclass

import numpy as np

from ..core.descriptors import classify
from ..core.params import Params
from ..io.results import save
from ..util import checks
from ..util.executors import run_batches
from ..util.progress import Progress
from ..util.reprs import brief_repr
from .orbits import AUTONOMOUS
from .recorded import checked, outcome, run_points_from

#: The default grid of starts: theta1_d(0) [rad/s] and the number of points per axis.
THETA1_D_RANGE = (2.0, 6.0)
GRID = (60, 60)


def start(params, theta1_d, phase):
    """(x0, t0) of the start with ``theta1_d`` [rad/s] and ``phase`` [rad]: the impact
    posture (Eq 21) at t0 = phase / (2 pi f_c) with the mass on L_d (Eq 26); for an
    autonomous drive at t0 = 0 with L_c = A_m sin(phase), L_c_d = 0."""
    if params.drive in AUTONOMOUS:
        return params.state_after_impact(
            np.array([params.A_m * math.sin(phase), theta1_d, 0.0, 0.0]))
    t0 = phase / (2 * math.pi * params.f_c) if params.f_c > 0 else 0.0
    return params.state_after_impact(params.on_desired(theta1_d, t0))


def label(params, record) -> str:
    """A run's record as a basin's label (the module docstring): recorded.outcome, or
    for an autonomous drive that walks, its own period."""
    if record["status"] != "walking" or params.drive not in AUTONOMOUS:
        return outcome(record)
    own = classify([step[1] for step in record["steps"]], 0.0)
    return f"{own.n}-step" if own.n else "aperiodic"


def run_starts(starts, params_dict, t_transient, n_steps, rtol):
    """The executor's task: the labels and the last impact phase of a batch of starts
    (index, theta1_d, phase), their runs advanced together (recorded.run_points_from)."""
    params = Params(**params_dict)
    records = run_points_from(params, [start(params, theta1_d, phase)
                                       for _, theta1_d, phase in starts],
                              t_transient, n_steps, rtol, efficiency=False)
    out = []
    for (index, _, _), r in zip(starts, records):
        if isinstance(r, ValueError):       # lambda2 < 0 at this start
            out.append((index, "no start", math.nan))
            continue
        last = r["steps"][-1][1] if r["steps"] else math.nan        # t_impact
        out.append((index, label(params, r), (params.f_c * last) % 1.0 if r["steps"] else math.nan))
    return out


@dataclass(frozen=True)
class Basin:
    __repr__ = brief_repr

    params: Params
    theta1_d: np.ndarray
    phase: np.ndarray
    labels: np.ndarray          # (len(theta1_d), len(phase)) of str
    impact_phase: np.ndarray    # forcing phase / 2 pi at the last recorded impact

    def fractions(self):
        """Share of the grid ending in each label."""
        kinds, counts = np.unique(self.labels, return_counts=True)
        return dict(zip(kinds.tolist(), (counts / self.labels.size).tolist()))


def basin(params: Params, theta1_d, phase, *, t_transient: float = 100.0, n_steps: int = 20,
          rtol: float = 1e-9, workers: int | None = None, executor=None,
          batch_size: int | None = None, progress: bool = True) -> Basin:
    """Run every start of the grid theta1_d x phase; see the module docstring.

    Parameters
    ----------
    params : Params
        The parameters of every run.
    theta1_d : sequence of float
        theta1_d(0) of the starts [rad/s], each > 0.
    phase : sequence of float
        The forcing phase 2 pi f_c t0 at the first impact [rad] (for an autonomous
        drive, the phase of the mass's start, L_c = A_m sin(phase): see the module).
    t_transient, n_steps, rtol
        As for recorded.run_point.
    workers, executor, batch_size
        As for executors.run_batches.
    progress : bool
        A progress bar on stderr.

    Returns
    -------
    Basin

    Raises
    ------
    TypeError
        A value or setting of the wrong kind.
    ValueError
        An empty or not 1-d grid, theta1_d <= 0, a value that is not finite, an axis or
        the grid above checks.limit("points"), or a setting recorded.checked or
        executors.run_batches refuses: all before the first run.
    """
    theta1_d, phase = (np.asarray(checks.collected(name, axis, "values"), float)
                       for name, axis in (("theta1_d", theta1_d), ("phase", phase)))
    if not (theta1_d.ndim == phase.ndim == 1 and theta1_d.size and phase.size):
        raise ValueError("theta1_d and phase must be non-empty 1-d grids")
    for name, grid in (("theta1_d", theta1_d), ("phase", phase)):
        if not np.all(np.isfinite(grid)):
            raise ValueError(f"{name} = {float(grid[~np.isfinite(grid)][0])!r}: must be finite")
    checks.real("theta1_d", float(theta1_d.min()), 0.0, unit="rad/s", low_open=True)  # forward
    checks.within_limit("theta1_d x phase", theta1_d.size * phase.size, "points",
                        "the grid of starts")
    t_transient, n_steps, rtol = checked(t_transient, n_steps, rtol)
    starts = [(i * phase.size + j, float(a), float(b))
              for i, a in enumerate(theta1_d) for j, b in enumerate(phase)]
    labels = np.empty(len(starts), dtype=object)
    impact = np.full(len(starts), np.nan)
    batches = run_batches(run_starts, starts, (asdict(params), t_transient, n_steps, rtol),
                          workers=workers, executor=executor, batch_size=batch_size,
                          max_batch=256)
    bar = Progress(len(starts), "basin") if progress else None
    with closing(batches) as finished:
        for results in finished:
            for index, label, ph in results:
                labels[index], impact[index] = label, ph
            if bar:
                bar.update(len(results))
    shape = (theta1_d.size, phase.size)
    return Basin(params, theta1_d, phase, labels.astype(str).reshape(shape),
                 impact.reshape(shape))


def save_basin(b: Basin, path):
    """Write the basin ``b`` as a saved result (results.save, kind "basin"): table
    ``grid``, one row per start: theta1_d(0) [rad/s], forcing phase [rad], label and the
    forcing phase / 2 pi at the last recorded impact.

    Returns
    -------
    Path
        ``path``.
    """
    theta1_d, phase = np.meshgrid(b.theta1_d, b.phase, indexing="ij")
    return save(path, "basin", b.params, {"grid": {
        "theta1_d": theta1_d.ravel(), "phase": phase.ravel(), "label": b.labels.ravel(),
        "impact_phase": b.impact_phase.ravel()}})


def basin_over(params: Params, theta1_d=THETA1_D_RANGE, grid=GRID, **options) -> Basin:
    """``basin`` over the regular grid of ``grid[0]`` values of theta1_d(0) from
    ``theta1_d[0]`` to ``theta1_d[1]`` [rad/s] and ``grid[1]`` forcing phases over
    [0, 2 pi); ``options`` go to ``basin``. The grid's size is checked (checks.limit)
    before it is allocated."""
    ends = checks.collected("theta1_d", theta1_d, "ends")
    if len(ends) != 2:
        raise ValueError(f"theta1_d = {theta1_d!r}: must be 2 ends, LO and HI [rad/s]")
    theta1_d = [checks.real("theta1_d", value, 0.0, unit="rad/s", low_open=True)
                for value in ends]
    grid = checks.sizes("grid", grid, 2, what="the grid of starts")
    return basin(params, np.linspace(theta1_d[0], theta1_d[1], grid[0]),
                 np.linspace(0, 2 * np.pi, grid[1], endpoint=False), **options)
