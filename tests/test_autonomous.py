"""Autonomous gaits (the spring-damper and phase-reset drives): a fixed point of the return
map in (L_c, theta1_d, L_c_d) with free period, found by Newton; the map's time column is
(0, 0, 0, 1), its 3 multipliers those of the 3 x 3 block, against finite differences and
against the simulation it attracts."""
import numpy as np
import pytest

from crw_sym import Params, find_gait, simulate
from crw_sym.core.descriptors import step_length
from crw_sym.gait.orbits import autonomous_residual, return_map

DRIVES = {"spring-damper": Params(drive="spring", k=300.0, c=3.0),
          "phase reset": Params(f_c=2.5, drive="phase_reset", phase_0=-1.0)}


@pytest.fixture(scope="module", params=DRIVES)
def gait(request):
    return find_gait(DRIVES[request.param])


def test_the_gait_is_a_fixed_point_with_its_measured_period(gait):
    assert gait.residual < 1e-11 and gait.z[3] == 0.0 and len(gait.multipliers) == 3
    zn = return_map(gait.params, gait.z, jacobian=False)
    np.testing.assert_allclose(zn[:3], gait.z[:3], atol=1e-10)
    assert gait.period == pytest.approx(zn[3], rel=1e-12)
    assert gait.speed == pytest.approx(step_length(gait.params) / gait.period)
    assert gait.f_w == pytest.approx(1 / gait.period)


def test_its_phases_are_measured_over_its_own_steps(gait):
    psi = gait.psi()
    assert len(psi) >= 1 and all(np.isfinite(psi))


def test_the_simulation_settles_on_the_gait(gait):
    run = simulate(gait.params, 40.0, rtol=1e-12, atol=1e-12)
    assert run.T[-1] == pytest.approx(gait.period, rel=1e-9)
    np.testing.assert_allclose(run.z_after_impact()[:3], gait.z[:3], atol=1e-8)
    assert gait.stable


def test_the_time_drops_out_of_the_return_map(gait):
    _, J = return_map(gait.params, gait.z)
    np.testing.assert_allclose(J[:, 3], [0, 0, 0, 1], atol=1e-9)
    later = return_map(gait.params, gait.z + [0, 0, 0, 0.123], jacobian=False)
    np.testing.assert_allclose(later[:3], return_map(gait.params, gait.z, jacobian=False)[:3],
                               atol=1e-12)


def test_the_multipliers_are_those_of_the_finite_difference_jacobian(gait):
    h, y = 1e-6, gait.z[:3]
    columns = []
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        plus = autonomous_residual(gait.params, y + e, 1)[0] + y + e
        minus = autonomous_residual(gait.params, y - e, 1)[0] + y - e
        columns.append((plus - minus) / (2 * h))
    mu = np.linalg.eigvals(np.column_stack(columns))
    np.testing.assert_allclose(np.sort_complex(mu), np.sort_complex(gait.multipliers),
                               atol=1e-6)


def test_a_two_step_autonomous_gait_repeats_the_one_step_gait(gait):
    double = find_gait(gait.params, n=2, seed=gait.z)
    assert double.period == pytest.approx(2 * gait.period, rel=1e-10)
    np.testing.assert_allclose(np.sort(np.abs(double.multipliers)),
                               np.sort(np.abs(gait.multipliers) ** 2), atol=1e-8)


@pytest.mark.parametrize("drive, parameter, stop", [("spring-damper", "k", 320.0),
                                                    ("phase reset", "phase_0", -0.9)])
def test_continuation_follows_an_autonomous_gait(drive, parameter, stop):
    from dataclasses import replace

    from crw_sym.gait.continuation import continue_gait
    gait = find_gait(DRIVES[drive])
    branch = continue_gait(gait, parameter, stop=stop, h=0.05, h_max=2.0, max_points=40)
    last = branch.points[-1]
    assert last.kind == "regular" and len(last.multipliers) == 3
    start = getattr(gait.params, parameter)
    assert (last.value - stop) * (stop - start) >= 0           # it reached stop
    again = find_gait(replace(gait.params, **{parameter: last.value}), seed=last.z)
    np.testing.assert_allclose(again.z, last.z, atol=1e-9)
    np.testing.assert_allclose(np.sort(np.abs(again.multipliers)),
                               np.sort(np.abs(last.multipliers)), atol=1e-8)
