"""The other drives of the wobbling mass (Params.drive): the spring and damper in the rail
(the passive wobbling mass) and the phase-reset tracking, each with an exact check, and
their parameters' validation."""
import math

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.core import kernel


def spring_energy(params, x):
    """E of derive/energy.py plus the spring's potential k (L_c - L_0)^2 / 2 [J]."""
    return kernel.energy(params.kernel_array(), x) + params.k * (x[1] - params.L_0) ** 2 / 2


def test_an_undamped_spring_conserves_energy_until_the_first_impact():
    params = Params(drive="spring", k=400.0, c=0.0, L_0=0.01)
    x0 = params.state_after_impact(np.array([0.02, 2.0, 0.3, 0.0]))[0]
    t = np.linspace(0.0, 0.1, 201)
    run = simulate(params, 0.1, x0=x0, rtol=1e-12, atol=1e-12, t_samples=t)
    assert run.status == "walking" and len(run.steps) == 0 and run.n_steps == 0
    x = np.column_stack([run.sample(n) for n in ("theta1", "L_c", "theta1_d", "L_c_d")])
    E = np.array([spring_energy(params, xi) for xi in x])
    assert np.ptp(x[:, 1]) > 0.01                    # the mass does swing on its spring
    assert np.max(np.abs(E - E[0])) < 1e-10 * abs(E[0])
    u = run.sample("u")
    np.testing.assert_allclose(u, -params.k * (x[:, 1] - params.L_0), rtol=1e-12, atol=1e-12)


def test_the_spring_walks_and_its_damper_only_takes_energy():
    params = Params(drive="spring", k=300.0, c=3.0)
    x0 = params.initial_state()
    run = simulate(params, 20.0, rtol=1e-12, atol=1e-12, efficiency=True)
    assert run.status == "walking" and len(run.steps) > 20
    s = run.steps
    # Per step the actuator's work is the spring's potential given back less the damper's
    # loss, c times the integral of L_c_d^2 > 0.
    L_c = np.concatenate([[x0[1]], s["L_c_impact"]])
    spring = params.k * (L_c - params.L_0) ** 2 / 2
    damper = s["work"] + np.diff(spring)
    assert np.all(damper < 0)
    assert np.all(s["work_absolute"] > -damper)


def phase_reset_run(phase_0, t_samples=None):
    params = Params(f_c=2.5, drive="phase_reset", phase_0=phase_0)
    return simulate(params, 5.0, rtol=1e-12, atol=1e-12, t_samples=t_samples)


@pytest.mark.parametrize("phase_0", [-1.0, 3.0])
def test_phase_reset_restarts_L_d_at_every_impact_and_at_the_start(phase_0):
    run = phase_reset_run(phase_0)
    assert run.status == "walking" and len(run.steps) > 10
    delay = 1e-9                # a sample at an impact instant is the pre-impact state
    ts = np.concatenate([[0.0], run.steps["t_impact"] + delay])
    sampled = phase_reset_run(phase_0, ts[ts <= 5.0])
    L_d = sampled.sample("e") + sampled.sample("L_c")
    A_m, f_c = sampled.params.A_m, sampled.params.f_c
    expected = A_m * np.sin(phase_0 + 2 * np.pi * f_c * np.where(ts[ts <= 5.0] > 0, delay, 0))
    np.testing.assert_allclose(L_d, expected, rtol=0, atol=1e-15)


def test_phase_reset_at_phase_0_is_not_the_plain_tracking():
    reset = simulate(Params(f_c=1.5, drive="phase_reset"), 30.0)
    plain = simulate(Params(f_c=1.5), 30.0, exact_tracking=False)
    assert reset.steps["t_impact"][0] == pytest.approx(plain.steps["t_impact"][0], abs=1e-12)
    n = min(len(reset.steps), len(plain.steps))
    assert n >= 3 and abs(reset.steps["t_impact"][2] - plain.steps["t_impact"][2]) > 1e-3
    # The phase reset settles to its own autonomous period, not one of the forcing's 1/f_c;
    # the plain tracking at this f_c does not walk at all.
    T_reset = np.diff(reset.steps["t_impact"])[-4:]
    assert reset.status == "walking" and plain.status == "fell_backward"
    assert np.ptp(T_reset) < 1e-9 and abs(T_reset[0] * 1.5 - round(T_reset[0] * 1.5)) > 0.1


def test_the_drives_record_only_when_set_and_read_back():
    assert set(Params().record()) & {"drive", "k", "c", "L_0", "phase_0"} == set()
    p = Params(drive="spring", k=10.0, c=1.0, L_0=0.01)
    assert p.record()["drive"] == "spring" and Params(**p.record()) == p


@pytest.mark.parametrize("name, value, match", [
    ("drive", "hydraulic", "drive = 'hydraulic': must be one of"),
    ("k", -1.0, "k"), ("c", -0.5, "c"), ("L_0", 2.0, "L_0"), ("phase_0", 7.0, "phase_0"),
    ("k", math.inf, "k"),
])
def test_the_drives_parameters_are_validated_by_name(name, value, match):
    with pytest.raises(ValueError, match=match):
        Params(**{name: value})


def test_a_drive_must_be_named_by_a_string():
    with pytest.raises(TypeError, match="drive"):
        Params(drive=1)
