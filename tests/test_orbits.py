"""Periodic gaits as fixed points of the return map: Jacobian, Newton, stability, folds."""
import itertools
import math

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.gait.continuation import continue_gait
from crw_sym.gait.orbits import GaitError, find_gait, return_map, volume_contraction
from crw_sym.gait.recorded import run_point


@pytest.fixture(scope="module")
def gait_3hz():
    return find_gait(Params(f_c=3.0))


@pytest.fixture(scope="module")
def isola():
    """The 1:1 gaits of m_c = 0.1 kg at phi = 0.07, continued in f_c from 1.6 Hz."""
    gait = find_gait(Params(f_c=1.6, m_c=0.1))
    return gait, continue_gait(gait, "f_c", stop=2.2, max_points=150)


def finite_differences(params, z, n=1):
    steps = np.array([1e-7, 1e-6, 1e-6, 1e-7])
    cols = []
    for j, h in enumerate(steps):
        dz = np.zeros(4)
        dz[j] = h
        cols.append((return_map(params, z + dz, n, jacobian=False)
                     - return_map(params, z - dz, n, jacobian=False)) / (2 * h))
    return np.array(cols).T


@pytest.mark.parametrize("n", [1, 3])
def test_the_variational_jacobian_agrees_with_finite_differences(gait_3hz, n):
    z = gait_3hz.z + np.array([1e-3, 0.05, -0.02, 0.01])      # off the fixed point
    _, J = return_map(gait_3hz.params, z, n)
    np.testing.assert_allclose(J, finite_differences(gait_3hz.params, z, n), rtol=0,
                               atol=2e-5 * np.abs(J).max())


def test_the_plain_rimless_wheel_has_its_closed_form_fixed_point_and_multiplier():
    """m_c -> 0: theta1_d+ = cot(2 alpha) sqrt(4 (g/L) sin(alpha) sin(phi)) is a fixed
    point, with multiplier cos^2(2 alpha) = R^2 (the wheel loses R at each impact); the
    forcing phase is neutral (multiplier 1) since the mass no longer acts on the wheel."""
    p = Params(m_c=1e-9, f_c=3.0)
    a = p.alpha
    omega = math.sqrt(4 * p.g / p.L * math.sin(a) * math.sin(p.phi)) / math.tan(2 * a)
    z = np.array([0.0, omega, 0.0, 0.0])
    zn, J = return_map(p, z)
    assert zn[1] == pytest.approx(omega, rel=1e-8)
    assert J[1, 1] == pytest.approx(math.cos(2 * a) ** 2, rel=1e-6)
    assert J[3, 3] == pytest.approx(1.0, abs=1e-9) and abs(J[1, 3]) < 1e-6


def test_newton_converges_quadratically_and_the_gait_repeats(gait_3hz):
    g = gait_3hz
    r = g.residuals
    assert r[-1] < 1e-11 and len(r) <= 5
    for a, b in itertools.pairwise(r):
        if a < 1e-3:
            assert b < 10 * a * a + 1e-12                     # quadratic
    assert (g.n, g.m, g.f_w) == (1, 1, 3.0) and g.stable
    p = g.params
    x0, t0 = p.state_after_impact(g.z)
    run = simulate(p, t0 + 10 * g.period + 1e-3, x0=x0, t0=t0, rtol=1e-13, atol=1e-13,
                   exact_tracking=False)
    s = run.steps
    np.testing.assert_allclose(np.diff(s["t_impact"]), 1 / 3.0, rtol=0, atol=1e-10)
    np.testing.assert_allclose(s["theta1_d_plus"], g.z[1], rtol=0, atol=1e-10)
    np.testing.assert_allclose(s["L_c_d_plus"], g.z[2], rtol=0, atol=1e-10)


def test_newton_reports_failure_where_there_is_no_gait():
    """m_c = 0.1 kg, f_c = 2.0 Hz lies outside the 1:1 window: no 1:1 gait to find."""
    with pytest.raises(GaitError, match=r"Newton for the 1:1 gait at f_c = 2 Hz, m_c = 0.1 kg "
                       r"failed after \d+ evaluations \(\|F\| .*\)") as e:
        find_gait(Params(f_c=2.0, m_c=0.1))
    assert len(str(e.value)) < 200 and "np.float64" not in str(e.value)


def distance_after(gait, z0, periods):
    p = gait.params
    x0, t0 = p.state_after_impact(z0)
    run = simulate(p, t0 + periods * gait.period + 1e-3, x0=x0, t0=t0, rtol=1e-12, atol=1e-12,
                   exact_tracking=False, max_steps=periods * gait.n)
    s = run.steps[-1]
    return abs(s["theta1_d_plus"] - gait.z[1]) + abs(
        (s["t_impact"] - gait.z[3] + 0.5 * gait.period) % gait.period - 0.5 * gait.period)


def test_stable_gaits_attract_and_unstable_ones_repel(isola):
    gait, branch = isola
    kick = np.array([0.0, 1e-4, 0.0, 0.0])
    assert gait.stable and distance_after(gait, gait.z + kick, 60) < 1e-8
    unstable = [q for q in branch.points if not q.stable and abs(q.value - 1.6) < 0.05]
    q = unstable[0]
    assert max(abs(q.multipliers)) > 1.05
    repelling = find_gait(Params(f_c=q.value, m_c=0.1), seed=q.z)
    assert not repelling.stable
    assert distance_after(repelling, repelling.z + 1e-6 * kick / 1e-4, 30) > 1e-3


def test_the_folds_of_the_isola_bound_the_entrainment_window_of_a_fine_sweep(isola):
    """Section 4.2: for m_c = 0.1 kg the 1:1 entrainment is broken around 1.8 Hz. The
    continuation finds the window's edges as two folds (a multiplier at +1)."""
    _, branch = isola
    folds = sorted(q.value for q in branch.points if q.kind == "fold")
    assert len(folds) == 2 and branch.points[-1].kind.startswith("end: the branch closed")
    for value in folds:
        q = next(q for q in branch.points if q.value == value)
        assert np.min(np.abs(q.multipliers - 1.0)) < 1e-6
    low, high = folds

    def entrained(f_c):
        return run_point(Params(m_c=0.1, f_c=f_c), 100.0, 20, 1e-10)["entrainment"] == "1:1"
    assert entrained(high - 0.002) and not entrained(high + 0.002)
    assert not entrained(low - 0.002) and entrained(low + 0.01)


def test_the_1_to_2_gait_period_doubles_near_3_Hz_and_the_branch_switches():
    """Section 4.2: for m_c = 0.1 kg the 1:2 entrainment holds for f_c > 3.0 Hz. Followed
    down in f_c, the 1:2 gait loses stability at a period doubling (a multiplier at -1)
    near 3.05 Hz; the 2:4 gait born there is found and continued."""
    from crw_sym.gait.continuation import switch_at_period_doubling
    p = Params(f_c=3.5, m_c=0.1)
    g = find_gait(p, 1, 2)
    assert g.stable
    branch = continue_gait(g, "f_c", stop=2.95, max_points=120)
    pds = [q for q in branch.points if q.kind == "period_doubling"]
    assert len(pds) == 1 and 3.0 < pds[0].value < 3.1
    assert np.min(np.abs(pds[0].multipliers + 1.0)) < 1e-6
    doubled = switch_at_period_doubling(pds[0], p, "f_c", 1, 2)
    assert (doubled.n, doubled.m) == (2, 4) and doubled.residual < 1e-9
    assert abs(doubled.params.f_c - pds[0].value) < 1e-3
    # the two steps of the doubled gait differ: it is not the 1:2 gait counted twice
    z1 = return_map(doubled.params, doubled.z, 1, jacobian=False)
    assert np.linalg.norm(z1[:3] - doubled.z[:3]) > 1e-5


def test_bad_continuation_settings_are_refused(gait_3hz):
    with pytest.raises(ValueError, match=r"h = 0.0: must lie in \(0, inf\)"):
        continue_gait(gait_3hz, "f_c", stop=4.0, h=0.0)
    with pytest.raises(ValueError, match=r"h = 0.1: must satisfy 0 < h_min = 1e-06 <= h <="):
        continue_gait(gait_3hz, "f_c", stop=4.0, h=0.1)
    with pytest.raises(ValueError, match=r"parameter = 'L': must be one of"):
        continue_gait(gait_3hz, "L", stop=0.2)
    with pytest.raises(ValueError, match=r"n = 0: must be an integer in \[1, inf\)"):
        find_gait(Params(f_c=3.0), n=0)


def test_the_return_map_is_the_simulation_and_reports_a_step_too_long(gait_3hz, monkeypatch):
    """P runs on the simulation's own engine (crw_run): P^3 of a point off the gait
    lands where simulate() does; and a step longer than LONGEST_STEP is its own status."""
    from crw_sym.gait import orbits
    g = gait_3hz
    p = g.params
    z0 = g.z + np.array([1e-3, 0.05, 0.01, 0.0])
    z3 = return_map(p, z0, 3, jacobian=False)
    x0, t0 = p.state_after_impact(z0)
    run = simulate(p, t0 + 2.0, x0=x0, t0=t0, rtol=1e-12, atol=1e-12, exact_tracking=False,
                   max_steps=3)
    np.testing.assert_allclose(z3, run.z_after_impact(), rtol=0, atol=1e-9)
    monkeypatch.setattr(orbits, "LONGEST_STEP", 0.01)
    with pytest.raises(GaitError, match=r"a step longer than 0.01 s after 0 of 1 impacts"):
        return_map(p, g.z, 1)


@pytest.mark.parametrize("f_c, m_c, m", [(3.0, 1.0, 1), (2.5, 0.5, 1), (3.0, 2.0, 1),
                                         (3.5, 0.1, 2)])
def test_det_dP_is_R_squared_per_step_times_the_tracking_errors_contraction(f_c, m_c, m):
    """derive/volume.py: |det dP^n| = R^(2n) exp(-K_D m / f_c), about 1e-15 per step; the
    dominant pair of multipliers takes close to cos^2(2 alpha), not R^2, and the pair
    near exp(-K_D T) the rest."""
    gait = find_gait(Params(f_c=f_c, m_c=m_c), 1, m)
    mu = np.abs(gait.multipliers)
    assert np.prod(mu) == pytest.approx(volume_contraction(gait.params, 1, m), rel=0.02)
    assert mu[0] * mu[1] == pytest.approx(math.cos(2 * gait.params.alpha) ** 2, rel=0.02)
    R2 = volume_contraction(gait.params, 1, 0)             # no forcing period: R^2 alone
    assert abs(mu[0] * mu[1] - R2) > 5 * abs(mu[0] * mu[1] - 0.5)


def test_a_branch_started_at_its_parameter_s_range_end_differences_inside_the_range(gait_3hz):
    """k = 0, the tracking drive's default, is the low end of k's range: dF/dk is taken
    one-sided there (the central difference stepped to k = -1e-6 and the continuation
    ended on that internal step's refusal), and the branch goes on into k > 0."""
    branch = continue_gait(gait_3hz, "k", stop=5.0, max_points=6)
    values = [p.value for p in branch.points]
    assert len(values) == 6 and values[0] == 0.0 and all(v > 0 for v in values[1:])
