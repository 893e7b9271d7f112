"""Arnold tongues: the edges of n:m entrainment in the (f_c, phi) or (f_c, A_m) plane.

At an edge the entrained gait is lost in a fold: a Floquet multiplier reaches +1.
A fold found by one-parameter continuation is followed in two parameters as the
curve G(u) = 0, u = (z, f_c, q), with G = (F, det(dP^n/dz - I)) and F the gait
condition of orbits.find_gait: 5 equations in 6 unknowns, continued by
pseudo-arclength. dF/dz comes from the variational equations; dF/df_c, dF/dq
and the gradient of the determinant by central differences. A brute-force grid
(the sweep's run_point at every (f_c, q)) checks the curves. ``tongue`` is the whole
pipeline: the gait continued in f_c to its folds, each fold followed, the grid run.
"""
from contextlib import closing
from dataclasses import asdict, dataclass, replace

import numpy as np

from ..core.params import Params
from ..core.schema import Z_NAMES
from ..io.results import save
from ..util import checks
from ..util.executors import run_batches
from ..util.progress import Progress
from ..util.reprs import brief_repr
from .continuation import (
    MAX_POINTS,
    branch_size,
    continue_gait,
    correct,
    progress_bar,
    tangent,
)
from .orbits import Gait, GaitError, gait_residual, reduce_time
from .recorded import outcome, run_points

#: Second parameters a tongue may be drawn against (the first is f_c).
SECOND = ("phi", "A_m")

#: The default brute-force grid: its range of f_c [Hz], and its points in f_c and in the
#: second parameter.
F_C_RANGE = (0.5, 3.5)
GRID = (31, 21)


@dataclass
class FoldCurve:
    """Points (f_c, q) of one fold curve, with z at each."""

    __repr__ = brief_repr

    second: str
    f_c: list
    q: list
    z: list


class _Fold:
    """G on u = (z, f_c, q / scale): the second parameter in units of ``scale`` so that
    arclength weighs both parameters alike."""

    def __init__(self, params, second, n, m, rtol, scale):
        if second not in SECOND:
            raise ValueError(f"second = {second!r}: must be one of {SECOND}")
        self.params, self.second, self.n, self.m, self.rtol = params, second, n, m, rtol
        self.scale = scale

    def at(self, f_c, s):
        return replace(self.params, f_c=float(f_c), **{self.second: float(s) * self.scale})

    def _F(self, u):
        return gait_residual(self.at(u[4], u[5]), u[:4], self.n, self.m, rtol=self.rtol)

    def G(self, u):
        """G and its Jacobian (5 x 6) at u."""
        r, J = self._F(u)
        g = np.linalg.det(J - np.eye(4))
        DG = np.zeros((5, 6))
        DG[:4, :4] = J - np.eye(4)
        for j in range(6):
            h = (1e-7 if j < 4 else 1e-6) * max(1.0, abs(u[j]))
            du = np.zeros(6)
            du[j] = h
            (rp, Jp), (rm, Jm) = self._F(u + du), self._F(u - du)
            if j >= 4:
                DG[:4, j] = (rp - rm) / (2 * h)
            DG[4, j] = (np.linalg.det(Jp - np.eye(4)) - np.linalg.det(Jm - np.eye(4))) / (2 * h)
        return np.r_[r, g], DG


def follow_fold(fold_point, params: Params, second: str, bounds, *, n: int = 1, m: int = 1,
                h: float = 0.02, max_points: int = 60, tol: float = 1e-9, rtol: float = 1e-12,
                progress=None) -> FoldCurve:
    """Continue a fold of an n:m branch in (f_c, ``second``), both ways.

    Parameters
    ----------
    fold_point : continuation.BranchPoint
        A point of kind "fold" of a branch continued in f_c from ``params``.
    params : Params
        The branch's parameters.
    second : str
        One of SECOND (phi [rad], A_m [m]).
    bounds : (float, float)
        The range of ``second`` (containing its value in ``params``); each half of the
        curve ends where it leaves it.
    n, m : int
        The gait's steps and forcing periods.
    h : float
        Largest arclength step (``second`` scaled by the width of ``bounds``).
    max_points : int
        Points of each half at most.
    tol, rtol : float
        Newton and integrator tolerances.
    progress : Progress, optional
        Updated once per point.

    Returns
    -------
    FoldCurve
        The points in order of ``second``.

    Raises
    ------
    ValueError
        ``bounds`` do not contain the value of ``second``.
    GaitError
        The first point does not converge onto the fold.
    """
    if not bounds[0] < getattr(params, second) < bounds[1]:
        raise ValueError(f"bounds = {bounds!r}: must contain {second} = "
                         f"{getattr(params, second)!r}")
    scale = bounds[1] - bounds[0]
    system = _Fold(params, second, n, m, rtol, scale)
    q0 = getattr(params, second) / scale
    bounds = (bounds[0] / scale, bounds[1] / scale)
    u0 = np.r_[reduce_time(system.at(fold_point.value, q0), fold_point.z), fold_point.value, q0]
    u0, _, (_, DG0) = correct(system.G, u0, None, tol)
    halves = []
    for sign in (+1.0, -1.0):
        u, v = u0, tangent(DG0, np.r_[np.zeros(5), sign])
        pts: list[np.ndarray] = []
        step = h
        while len(pts) < max_points and bounds[0] <= u[5] <= bounds[1]:
            try:
                u_new, _, (_, DG) = correct(system.G, u + step * v, v, tol)
            except (GaitError, np.linalg.LinAlgError):
                if step < h / 64:
                    break
                step /= 2
                continue
            v = tangent(DG, v)
            u = np.r_[reduce_time(system.at(u_new[4], u_new[5]), u_new[:4]), u_new[4:]]
            pts.append(u)
            if progress:
                progress.update()
            step = min(h, step * 1.5)
        halves.append(pts)
    ordered = halves[1][::-1] + [u0] + halves[0]
    ordered = [u for u in ordered if bounds[0] <= u[5] <= bounds[1]]
    return FoldCurve(second, [float(u[4]) for u in ordered],
                     [float(u[5]) * scale for u in ordered], [u[:4] for u in ordered])


def _grid_task(points, params_dict, second, t_transient, n_steps, rtol):
    """The executor's task: the outcomes of a batch of grid points (i, j, f_c, q), their
    runs advanced together (recorded.run_points)."""
    base = Params(**params_dict)
    records = run_points([replace(base, f_c=f, **{second: q}) for _, _, f, q in points],
                         t_transient, n_steps, rtol, efficiency=False)
    return [(i, j, outcome(r)) for (i, j, _, _), r in zip(points, records)]


def brute_force(params: Params, second: str, f_c, q, *, t_transient: float = 100.0,
                n_steps: int = 20, rtol: float = 1e-9, workers: int | None = None,
                executor=None, progress=None) -> np.ndarray:
    """The outcome of a run from Eq (27) at every (f_c[i], q[j]).

    Parameters
    ----------
    params : Params
        Parameters of every run but f_c and ``second``.
    second : str
        The second parameter, one of SECOND.
    f_c, q : sequence of float
        The grid: f_c [Hz] and values of ``second``.
    t_transient, n_steps, rtol
        As for recorded.run_point.
    workers, executor
        As for executors.run_batches.
    progress : Progress, optional
        Updated as runs finish.

    Returns
    -------
    ndarray of str, shape (len(f_c), len(q))
        The entrainment ("1:1", "unlocked", ...) of a run that walked, else its status.
    """
    pts = [(i, j, float(a), float(b)) for i, a in enumerate(f_c) for j, b in enumerate(q)]
    labels = np.empty((len(f_c), len(q)), dtype=object)
    with closing(run_batches(_grid_task, pts, (asdict(params), second, t_transient, n_steps,
                                               rtol), workers=workers, executor=executor,
                             max_batch=64)) as finished:
        for results in finished:
            for i, j, label in results:
                labels[i, j] = label
            if progress:
                progress.update(len(results))
    return labels.astype(str)


@dataclass
class Tongue:
    """The edges of n:m entrainment in (f_c, ``second``): the gait they were found from,
    the fold curves, and the brute-force labels[i, j] at (f_c[i], q[j])."""

    __repr__ = brief_repr

    gait: Gait
    second: str
    curves: list
    f_c: np.ndarray
    q: np.ndarray
    labels: np.ndarray


def checked(params: Params, second: str, bounds, f_c_range, grid):
    """(f_c_range, bounds, grid) of ``tongue`` for a gait at ``params``, checked before any
    work: ``second`` one of SECOND, each range two finite increasing ends that Params
    accepts (f_c [Hz] and ``second``), ``bounds`` containing the value of ``second``, and
    ``grid`` two sizes >= 1 whose product is within checks.limit("points").

    Raises
    ------
    TypeError, ValueError
        Naming the setting, its value and what is allowed.
    """
    if second not in SECOND:
        raise ValueError(f"second = {second!r}: must be one of {SECOND}")
    spans = []
    for name, span, parameter in (("f_c_range", f_c_range, "f_c"), ("bounds", bounds, second)):
        ends = checks.collected(name, span, "ends")
        if len(ends) != 2:
            raise ValueError(f"{name} = {span!r}: must be 2 ends, LO and HI")
        lo, hi = (checks.real(name, v) for v in ends)
        if not hi > lo:
            raise ValueError(f"{name} = ({lo!r}, {hi!r}): must be increasing")
        for value in (lo, hi):
            params.with_value(parameter, value)             # refused out of its range
        spans.append((lo, hi))
    value = getattr(params, second)
    if not spans[1][0] < value < spans[1][1]:
        raise ValueError(f"bounds = {spans[1]!r}: must contain {second} = {value!r}")
    return spans[0], spans[1], checks.sizes("grid", grid, 2, what="the brute-force grid")


def tongue(gait: Gait, second: str, bounds, *, f_c_range=F_C_RANGE, grid=GRID,
           max_points: int = MAX_POINTS, progress: bool = True) -> Tongue:
    """`crw tongue`: continue ``gait`` in f_c to ``f_c_range[1]``, follow each of its folds
    in (f_c, ``second``) within ``bounds``, and run the brute-force grid.

    Parameters
    ----------
    gait : orbits.Gait
        An n:m gait inside the tongue.
    second : str
        The parameter beside f_c, one of SECOND.
    bounds : (float, float)
        Range of ``second`` (containing the gait's value).
    f_c_range : (float, float)
        Range of f_c [Hz] of the grid; the branch is continued to its upper end.
    grid : (int, int)
        Grid points in f_c and in ``second``.
    max_points : int
        Points of the branch, and of each half of a fold curve, at most.
    progress : bool
        Progress bars on stderr.

    Returns
    -------
    Tongue

    Raises
    ------
    GaitError
        The branch has no fold.
    ValueError
        As ``checked``, before any work.
    """
    checks.instance("gait", gait, Gait, "a crw_sym.Gait (find_gait's)")
    f_c_range, bounds, grid = checked(gait.params, second, bounds, f_c_range, grid)
    max_points = branch_size(max_points)
    with progress_bar(max_points, f"{gait.n}:{gait.m} gait in f_c", progress) as bar:
        branch = continue_gait(gait, "f_c", stop=f_c_range[1], max_points=max_points,
                               progress=bar)
    folds = [q for q in branch.points if q.kind == "fold"]
    if not folds:
        raise GaitError(f"no fold on the {gait.n}:{gait.m} branch from f_c = "
                        f"{gait.params.f_c}: {branch.points[-1].kind}")
    curves = []
    for k, point in enumerate(folds):
        with progress_bar(2 * max_points, f"fold {k} in (f_c, {second})", progress) as bar:
            curves.append(follow_fold(point, gait.params, second, tuple(bounds), n=gait.n,
                                      m=gait.m, max_points=max_points, progress=bar))
    f_c = np.linspace(f_c_range[0], f_c_range[1], grid[0])
    q = np.linspace(bounds[0], bounds[1], grid[1])
    bar = Progress(f_c.size * q.size, "brute-force grid") if progress else None
    labels = brute_force(gait.params, second, f_c, q, progress=bar)
    return Tongue(gait, second, curves, f_c, q, labels)


def save_tongue(result: Tongue, path):
    """Write ``result`` as a saved result (results.save, kind "tongue"): table ``grid``
    (f_c [Hz], q, label per cell) and table ``folds`` (curve index, f_c, q and z per
    point).

    Returns
    -------
    Path
        ``path``.
    """
    cells = [(f, q, label) for f, row in zip(result.f_c, result.labels)
             for q, label in zip(result.q, row)]
    points = [(k, f, q, *z) for k, c in enumerate(result.curves)
              for f, q, z in zip(c.f_c, c.q, c.z)]
    return save(path, "tongue", result.gait.params, {
        "grid": dict(zip(("f_c", "q", "label"), map(list, zip(*cells)))),
        "folds": dict(zip(("curve", "f_c", "q", *Z_NAMES), map(list, zip(*points))))},
        second=result.second, n=result.gait.n, m=result.gait.m)
