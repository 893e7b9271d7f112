"""The Fourier drive (Params.drive = "fourier"): L_d = L_0 + sum_k a_k cos(2 pi k f_c tau) +
b_k sin(2 pi k f_c tau), k = 1..3, tau the time since the last impact, tracked by Eqs
(24)-(25). Its L_d and u against a direct evaluation, the phase reset as its special case,
the located peak of u (whose rate carries L_d's own jerk) against dense samples, the energy
balance of its level-ground gait, the gait itself (design.level_gait), and its sensitivities
against central differences."""
import math

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.core import kernel
from crw_sym.design.level_gait import (
    LEVEL_FASTEST,
    LEVEL_WALKER,
    level_gait,
    limits_over_period,
)
from crw_sym.design.reach import impact_states
from crw_sym.gait.orbits import LONGEST_STEP

lib, ffi = kernel.lib, kernel.ffi
#: A Fourier drive on Table 1's slope that walks (the harmonics of question 5's gait, half).
SLOPE = Params(drive="fourier", f_c=1.8, L_0=0.002, a1=-0.002, a2=0.0035, a3=-0.007,
               b1=0.009, b2=0.0003, b3=-0.007)


def direct_L_d(params, tau):
    """L_d and its first three derivatives in tau, straight from the formula."""
    out = np.zeros((4, np.size(tau)))
    out[0] = params.L_0
    for k in (1, 2, 3):
        w = 2 * math.pi * k * params.f_c
        a, b = getattr(params, f"a{k}"), getattr(params, f"b{k}")
        c, s = np.cos(w * tau), np.sin(w * tau)
        out[0] += a * c + b * s
        out[1] += w * (-a * s + b * c)
        out[2] += -w * w * (a * c + b * s)
        out[3] += -w ** 3 * (-a * s + b * c)
    return out


def samples(run):
    return {n: run.sample(n) for n in ("t", "theta1", "L_c", "theta1_d", "L_c_d", "u", "e")}


def since_impact(t, t_impacts):
    """tau at each t: the time since the last impact before it (or the start, t = 0)."""
    starts = np.concatenate([[0.0], t_impacts])
    return t - starts[np.searchsorted(starts, t, side="right") - 1]


@pytest.fixture(scope="module")
def slope_run():
    run = simulate(SLOPE, 3.0, rtol=1e-12, atol=1e-12)
    assert run.status == "walking" and len(run.steps) > 4
    t = np.linspace(0.0, 3.0, 3001)
    t = t[np.min(np.abs(t[:, None] - run.steps["t_impact"][None, :]), axis=1) > 1e-6]
    return run, simulate(SLOPE, 3.0, rtol=1e-12, atol=1e-12, t_samples=t)


def test_L_d_restarts_at_every_impact_and_u_is_eqs_24_25_of_it(slope_run):
    run, sampled = slope_run
    x = samples(sampled)
    tau = since_impact(x["t"], run.steps["t_impact"])
    L_d, L_d_d, L_d_dd, _ = direct_L_d(SLOPE, tau)
    np.testing.assert_allclose(x["e"] + x["L_c"], L_d, rtol=0, atol=1e-12)
    p = SLOPE.kernel_array()
    for i in range(0, len(tau), 97):
        state = [x["theta1"][i], x["L_c"][i], x["theta1_d"][i], x["L_c_d"][i]]
        AB = kernel.ffi.new("double[2]")
        lib.crw_affine(kernel.ffi.new("double[]", state), p, AB)
        v = (L_d_dd[i] + SLOPE.K_D * (L_d_d[i] - state[3]) + SLOPE.K_P * (L_d[i] - state[1]))
        assert x["u"][i] == pytest.approx((v - AB[1]) / AB[0], rel=1e-10, abs=1e-10)


def test_the_generated_L_d_and_its_jerk_are_the_formula():
    p = SLOPE.kernel_array()
    out = ffi.new("double[4]")
    for tau in (0.0, 0.1, 0.37):
        lib.crw_desired_fourier(tau, p, out)
        np.testing.assert_allclose(list(out), direct_L_d(SLOPE, tau).ravel(), rtol=1e-12,
                                   atol=1e-14)


def test_the_phase_reset_is_its_special_case():
    phase_0, A_m, f_c = -1.0, 0.03, 2.5
    reset = simulate(Params(drive="phase_reset", f_c=f_c, phase_0=phase_0), 4.0,
                     rtol=1e-12, atol=1e-12, efficiency=True)
    fourier = simulate(Params(drive="fourier", f_c=f_c, a1=A_m * math.sin(phase_0),
                              b1=A_m * math.cos(phase_0)), 4.0, rtol=1e-12, atol=1e-12,
                       efficiency=True)
    assert reset.status == fourier.status and len(reset.steps) == len(fourier.steps) > 5
    for name in ("t_impact", "theta1_d_plus", "L_c_impact", "work", "u_peak", "lambda2_min"):
        np.testing.assert_allclose(fourier.steps[name], reset.steps[name], rtol=1e-9,
                                   atol=1e-11)


@pytest.fixture(scope="module")
def gait():
    return level_gait()


def test_the_located_peak_of_u_is_the_dense_samples_own(gait):
    """The kernel locates |u|'s extremum by du/dt, which for this L_d carries its jerk
    (jerk_gains); without it the located peak would miss the sampled one."""
    x0, t0 = gait.params.state_after_impact(gait.z)
    end = t0 + gait.period * (1 + 1e-9)
    s = simulate(gait.params, end, x0=x0, t0=t0, rtol=1e-12, atol=1e-12, efficiency=True).steps
    for k in range(gait.n):
        assert s["t_start"][k] < s["t_u_peak"][k] < s["t_impact"][k]    # an interior peak
        t = np.linspace(s["t_u_peak"][k] - 1e-3, s["t_u_peak"][k] + 1e-3, 20001)
        dense = simulate(gait.params, end, x0=x0, t0=t0, rtol=1e-12, atol=1e-12, t_samples=t)
        u = np.abs(dense.sample("u"))
        assert s["u_peak"][k] >= u.max() - 1e-8
        assert s["u_peak"][k] == pytest.approx(u.max(), rel=1e-9)
        assert s["t_u_peak"][k] == pytest.approx(t[np.argmax(u)], abs=1e-6)


def test_the_level_ground_gait_walks_within_the_machine_s_limits(gait):
    assert gait.params.phi == 0.0 and gait.n == 2
    assert np.max(np.abs(gait.multipliers)) < 0.6              # stable
    assert gait.speed == pytest.approx(0.33358, abs=1e-4)
    assert gait.period == pytest.approx(0.68831, abs=1e-4)
    limits = limits_over_period(gait)
    assert limits["lambda2_min"] > 0.2
    assert limits["u_peak"] < LEVEL_WALKER.u_max
    assert -0.03 < limits["L_c_min"] < limits["L_c_max"] < 0.03
    # 60 s from its z: still on it (the kernel's own limits never end the run)
    x0, t0 = gait.params.state_after_impact(gait.z)
    run = simulate(gait.params, 60.0, x0=x0, t0=t0)
    assert run.status == "walking" and len(run.steps) > 170
    orbit = impact_states(gait, gait.period, fast=False)
    z = run.z_after_impact()
    assert min(np.max(np.abs(z[:3] - o[:3])) for o in orbit) < 1e-7


def test_level_ground_energy_balance(gait):
    """On level ground gravity does no net work over a period: the actuator's work is the
    impact loss; and step by step T(after) - T(before) = gravity's work + work - loss."""
    params = gait.params
    x0, t0 = params.state_after_impact(gait.z)
    run = simulate(params, t0 + 6 * gait.period * (1 + 1e-9), x0=x0, t0=t0, rtol=1e-12,
                   atol=1e-12, efficiency=True)
    s = run.steps
    assert len(s) >= 12
    p = params.kernel_array()

    def T(x):
        return kernel.energy_parts(p, np.asarray(x, dtype=float))[0]
    after = np.array([T((params.theta1_plus, L_c, th, L_c_d)) for L_c, th, L_c_d
                      in zip(s["L_c_impact"], s["theta1_d_plus"], s["L_c_d_plus"])])
    before = np.concatenate([[T(x0)], after[:-1]])
    residual = after - before - (s["gravity_work"] + s["work"] - s["impact_loss"])
    assert np.max(np.abs(residual)) < 1e-10
    assert np.all(s["impact_loss"] > 0) and np.all(s["work"] > 0.1)
    period = s[-2:]
    assert abs(period["gravity_work"].sum()) < 1e-9
    assert period["work"].sum() == pytest.approx(period["impact_loss"].sum(), rel=1e-8)


def test_the_sensitivity_run_lifts_off_where_the_plain_run_does(gait):
    """theta1_d 1e-3 below the level gait's: lambda2 is negative just after the first impact.
    The sensitivity run, crw_run's loop with its event table, ends there with lift_off
    after one impact, at the plain run's time."""
    p = gait.params.kernel_array()
    z = np.array(gait.z, dtype=float) * np.array([1.0, 1.0 - 1e-3, 1.0, 1.0])
    x0, t0 = gait.params.state_after_impact(z)
    plain = kernel.run(p, "fourier", x0, t0, np.inf, t0, 1e-13, 1e-13, 2, None)
    s = kernel.sensitivity(p, "fourier", z, 2, 1e-13, 1e-13, LONGEST_STEP, np.zeros(0))
    assert plain.status == s.status == "lift_off"
    assert plain.n_steps == s.n_done == 1
    assert s.t_final == pytest.approx(plain.t_final, abs=1e-12)
    assert s.t_impact[0] == pytest.approx(plain.steps["t_impact"][0], abs=1e-12)
    assert np.isnan(s.z).all()


def test_the_sensitivities_over_two_steps_are_central_differences(gait):
    """dz_n/d(z0, p) of the Fourier drive from the gait's z, across an intermediate impact,
    against the same run at z0 +- h and p +- h (the coefficients and f_c among them)."""
    names = kernel.SENSITIVITY_PARAMETERS
    index = [kernel.PARAMETER_INDEX[n] for n in names]
    base = np.array(list(gait.params.kernel_array()))

    def run(c, step):
        p, z = base.copy(), np.array(gait.z, dtype=float)
        if c < 4:
            z[c] += step
        else:
            p[index[c - 4]] += step
        r = kernel.sensitivity(ffi.new("double[]", list(p)), "fourier", z, 2, 1e-13, 1e-13,
                               LONGEST_STEP, np.zeros(0))
        return np.concatenate([r.z, r.works])
    s = kernel.sensitivity(ffi.new("double[]", list(base)), "fourier", gait.z, 2, 1e-13,
                           1e-13, LONGEST_STEP, np.zeros(0))
    read = set(kernel.SENSITIVITY_READS["fourier"])
    assert {"a1", "a2", "a3", "b1", "b2", "b3", "L_0", "f_c"} <= read
    for c in range(4 + len(names)):
        if c >= 4 and names[c - 4] not in read:
            continue
        value = abs(gait.z[c]) if c < 4 else abs(base[index[c - 4]])
        # The gait's lambda2 comes close to zero: theta1_d or g 1e-3 lower lifts off (and
        # the sensitivity run ends there, as the plain run does), 1e-4 lower does not.
        h = 1e-4 * max(value, 1e-2) if c < 4 or names[c - 4] not in read or value > 0.05 \
            else 1e-5
        want = ((4 * (run(c, h / 2) - run(c, -h / 2)) / h) - (run(c, h) - run(c, -h)) / (2 * h)) / 3
        got = np.concatenate([s.dz[:, c], s.dworks[:, c]])
        scale = np.abs(np.concatenate([s.z, s.works])) / max(value, 1e-2)
        assert np.all(np.abs(got - want) <= 1e-5 * np.maximum(np.abs(want), scale)), \
            (c, got, want)


def test_question_5_s_level_ground_answer_is_saved_with_its_walker_and_start(tmp_path):
    from crw_sym.design import answers
    from crw_sym.design.questions import level_ground
    found = {"fingerprint": "x", "tables": {}, "level_ground": level_ground()}
    back = answers.load_answers(answers.save_answers(found, tmp_path / "q.json"))
    a = back["level_ground"]
    assert Params(**a["params"]) == LEVEL_FASTEST
    assert Params(**a["found"]["params"]) == LEVEL_WALKER
    assert a["t0"] == 0.0 and a["steps"] == 2 and a["stable"] and a["bound"]["walks"]
    assert a["speed"] == pytest.approx(0.39244, abs=1e-4)
    assert a["found"]["speed"] == pytest.approx(0.33358, abs=1e-4)
    # the margins it was optimised under hold (the multiplier's and lambda2's bind)
    m = a["margins"]
    assert max(a["multiplier_moduli"]) <= m["rho"] + 1e-6
    assert a["lambda2_min"] >= m["lambda2_min"] - 1e-6 and a["u_peak"] <= m["u_peak"]
    assert max(-a["L_c_min"], a["L_c_max"]) <= m["L_c"]
    assert 0.0 <= a["basin_fraction"] <= 1.0
    assert a["found"]["start_up"]["settles"]
    for answer in (a, a["found"]):
        run = simulate(Params(**answer["params"]), answer["t0"] + 30.0, x0=answer["x0"],
                       t0=answer["t0"])
        assert run.status == "walking" and len(run.steps) > 80


def test_a_gait_the_sensitivity_run_cannot_follow_is_no_gait_to_the_design_method(
        gait, monkeypatch):
    """Where the general path lifts off and the fast path does not (a gait at its edge,
    lambda2 grazing 0), gait_sensitivity raises GaitError, and the design method's
    evaluation keeps that as the point's reason: no gait, not a crash of the search."""
    from dataclasses import replace

    from crw_sym import gait_sensitivity
    from crw_sym.design import grid
    from crw_sym.gait.orbits import GaitError
    z = np.array(gait.z, dtype=float) * np.array([1.0, 1.0 - 1e-3, 1.0, 1.0])
    lifted = replace(gait, z=z)
    with pytest.raises(GaitError, match=r"sensitivity run from z = \(.*\): lift_off after"):
        gait_sensitivity(lifted, ["a1"])
    monkeypatch.setattr(grid, "find_gait", lambda *args, **kwargs: lifted)
    point = grid.evaluate(gait.params, ("a1",), [gait.params.a1], (1,), sensitivity=True)
    assert point.gait is None and "lift_off" in point.error
