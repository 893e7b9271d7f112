"""No minimum of L_c may be missed, on either path: over random parameter points, every
upward zero of L_c-dot that a dense grid sees inside a step is a t_c of that step."""
import random

import numpy as np
import pytest

from crw_sym import Params, simulate

T_END = 10.0
GRID = np.arange(0.0, T_END, 2e-4)
EDGE = 4e-4                 # zeros this close to an impact are the grid's guess, not a test


def missed_minima(run):
    """Steps of a run whose t_c are fewer than the grid's upward zeros of L_c-dot."""
    v = run.sample("L_c_d")
    up = GRID[1:][(v[:-1] < 0.0) & (v[1:] >= 0.0)]
    return [s["t_start"] for s in run.steps
            if np.sum((up > s["t_start"] + EDGE) & (up < s["t_impact"] - EDGE)) > s["n_tc"]]


def random_points(n, seed):
    rng = random.Random(seed)
    return [Params(m_c=rng.uniform(0.1, 3.0), f_c=rng.uniform(0.2, 5.0),
                   phi=rng.uniform(0.06, 0.12), A_m=rng.uniform(0.01, 0.04),
                   K_P=rng.uniform(1000.0, 5000.0), K_D=rng.uniform(40.0, 300.0))
            for _ in range(n)]


@pytest.mark.slow
@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_no_minimum_of_L_c_is_missed_at_2000_random_points(exact):
    missed = [(p, t) for p in random_points(2000, 1)
              for t in missed_minima(simulate(p, T_END, t_samples=GRID, state_samples=True,
                                              exact_tracking=exact))]
    assert missed == []


def test_three_zeros_of_L_c_dot_inside_one_taylor_step_are_all_seen():
    """The worst case found: after the impact at 2.956 s, L_c-dot falls through zero,
    rises and falls again within 45 ms (the tracking transient over a slow L_d at
    f_c = 1.06 Hz), inside one Taylor step of up to 236 ms; the minimum between is
    the step's t_c on both paths."""
    p = Params(m_c=2.8747884788277056, f_c=1.0605094110519542, phi=0.07282814673978796,
               A_m=0.019961328218738122)
    fast, general = simulate(p, 30.0), simulate(p, 30.0, exact_tracking=False)
    assert fast.steps["n_tc"][8] == general.steps["n_tc"][8] == 1
    assert abs(fast.steps["t_c"][8][0] - general.steps["t_c"][8][0]) < 1e-8
    assert list(fast.steps["n_tc"]) == list(general.steps["n_tc"])
