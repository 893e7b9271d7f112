"""Basins of attraction: the starts, and the bistability behind Fig 5."""
import numpy as np
import pytest

from crw_sym import Params
from crw_sym.gait.basins import basin, start
from crw_sym.gait.recorded import run_point


def test_the_start_at_phase_zero_with_theta1_d_4_is_eq_27():
    p = Params(f_c=1.9)
    x0, t0 = start(p, 4.0, 0.0)
    assert t0 == 0.0
    np.testing.assert_allclose(x0, p.initial_state(), rtol=0, atol=1e-15)
    x0, t0 = start(p, 3.0, np.pi / 2)
    assert t0 == pytest.approx(0.25 / 1.9) and x0[1] == pytest.approx(p.A_m)
    assert x0[3] == pytest.approx(0.0, abs=1e-15)


def test_at_1_9_Hz_walking_and_falling_starts_interleave():
    """Section 1 and Fig 5: near f_c = 1.9 Hz (Table 1) the outcome depends on the start:
    the 1:1 gait and falling backward coexist."""
    p = Params(f_c=1.9)
    theta = np.linspace(2.0, 6.0, 9)
    b = basin(p, theta, np.linspace(0, 2 * np.pi, 8, endpoint=False), progress=False)
    shares = b.fractions()
    assert set(shares) == {"1:1", "fell_backward"} and min(shares.values()) > 0.2
    eq27 = run_point(p, 100.0, 20, 1e-9)
    assert b.labels[list(theta).index(4.0), 0] == eq27["entrainment"] == "1:1"


def test_a_backward_start_is_refused():
    with pytest.raises(ValueError, match=r"theta1_d = -1.0: must lie in \(0, inf\) rad/s"):
        basin(Params(f_c=1.9), [-1.0, 2.0], [0.0], progress=False)


def test_an_autonomous_drives_basin_starts_the_mass_along_its_phase_and_labels_own_periods():
    """The spring-damper has no forcing phase: the second axis starts the mass at
    L_c = A_m sin(phase), at rest, and a walking run is labelled by its own period; a start
    at which lambda2 < 0 is "no start" (here the slowest start, 1 rad/s, falls back)."""
    spring = Params(drive="spring", k=300.0, c=3.0)
    x0, t0 = start(spring, 4.0, np.pi / 2)
    assert (x0[1], x0[3], t0) == (spring.A_m, 0.0, 0.0)
    b = basin(spring, [1.0, 4.0], [0.0, np.pi / 2], t_transient=30.0, n_steps=8,
              progress=False)
    assert b.labels[1].tolist() == ["1-step", "1-step"]
    assert set(b.labels[0]) <= {"fell_backward", "no start"}
