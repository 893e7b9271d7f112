"""The largest Lyapunov exponent of the return map along a run: quasi-periodic or chaotic.

An unlocked gait (no n:m entrainment, descriptors.classify) is quasi-periodic, its
impacts on an invariant torus (largest exponent zero), or chaotic (positive). The
exponent is that of the impact-to-impact return map P (orbits.return_map, on the fast
path with the saltation at each impact) along the run: a tangent vector carried by
dP/dz over ``n_steps`` impacts, renormalised every CHUNK impacts,

    lambda = (1 / N) sum_k log |dP^CHUNK(z_k) v_k|,   v_{k+1} = dP^CHUNK(z_k) v_k / |...|

[per step], after BURN_IN impacts that turn v onto the dominant direction. Its error is
the standard error of the means over N_BLOCKS consecutive blocks (batch means), and no
less than 1 / N, the resolution of a finite-time exponent: on a torus log |v| stays
bounded, so the exponent measured over N impacts is O(1 / N), and a smooth modulation
makes the block means drift together, below their scatter (measured: at 400 impacts
seven unlocked runs of the sweeps read 1e-4 to 5e-3 with batch errors 4 to 10 times
smaller, and all are zero within the error at 6400). A chaotic verdict is measured
again over CONFIRM times as many impacts, and that verdict stands.
"""
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.params import Params
from ..util.reprs import brief_repr
from .orbits import GaitError, return_map

#: Impacts per Jacobian (its growth stays far from overflow at any exponent seen).
CHUNK = 10

#: Impacts before the average starts (the tangent vector settles onto the dominant
#: direction: the other three multipliers are below 0.7 in modulus).
BURN_IN = 50

#: Blocks of the batch-means error estimate.
N_BLOCKS = 10

#: An exponent this many errors above zero is positive (chaotic); within it, zero.
N_SIGMA = 3.0

#: Impacts over which a sweep's unlocked runs are measured.
N_STEPS = 400

#: A chaotic verdict is measured again over this many times the impacts.
CONFIRM = 4


@dataclass(frozen=True)
class Exponent:
    """The largest Lyapunov exponent of P along a run.

    Attributes
    ----------
    value : float
        The exponent [per step], NaN if the walker failed first.
    error : float
        Its error [per step]: the standard error of batch means, at least 1 / steps.
    kind : str
        "chaotic" (value > N_SIGMA error), "quasi-periodic" (|value| <= N_SIGMA error),
        "converging" (value < -N_SIGMA error: the orbit still falls onto a periodic
        gait, of an order above descriptors.MAX_ORDER or not yet locked), or "fails"
        (the walker failed within the steps measured: a chaotic transient).
    steps : int
        Impacts measured (of the last measurement, BURN_IN not counted).
    """

    __repr__ = brief_repr

    value: float
    error: float
    kind: str
    steps: int


def kind_of(value: float, error: float) -> str:
    """Quasi-periodic, chaotic or converging, by the exponent's distance from zero in
    errors (N_SIGMA)."""
    if value > N_SIGMA * error:
        return "chaotic"
    if value < -N_SIGMA * error:
        return "converging"
    return "quasi-periodic"


def largest_exponent(params: Params, z: ArrayLike, n_steps: int = N_STEPS, *,
                     rtol: float = 1e-9) -> Exponent:
    """The largest Lyapunov exponent of the return map from z over n_steps impacts (over
    CONFIRM times as many if the first verdict is chaotic).

    Parameters
    ----------
    params, z
        As for orbits.return_map: the walker, and where the orbit starts just after an
        impact.
    n_steps : int, optional
        Impacts averaged over, after BURN_IN; a multiple of CHUNK * N_BLOCKS.
    rtol : float, optional
        Tolerance of the return map's integration.

    Returns
    -------
    Exponent

    Raises
    ------
    ValueError
        If n_steps is not a positive multiple of CHUNK * N_BLOCKS.
    """
    if n_steps < 1 or n_steps % (CHUNK * N_BLOCKS):
        raise ValueError(f"n_steps = {n_steps!r}: must be a positive multiple of "
                         f"{CHUNK * N_BLOCKS}")
    exponent = _measure(params, np.asarray(z, dtype=float), n_steps, rtol)
    if exponent.kind == "chaotic":
        exponent = _measure(params, np.asarray(z, dtype=float), CONFIRM * n_steps, rtol)
    return exponent


def _measure(params: Params, z: np.ndarray, n_steps: int, rtol: float) -> Exponent:
    """The exponent over n_steps impacts from z, after BURN_IN (see the module)."""
    v = np.ones(4) / 2.0
    growth = []
    try:
        for k in range((BURN_IN + n_steps) // CHUNK):
            z, J = return_map(params, z, CHUNK, rtol=rtol, atol=rtol)
            v = J @ v
            norm = float(np.linalg.norm(v))
            v /= norm
            if k * CHUNK >= BURN_IN:
                growth.append(math.log(norm))
    except GaitError:
        return Exponent(math.nan, math.nan, "fails", len(growth) * CHUNK)
    blocks = np.asarray(growth).reshape(N_BLOCKS, -1).mean(axis=1) / CHUNK
    value = float(np.mean(blocks))
    error = max(float(np.std(blocks, ddof=1) / math.sqrt(N_BLOCKS)), 1.0 / n_steps)
    return Exponent(value, error, kind_of(value, error), n_steps)
