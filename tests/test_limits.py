"""The machine's limits, rows of the kernel's event table: the rail's end stops
(|L_c| = L_rail / 2) and the actuator's force limit (|u| = u_max) end a run where a
dense grid of the unlimited run first reaches them, on both paths; off, or out of
reach, they change nothing."""
import math

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.core import kernel

GRID = np.linspace(0.0, 1.0, 200_001)          # 5 us


def first_reach(t, margin):
    """The first zero of a margin sampled on t, by linear interpolation."""
    i = int(np.argmax(margin < 0.0))
    assert i > 0 and margin[i - 1] >= 0.0
    return t[i - 1] + (t[i] - t[i - 1]) * margin[i - 1] / (margin[i - 1] - margin[i])


@pytest.mark.parametrize("exact", [True, False])
def test_the_wobbling_mass_stops_the_run_where_it_first_reaches_an_end_of_its_rail(exact):
    free = simulate(Params(f_c=3.0), 1.0, t_samples=GRID, exact_tracking=exact)
    L_rail = 0.05                              # the mass swings +-0.03 m (A_m)
    run = simulate(Params(f_c=3.0, L_rail=L_rail), 1.0, exact_tracking=exact)
    t_grid = first_reach(GRID, L_rail / 2 - np.abs(free.sample("L_c")))
    assert run.status == "rail_limit"
    assert abs(run.t_final - t_grid) < 1e-8
    assert abs(abs(run.x_final[1]) - L_rail / 2) < 1e-12


def test_both_paths_meet_the_rail_end_at_the_same_instant():
    p = Params(f_c=1.0, m_c=0.5, L_rail=0.058)
    fast, general = simulate(p, 30.0), simulate(p, 30.0, exact_tracking=False)
    assert fast.status == general.status == "rail_limit"
    assert abs(fast.t_final - general.t_final) < 1e-8 and fast.n_steps == general.n_steps


@pytest.mark.parametrize("exact", [True, False])
def test_the_actuator_limit_ends_the_run_where_the_control_first_asks_for_more(exact):
    free = simulate(Params(f_c=3.0), 1.0, t_samples=GRID, exact_tracking=exact)
    u_max = 15.0                               # |u| peaks at 19 N within the first step
    run = simulate(Params(f_c=3.0, u_max=u_max), 1.0, exact_tracking=exact)
    t_grid = first_reach(GRID, u_max - np.abs(free.sample("u")))
    assert run.status == "force_limit" and run.n_steps == 0
    assert abs(run.t_final - t_grid) < 1e-8


@pytest.mark.parametrize("exact", [True, False])
def test_a_force_beyond_the_limit_right_after_an_impact_ends_the_run_at_the_impact(exact):
    """u jumps at the reset (L_c-dot and theta1 do): from 4.6 N to -40.7 N at the
    first impact of f_c = 3 Hz, while the first step stays within 20 N."""
    free = simulate(Params(f_c=3.0), 1.0, exact_tracking=exact)
    run = simulate(Params(f_c=3.0, u_max=30.0), 1.0, exact_tracking=exact)
    assert run.status == "force_limit" and run.n_steps == 1
    assert run.t_final == free.steps["t_impact"][0]


@pytest.mark.parametrize("exact", [True, False])
def test_limits_out_of_reach_change_no_bit_of_the_run(exact):
    p = Params(f_c=1.0605094110519542, m_c=2.8747884788277056, phi=0.07282814673978796)
    free = simulate(p, 30.0, exact_tracking=exact)
    far = simulate(Params(**{**p.__dict__, "L_rail": 1.0, "u_max": 1e6}), 30.0,
                   exact_tracking=exact)
    assert free.status == far.status and free.t_final == far.t_final
    for name in free.steps.dtype.names:
        assert free.steps[name].tobytes() == far.steps[name].tobytes(), name


def test_the_default_limits_are_off():
    assert Params().L_rail == math.inf and Params().u_max == math.inf


@pytest.mark.parametrize("mode", ["tracking_exact", "tracking", "passive"])
def test_a_flow_that_starts_with_lambda2_below_zero_lifts_off_at_once(mode):
    """The rear tip cannot stay on the ground: lift-off at the start (or, the same check,
    right after an impact), not a run that carries on with lambda2 < 0. simulate()
    refuses such a start; the kernel, given it, ends the run there."""
    p = Params(f_c=3.0)
    x0 = np.array([p.phi, 0.0, -40.0, 0.0])          # L theta1_d^2 = 240 m/s^2 > g
    assert kernel.lambda2(p.kernel_array(), x0, 0.0, mode != "passive") < 0
    run = kernel.run(p.kernel_array(), mode, x0, 0.0, 1.0, 0.0, 1e-10, 1e-10, 10, None)
    assert run.status == "lift_off" and run.t_final == 0.0 and len(run.steps) == 0
