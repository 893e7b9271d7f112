"""Whether a gait attracts: from the start of Eq (27), and from a sample of starts about it.

A run settles on the gait when the state just after its last impact, z = (L_c, theta1_d,
L_c_d, t), lies within SETTLED of one of the gait's impact states (relative in the first
three; in t modulo the forcing period 1/f_c, over that period, for a forced gait, and not
at all for an autonomous one). The basin sample is N_BASIN starts about the gait's z,
perturbed by uniform draws of a fixed seed within BASIN_SPREAD, so it is the same sample
every time.
"""
import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from ..core.simulate import simulate
from ..gait.orbits import AUTONOMOUS, Gait
from ..util.reprs import brief_repr

#: Seconds a run from Eq (27) or from a perturbed start walks before it is compared: at
#: least T_SETTLE, and long enough for the gait's slowest multiplier mu to shrink a
#: distance of 1 below SETTLED (periods log(SETTLED) / log|mu|), up to T_SETTLE_MAX.
T_SETTLE = 300.0
T_SETTLE_MAX = 3000.0

#: Relative distance from a gait state within which a run has settled on it.
SETTLED = 1e-5

#: Starts of the basin sample, the seed of their draws, and their spread: L_c [m],
#: theta1_d [share of the gait's], L_c_d [m/s], t [share of the gait's period].
N_BASIN = 12
BASIN_SEED = 14
BASIN_SPREAD = (0.005, 0.1, 0.05, 0.1)


@dataclass(frozen=True)
class Reach:
    """From Eq (27): settles on the gait or not; the share of the basin sample that does."""

    __repr__ = brief_repr

    from_eq27: bool
    basin_fraction: float


def impact_states(gait: Gait, period: float, fast: bool) -> list[np.ndarray]:
    """z just after each of the gait's n impacts, by one period simulated from z (on the
    fast path with ``fast``)."""
    x0, t0 = gait.params.state_after_impact(gait.z)
    run = simulate(gait.params, t0 + period * (1 + 1e-9), x0=x0, t0=t0, rtol=1e-12,
                   atol=1e-12, max_steps=gait.n, exact_tracking=fast)
    return [gait.z] + [run.z_after_impact(k) for k in range(len(run.steps) - 1)]


def distance(z, orbit_z, forcing_period: float | None) -> float:
    """The relative distance of z from one gait state (see the module's docstring)."""
    d = float(np.linalg.norm((z[:3] - orbit_z[:3]) / (1.0 + np.abs(orbit_z[:3]))))
    if forcing_period is not None:
        phase = ((z[3] - orbit_z[3]) / forcing_period) % 1.0
        d += min(phase, 1.0 - phase)
    return d


def settle_time(gait: Gait, period: float) -> float:
    """Seconds to walk before comparing with the gait (T_SETTLE's comment)."""
    mu = float(np.max(np.abs(gait.multipliers)))
    periods = math.log(SETTLED) / math.log(mu) if 0.0 < mu < 1.0 else math.inf
    return min(T_SETTLE_MAX, max(T_SETTLE, periods * period))


def settles(gait: Gait, orbit: list[np.ndarray], forcing_period, t_settle: float, x0=None,
            t0=0.0) -> bool:
    """A run from ``x0`` at ``t0`` (default Eq (27)) ends on the gait after ``t_settle``;
    a forced gait's on the fast path, an autonomous one's (forcing_period None) on the
    general path, the only one its drives run on."""
    try:
        run = simulate(gait.params, t0 + t_settle, x0=x0, t0=t0,
                       exact_tracking=forcing_period is not None)
    except ValueError:                  # a start the walker cannot be in (lambda2 < 0)
        return False
    if not run.success or len(run.steps) == 0:
        return False
    z = run.z_after_impact()
    return bool(min(distance(z, o, forcing_period) for o in orbit) < SETTLED)


def reach(gait: Gait, period: float, autonomous: bool, workers: int | None = None) -> Reach:
    """Whether Eq (27) reaches ``gait`` (period ``period`` [s]) and its basin share, the
    runs on ``workers`` threads (default every core; the kernel releases the GIL, and
    each run is independent, so the answer does not depend on it)."""
    autonomous = autonomous or gait.params.drive in AUTONOMOUS   # an n:m asked of one: no 1/f_c
    forcing = None if autonomous else 1.0 / gait.params.f_c
    orbit = impact_states(gait, period, not autonomous)
    rng = np.random.default_rng(BASIN_SEED)
    scale = np.array(BASIN_SPREAD) * np.array([1.0, abs(gait.z[1]), 1.0, period])
    t_settle = settle_time(gait, period)
    starts = [(None, 0.0)] + [gait.params.state_after_impact(gait.z + delta)
                              for delta in rng.uniform(-1.0, 1.0, (N_BASIN, 4)) * scale]
    with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
        found = list(pool.map(lambda start: settles(gait, orbit, forcing, t_settle, *start),
                              starts))
    return Reach(found[0], sum(found[1:]) / N_BASIN)
