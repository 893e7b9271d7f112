"""A gait at a design point, and the coarse brute-force search over a grid of them.

``evaluate`` finds the gait at one point (orbits.find_gait) with its Efficiency and
the two quantities the constraints add (problem: ``multiplier``, ``travel``),
and with ``sensitivity`` their gradients (crw_sym.gait.sensitivity). ``grid_search`` runs
it over a grid through the sweep engine's executors (threads, or dask): each point
seeded by a simulation from Eq (27); then every point that found no stable gait (Newton
can land on an unstable one of the same n:m) is tried again, in grid order, seeded by a
stable neighbour's gait, and takes what it finds if that is more stable, until nothing
changes. Both passes depend only on the grid, so the search is the same for any number
of workers.
"""
import itertools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..core import quantities as table
from ..core.efficiency import Efficiency
from ..core.params import Params
from ..gait.efficiency import gait_efficiency
from ..gait.orbits import Gait, GaitError, find_gait
from ..gait.sensitivity import gait_sensitivity
from ..util import checks
from ..util.executors import run_batches
from ..util.progress import Progress
from ..util.reprs import brief_repr


@dataclass(frozen=True)
class Point:
    """A design point x (the varied parameters' values, in the order of the problem's
    names) and what was found there: the gait (None if none), its efficiency, its
    quantities (Efficiency's and ``multiplier``, ``travel``), their gradients in x and
    dz/dx of the gait (4 x len(x)) (both None unless asked for) and why no gait was
    found."""

    __repr__ = brief_repr

    x: np.ndarray
    params: Params
    gait: Gait | None
    efficiency: Efficiency | None
    quantities: dict[str, float]
    gradients: dict[str, np.ndarray] | None
    dz_dx: np.ndarray | None
    error: str


@dataclass(frozen=True)
class Grid:
    """The coarse search: the varied ``names``, the ``axes`` (one array per name) and
    the ``points`` in row-major order of the axes."""

    __repr__ = brief_repr

    names: tuple[str, ...]
    axes: tuple[np.ndarray, ...]
    points: tuple[Point, ...]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a) for a in self.axes)


def quantities(gait: Gait, efficiency: Efficiency) -> dict[str, float]:
    """The Efficiency's per-gait quantities, with ``multiplier`` (the largest Floquet
    modulus), ``flip_torus`` (the largest modulus but of the real positive multipliers,
    which the fold guards: the stability that a flip (-1) or a torus (a complex pair on
    the unit circle) ends), ``fold_test`` (D = prod (1 - mu_i), Sensitivity.fold_test:
    > 0 on the stable side of the gait's fold) and ``travel`` (L_c_max - L_c_min [m])."""
    out = {name: float(getattr(efficiency, name)) for name in efficiency.__dataclass_fields__}
    mu = gait.multipliers
    out["multiplier"] = float(np.max(np.abs(mu)))
    out["flip_torus"] = float(np.max(np.abs(mu[~_real_positive(mu)]), initial=0.0))
    out["fold_test"] = float(np.real(np.prod(1.0 - mu)))
    return table.formed(out)[0]             # the travel


def _real_positive(mu: np.ndarray) -> np.ndarray:
    """The multipliers that are real (to rounding) and positive: those a fold moves."""
    return (np.abs(np.imag(mu)) <= 1e-12 * np.maximum(np.abs(mu), 1.0)) & (np.real(mu) > 0)


def gradients(gait: Gait, names: tuple[str, ...]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The gradients in the parameters ``names`` of every quantity (``quantities``), and
    dz/dp of the gait (4 x len(names)); those of the multipliers by eigenvalue
    perturbation of the exact Jacobians (Sensitivity.multiplier_gradients)."""
    s = gait_sensitivity(gait, names)
    out = {name: np.asarray(v, dtype=float) for name, v in s.gradients.items()}
    mu, dmu = s.multiplier_gradients()
    modulus = np.real(np.conj(mu)[:, None] * dmu) / np.abs(mu)[:, None]
    out["multiplier"] = modulus[0]
    others = np.flatnonzero(~_real_positive(mu))
    out["flip_torus"] = modulus[others[0]] if others.size else np.zeros(len(names))
    out["fold_test"] = s.fold_test()[1]
    _, out = table.formed(s.values, out)        # the travel
    return out, np.asarray(s.dz_dp, dtype=float)


def reseed(z: np.ndarray, seed_params: Params | None, params: Params) -> np.ndarray:
    """A neighbour's gait state z as a seed at ``params``: its time scaled to keep the
    forcing phase f_c t of Eq (26) (the autonomous drives ignore the time)."""
    seed = np.array(z, dtype=float)
    if seed_params is not None and seed_params.f_c > 0 and params.f_c > 0:
        seed[3] *= seed_params.f_c / params.f_c
    return seed


def evaluate(base: Params, names: tuple[str, ...], x, gait: tuple[int, ...],
             seed: np.ndarray | None = None, *, sensitivity: bool = False,
             seed_params: Params | None = None) -> Point:
    """The gait ``gait`` ((n, m) or (n,)) at ``base`` with ``names`` set to ``x``, seeded
    by ``seed`` (a gait state z found at ``seed_params``; default a simulation from Eq
    (27)), and with ``sensitivity`` the gradients of its quantities. A point where no gait
    is found (or the parameters are impossible) keeps the reason in ``error``."""
    x = np.asarray(x, dtype=float)
    try:
        params = base
        for name, v in zip(names, x):     # each value checked as the constructor would
            params = params.with_value(name, float(v))
    except ValueError as e:
        return Point(x, base, None, None, {}, None, None, str(e))
    try:
        g = find_gait(params, *gait,
                      seed=None if seed is None else reseed(seed, seed_params, params))
        e = gait_efficiency(g)
        found = quantities(g, e)
        grads, dz_dx = gradients(g, names) if sensitivity else (None, None)
    except (GaitError, ValueError, np.linalg.LinAlgError) as err:
        return Point(x, params, None, None, {}, None, None, str(err))
    return Point(x, params, g, e, found, grads, dz_dx, "")


def _evaluate_batch(batch, base, names, gait):
    return [(i, evaluate(base, names, x, gait)) for i, x in batch]


def axes_of(bounds: Sequence[tuple[str, tuple[float, float]]],
            grid: int | Sequence[int]) -> tuple[np.ndarray, ...]:
    """Evenly spaced axes over the bounds, ``grid`` points each (>= 2; one size for all,
    or one per parameter)."""
    if isinstance(grid, (str, bytes)) or not isinstance(grid, Iterable):
        grid = [checks.integer("grid", grid, 2)] * len(bounds)
    sizes = checks.collected("grid", grid, "sizes")
    if len(sizes) != len(bounds):
        raise ValueError(f"grid = {grid!r}: must be one size or {len(bounds)} sizes, one per "
                         "varied parameter")
    sizes = [checks.integer("grid", k, 2) for k in sizes]
    checks.within_limit(f"grid = {grid!r}", math.prod(sizes), "points", "the grid")
    return tuple(np.linspace(lo, hi, k) for (_, (lo, hi)), k in zip(bounds, sizes))


def grid_search(base: Params, bounds: Sequence[tuple[str, tuple[float, float]]],
                gait: tuple[int, ...], grid: int | Sequence[int], *,
                workers: int | None = None, executor=None,
                progress: "bool | Progress" = False) -> Grid:
    """The gait at every point of the grid over ``bounds`` ((name, (low, high)) pairs):
    seeded from Eq (27) on the executor, then the misses from their neighbours;
    ``progress`` a bar of its own (True) or one to update (a Progress)."""
    names = tuple(name for name, _ in bounds)
    axes = axes_of(bounds, grid)
    shape = tuple(len(a) for a in axes)
    xs = [np.array(x) for x in itertools.product(*axes)]
    bar = progress if isinstance(progress, Progress) else \
        Progress(len(xs), "design grid", unit="gaits") if progress else None
    points: list[Point | None] = [None] * len(xs)
    for done in run_batches(_evaluate_batch, list(enumerate(xs)), (base, names, gait),
                            workers=workers, executor=executor):
        for i, q in done:
            points[i] = q
        if bar is not None:
            bar.update(len(done))
    changed = True
    while changed:
        changed = False
        for i, q in enumerate(points):
            if _stable(q):
                continue
            for j in _neighbours(i, shape):
                nb = points[j]
                if _stable(nb):
                    found = evaluate(base, names, xs[i], gait, nb.gait.z,
                                     seed_params=nb.params)
                    if found.gait is not None and (
                            q.gait is None or found.quantities["multiplier"]
                            < q.quantities["multiplier"]):
                        points[i], changed = found, True
                        break
    return Grid(names, axes, tuple(points))


def _stable(q: Point) -> bool:
    return q.gait is not None and q.quantities["multiplier"] < 1.0


def _neighbours(i: int, shape: tuple[int, ...]) -> list[int]:
    """The flat indices of the grid points one step from point ``i`` along one axis."""
    index = np.unravel_index(i, shape)
    out = []
    for axis in range(len(shape)):
        for step in (-1, 1):
            k = list(index)
            k[axis] += step
            if 0 <= k[axis] < shape[axis]:
                out.append(int(np.ravel_multi_index(k, shape)))
    return out
