"""The energy balance of every step (derive/energy.py), on both integration paths: the
kinetic energy just after a step's impact minus that at its start is gravity's work plus
the actuator's work minus the impact loss, to 1e-10 J at rtol = atol = 1e-12; and the
efficiency fields of the step record against the dense samples of the same run."""
import dataclasses

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.core import kernel
from crw_sym.core.params import PROTOTYPE

WALKERS = {"Table 1, f_c = 2.5 Hz": Params(f_c=2.5), "Table 1, f_c = 5 Hz": Params(f_c=5.0),
           "prototype, f_c = 3 Hz": dataclasses.replace(PROTOTYPE, f_c=3.0),
           "spring-damper": Params(drive="spring", k=300.0, c=3.0),
           "phase reset": Params(f_c=2.5, drive="phase_reset", phase_0=-1.0)}
#: Each walker's start: an impact at t0 [s] with theta1_d [rad/s] after it, the mass on L_d
#: (Eq 27 at t0 = 0; at 5 Hz Eq 27 lifts off in its second step, this start walks).
STARTS = {"Table 1, f_c = 2.5 Hz": (0.0, 4.0), "Table 1, f_c = 5 Hz": (0.1, 4.0),
          "prototype, f_c = 3 Hz": (0.0, 4.0), "spring-damper": (0.0, 4.0),
          "phase reset": (0.0, 4.0)}
#: The tracking drive's walkers, which run on either path (the others on the general one).
TRACKING = [w for w in WALKERS if WALKERS[w].drive == "tracking"]
PATHS = {"fast": True, "general": False}


def start_of(walker):
    params, (t0, theta1_d) = WALKERS[walker], STARTS[walker]
    return params.state_after_impact(params.on_desired(theta1_d, t0))


def run_of(walker, exact_tracking=True, duration=4.0, **options):
    params, (x0, t0) = WALKERS[walker], start_of(walker)
    return simulate(params, t0 + duration, x0=x0, t0=t0, rtol=1e-12, atol=1e-12,
                    exact_tracking=exact_tracking, efficiency=True, **options)


def kinetic(params, x):
    return kernel.energy_parts(params.kernel_array(), np.asarray(x, dtype=float))[0]


def balance_residuals(walker, exact_tracking):
    """T(after each impact) - T(start) - (gravity_work + work - impact_loss), per step."""
    run = run_of(walker, exact_tracking)
    params, s = run.params, run.steps
    assert run.success and len(s) >= 6
    after = np.array([kinetic(params, (params.theta1_plus, L_c, th_d, L_c_d)) for L_c, th_d, L_c_d
                      in zip(s["L_c_impact"], s["theta1_d_plus"], s["L_c_d_plus"])])
    start = np.concatenate([[kinetic(params, start_of(walker)[0])], after[:-1]])
    return after - start - (s["gravity_work"] + s["work"] - s["impact_loss"]), s


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("walker", WALKERS)
def test_each_step_balances_kinetic_energy_gravity_work_and_impact_loss(walker, path):
    residual, s = balance_residuals(walker, PATHS[path])
    assert np.max(np.abs(residual)) < 1e-10
    assert np.all(s["impact_loss"] > 0)
    assert np.all(np.abs(s["work"]) > 1e-3)       # the actuator does work: the check has teeth


@pytest.mark.parametrize("walker", TRACKING)
def test_both_paths_measure_the_same_efficiency(walker):
    fast, general = run_of(walker).steps, run_of(walker, exact_tracking=False).steps
    for name in ("work", "work_positive", "work_absolute", "gravity_work", "impact_loss",
                 "u_peak", "L_c_min", "L_c_max", "lambda2_min"):
        np.testing.assert_allclose(fast[name], general[name], rtol=1e-8, atol=1e-9,
                                   err_msg=name)
    for name in ("t_u_peak", "t_L_c_min", "t_L_c_max", "t_lambda2_min"):
        np.testing.assert_allclose(fast[name], general[name], atol=1e-5, err_msg=name)


@pytest.mark.parametrize("path", PATHS)
def test_the_step_record_holds_the_integrals_and_extrema_of_the_dense_samples(path):
    params = Params(f_c=2.5)
    t = np.linspace(0.0, 3.0, 300_001)
    run = simulate(params, 3.0, rtol=1e-12, atol=1e-12, t_samples=t,
                   exact_tracking=PATHS[path], efficiency=True)
    u, L_c, L_c_d, lam = (run.sample(n) for n in ("u", "L_c", "L_c_d", "lambda2"))
    P = u * L_c_d
    for s in run.steps:
        inside = (t > s["t_start"]) & (t < s["t_impact"])
        tt = np.concatenate([[s["t_start"]], t[inside], [s["t_impact"]]])

        def integral(f, tt=tt, inside=inside):
            return np.trapezoid(np.interp(tt, t[inside], f[inside]), tt)

        assert integral(P) == pytest.approx(s["work"], abs=1e-5)
        assert integral(np.maximum(P, 0)) == pytest.approx(s["work_positive"], abs=1e-5)
        assert integral(np.abs(P)) == pytest.approx(s["work_absolute"], abs=1e-5)
        # The located extrema bound every sample and are reached by them.
        assert s["u_peak"] >= np.max(np.abs(u[inside])) - 1e-9
        assert s["L_c_min"] <= np.min(L_c[inside]) + 1e-12
        assert s["L_c_max"] >= np.max(L_c[inside]) - 1e-12
        assert s["lambda2_min"] <= np.min(lam[inside]) + 1e-9
        assert s["t_start"] <= s["t_u_peak"] <= s["t_impact"]


@pytest.mark.parametrize("path", PATHS)
def test_the_located_extrema_are_the_values_at_their_times(path):
    params = Params(f_c=2.5)
    steps = simulate(params, 3.0, rtol=1e-12, atol=1e-12, exact_tracking=PATHS[path],
                     efficiency=True).steps
    for time, column, value in (("t_L_c_min", "L_c", "L_c_min"), ("t_L_c_max", "L_c", "L_c_max"),
                                ("t_lambda2_min", "lambda2", "lambda2_min"),
                                ("t_u_peak", "u", "u_peak")):
        # At an impact instant a sample is the pre-impact state: the step's own start is
        # left to the continuous L_c.
        keep = (steps[time] > steps["t_start"]) | (column == "L_c")
        ts = np.sort(steps[time][keep])
        run = simulate(params, 3.0, rtol=1e-12, atol=1e-12, exact_tracking=PATHS[path],
                       t_samples=ts)
        got = np.abs(run.sample(column)) if column == "u" else run.sample(column)
        order = np.argsort(steps[time][keep])
        np.testing.assert_allclose(got, steps[value][keep][order], rtol=1e-9, atol=1e-9,
                                   err_msg=time)
