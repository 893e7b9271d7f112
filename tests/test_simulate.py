"""Params and simulate(): validation, statuses, and the paper's claims on one run."""
import dataclasses
import itertools
import math
import re
import sys

import numpy as np
import pytest

from crw_sym import Params, simulate
from crw_sym.core import kernel


def test_defaults_are_table_1():
    p = Params()
    assert (p.m1, p.m3, p.m_c, p.L, p.L3, p.phi, p.A_m, p.K_D, p.K_P) == \
        (1.0, 1.0, 1.0, 0.15, 0.20, 0.07, 0.03, 100.0, 2500.0)
    assert p.m_w == 3.0 and 2 * p.alpha == pytest.approx(math.pi / 4)
    assert p.g == 9.81          # not in Table 1: standard gravity to the paper's precision
    np.testing.assert_allclose(Params(f_c=3.0).initial_state(),
                               [0.07 - math.pi / 8, 0.0, 4.0, 2 * math.pi * 3.0 * 0.03])


def test_params_are_immutable():
    with pytest.raises(dataclasses.FrozenInstanceError):
        Params().m_c = 2.0


@pytest.mark.parametrize("field, value, message", [
    ("m_c", 0.0, r"m_c = 0.0: must lie in \(0, 1000\] kg"),
    ("m1", -1.0, r"m1 = -1.0: must lie in \(0, 1000\] kg"),
    ("L", float("nan"), "L = nan: must be finite"),
    ("L3", "0.2", "L3 = '0.2': must be a real number"),
    ("m_c", True, "m_c = True: must be a real number"),
    ("f_c", -0.5, r"f_c = -0.5: must lie in \[0, 100\] Hz"),
    ("f_c", 1e6, r"f_c = 1000000.0: must lie in \[0, 100\] Hz"),
    ("A_m", 1e6, r"A_m = 1000000.0: must lie in \[0, 1\] m"),
    ("K_P", -1.0, r"K_P = -1.0: must lie in \[0, 1e\+06\] 1/s\^2"),
    ("phi", 0.4, r"phi = 0.4: must satisfy \|phi\| < alpha"),
    ("legs", 2, r"legs = 2: must be an integer in \[3, 360\]"),
    ("legs", 10**30, r"legs = 10+: must be an integer in \[3, 360\]"),
    ("legs", 8.0, "legs = 8.0: must be an integer"),
    ("L_rail", 0.0, r"L_rail = 0.0: must lie in \(0, inf\] m"),
    ("u_max", float("nan"), r"u_max = nan: must be a number"),
    ("u_max", True, r"u_max = True: must be a real number"),
])
def test_invalid_parameters_name_themselves_and_the_allowed_range(field, value, message):
    with pytest.raises((ValueError, TypeError), match=message):
        Params(**{field: value})


@pytest.mark.parametrize("kwargs, message", [
    ({"t_end": 0.0}, r"t_end = 0.0: must lie in \(0, inf\) s"),
    ({"t_end": 1.0, "rtol": 0.0}, r"rtol = 0.0: must lie in \[1e-14, 1\)"),
    ({"t_end": 1.0, "max_steps": 0}, r"max_steps = 0: must be an integer in \[1, inf\)"),
    ({"t_end": 1.0, "x0": [0.0, 0.0]}, "x0 = .*: must be 4 finite numbers"),
])
def test_bad_simulate_arguments_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        simulate(Params(f_c=3.0), **kwargs)


def test_entrained_gait_at_3_hz_has_the_forcing_period_and_loses_R_at_each_impact():
    """Fig 4: at f_c = 3.0 Hz the step period locks to 1/f_c; Eq (22) at every impact."""
    p = Params(f_c=3.0)
    run = simulate(p, 30.0)
    assert run.status == "walking"
    np.testing.assert_allclose(run.T[-20:], 1 / 3.0, atol=1e-8)
    c2 = math.cos(p.alpha) ** 2
    R = (math.cos(2 * p.alpha) + p.beta * c2) / (1 + p.beta * c2)
    s = run.steps
    np.testing.assert_allclose(s["theta1_d_plus"] / s["theta1_d_minus"], R, rtol=1e-12)
    assert np.all(s["L_c_d_plus"] > s["L_c_d_minus"])           # Eq (20), Section 2.2
    assert np.all((s["t_start"] < s["t_w"]) & (s["t_w"] < s["t_impact"]))
    assert np.all(s["lambda2_min"] > 0)


def test_both_mid_stance_instants_are_where_theta1_crosses_their_angles():
    """Section 4.1's two readings (derive/mid_stance.py): theta1 = 0 at t_w_vertical, the
    body CoM highest, before theta1 = phi at t_w, the CoM farthest from the floor."""
    p = Params(f_c=3.0)
    s = simulate(p, 5.0).steps[1:]
    for t_w, theta1_w in (("t_w_vertical", 0.0), ("t_w", p.phi)):
        theta1 = simulate(p, 5.0, t_samples=s[t_w]).sample("theta1")
        np.testing.assert_allclose(theta1, theta1_w, atol=1e-9)
    assert np.all((s["t_start"] < s["t_w_vertical"]) & (s["t_w_vertical"] < s["t_w"]))


def test_step_limit_and_falling_backward_are_reported():
    p = Params(f_c=3.0)
    assert simulate(p, 20.0, max_steps=5).status == "step_limit"
    weak = simulate(p, 5.0, x0=[p.phi - p.alpha, 0.0, 1.0, 2 * math.pi * 3.0 * p.A_m])
    assert weak.status == "fell_backward" and len(weak.steps) == 0
    assert weak.x_final[0] == pytest.approx(p.phi - p.alpha, abs=1e-9)


def test_passive_walker_conserves_energy_between_impacts():
    """u = 0: dE/dt = u L_c-dot = 0 (derive/analysis.py), so E after one impact equals E
    before the next; each impact loses energy (R < 1)."""
    from crw_sym.core.kernel import energy
    p = Params(phi=0.1)
    run = simulate(p, 1.5, control=False, rtol=1e-12, atol=1e-12)
    s = run.steps
    assert len(s) >= 3

    def E(theta1, L_c, theta1_d, L_c_d):
        return energy(p.kernel_array(), np.array([theta1, L_c, theta1_d, L_c_d]))

    for a, b in itertools.pairwise(s):
        after = E(p.phi - p.alpha, a["L_c_impact"], a["theta1_d_plus"], a["L_c_d_plus"])
        before = E(p.phi + p.alpha, b["L_c_impact"], b["theta1_d_minus"], b["L_c_d_minus"])
        assert before == pytest.approx(after, rel=1e-9, abs=1e-9)
    # E is measured from the stance tip, which drops by 2 L sin(alpha) sin(phi) at the
    # exchange: with that offset restored, what remains is the kinetic energy lost.
    offset = (p.m_w + p.m_c) * p.g * p.L * (math.cos(p.phi - p.alpha) - math.cos(p.phi + p.alpha))
    for k in s:
        lost = (E(p.phi + p.alpha, k["L_c_impact"], k["theta1_d_minus"], k["L_c_d_minus"])
                - E(p.phi - p.alpha, k["L_c_impact"], k["theta1_d_plus"], k["L_c_d_plus"])
                + offset)
        assert lost > 0


@pytest.mark.parametrize("m_c", [1e-5, 1e-7])
def test_vanishing_wobbling_mass_gives_the_plain_rimless_wheel(m_c):
    """m_c -> 0: the steady post-impact rate approaches the closed form
    omega* = cot(2 alpha) sqrt(4 (g/L) sin(alpha) sin(phi)), the error shrinking like m_c."""
    p = Params(m_c=m_c, f_c=3.0)
    run = simulate(p, 40.0)
    omega = math.sqrt(4 * p.g / p.L * math.sin(p.alpha) * math.sin(p.phi)) / math.tan(2 * p.alpha)
    assert run.status == "walking"
    assert abs(run.steps["theta1_d_plus"][-1] / omega - 1) < 1e3 * m_c


def test_simulate_many_gives_the_same_bits_whatever_the_number_of_workers():
    from crw_sym import simulate_many
    points = [Params(f_c=f) for f in np.arange(0.5, 4.01, 0.5)]
    one = simulate_many(points, 20.0, workers=1)
    two = simulate_many(points, 20.0, workers=2)
    for a, b in zip(one, two):
        assert a.status == b.status and a.t_final == b.t_final
        for name in a.steps.dtype.names:      # every field, bit for bit (padding is not data)
            assert a.steps[name].tobytes() == b.steps[name].tobytes(), name


def test_lift_off_is_located_where_lambda2_reaches_zero():
    """From Eq (27) at f_c = 5.0 Hz (m_c = 1) the rear tip's reaction lambda2 hits zero."""
    run = simulate(Params(f_c=5.0), 5.0, rtol=1e-12, atol=1e-12)
    assert run.status == "lift_off"
    t = np.array([run.t_final - 1e-6, run.t_final])
    probe = simulate(Params(f_c=5.0), run.t_final, rtol=1e-12, atol=1e-12, t_samples=t)
    lam = probe.sample("lambda2")
    assert lam[0] > 0 and abs(lam[1]) < 1e-6


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_a_non_finite_state_is_reported_not_propagated(exact):
    """L_c-dot = 1e306 drives the tracking error's acceleration past the largest double.
    simulate() refuses such a start (lambda2 is not a number there), so the kernel is
    given it directly."""
    p = Params(f_c=3.0)
    x0 = np.array([p.phi - p.alpha, 0.0, 1.0, 1e306])
    with pytest.raises(ValueError, match="lambda2 = nan"):
        simulate(p, 5.0, x0=x0, exact_tracking=exact)
    run = kernel.run(p.kernel_array(), "tracking_exact" if exact else "tracking", x0, 0.0, 5.0,
                     0.0, 1e-10, 1e-10, 100, None)
    assert run.status == "non_finite" and len(run.steps) == 0 and run.t_final == 0.0


def test_a_run_with_more_steps_than_first_made_room_for_is_whole(monkeypatch):
    module = sys.modules["crw_sym.core.simulate"]        # the name is shadowed by the function
    p = Params(f_c=3.0)
    whole = simulate(p, 10.0)
    monkeypatch.setattr(module, "STEPS_PER_SECOND", 0)          # room for 16 steps at first
    again = simulate(p, 10.0)
    assert len(whole.steps) == len(again.steps) == 30 and again.status == "walking"
    for name in whole.steps.dtype.names:          # field by field: the struct has padding
        np.testing.assert_array_equal(whole.steps[name], again.steps[name], err_msg=name)


def test_a_step_size_that_underflows_is_reported():
    """At t = 1e20 s no step above 10 ulp of t is accurate enough: the run stops there."""
    p = Params(f_c=3.0)
    run = simulate(p, 1e20 + 1e5, t0=1e20)
    assert run.status == "step_underflow" and run.t_final == 1e20 and len(run.steps) == 0
    np.testing.assert_array_equal(run.x_final, p.initial_state())


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_lambda2_min_is_the_minimum_over_the_whole_step(exact):
    """lambda2_min is located (a minimum of lambda2 is an event), not the smallest value
    at the integrator's step ends: a grid of 1e-4 s never finds less, and comes within
    the grid's own error (lambda2'' dt^2 / 8) of it. The grid holds the impact times
    too (the pre-impact value), from a first run: the kernel is deterministic."""
    impacts = simulate(Params(f_c=3.0), 10.0, exact_tracking=exact).steps["t_impact"]
    t = np.union1d(np.linspace(0.0, 10.0, 100_001), impacts)
    run = simulate(Params(f_c=3.0), 10.0, exact_tracking=exact, t_samples=t)
    np.testing.assert_array_equal(run.steps["t_impact"], impacts)
    lam = run.sample("lambda2")
    for step in run.steps:
        inside = (t > step["t_start"]) & (t <= step["t_impact"])
        assert lam[inside].min() >= step["lambda2_min"] - 1e-9
        assert lam[inside].min() <= step["lambda2_min"] + 1e-3


def test_lift_off_is_the_first_zero_of_lambda2():
    """Every sample before the reported lift-off has lambda2 > 0, so no dip of lambda2
    below zero inside an integrator step was passed over."""
    run = simulate(Params(f_c=5.0), 5.0)
    assert run.status == "lift_off"
    t = np.linspace(0.0, run.t_final, 200_001)[:-1]
    probe = simulate(Params(f_c=5.0), run.t_final, t_samples=t)
    assert np.all(probe.sample("lambda2") > 0)


def test_a_grazing_touch_of_the_impact_guard_inside_one_step_is_an_impact():
    """m_c = 5 kg, f_c = 5 Hz, A_m = 15.2 mm on the slope phi = -0.05 (the only kind of
    slope where v can pull theta1 back at the guard with the rear tip still on the
    ground, lambda2 >= 0: that needs tan(alpha) > tan(phi + alpha)), from just below
    phi + alpha at t0 = 0.15 s, where v of Eq (25) is at its peak (theta1-ddot of the
    zero dynamics about -2 rad/s^2): theta1 passes the guard by about 1e-6 rad for
    about 2 ms, inside one step of either integrator. The extremum of theta1 is an
    event, so the touch is found: the first impact is in that window, at the same
    instant on both paths."""
    p = Params(m_c=5.0, f_c=5.0, A_m=0.0152, phi=-0.05)
    x0 = [p.phi + p.alpha - 1e-5, -p.A_m, 0.0066, 0.0]
    fast, general = (simulate(p, 0.4, x0=x0, t0=0.15, exact_tracking=e).steps["t_impact"][0]
                     for e in (True, False))
    assert 0.1507 < fast < 0.1530 and abs(fast - general) < 1e-9


def test_a_run_reads_like_solve_ivps_result():
    """A short repr, success and message; entrainment and descriptors as attributes."""
    walked = simulate(Params(f_c=3.0), 130.0, t_record=100.0, max_steps=20)
    assert repr(walked) == (f"Run(status='step_limit', steps=20, t_final={walked.t_final!r}, "
                            "entrainment='1:1')")
    assert walked.success and walked.message == "recorded max_steps steps before t_end"
    assert (walked.entrainment.n, walked.entrainment.m) == (1, 1)
    np.testing.assert_allclose(walked.describe()["f_w"], 3.0, rtol=1e-7)
    p = Params(f_c=3.0)
    fell = simulate(p, 5.0, x0=[p.phi - p.alpha, 0.0, 1.0, 2 * math.pi * 3.0 * p.A_m])
    assert fell.status == "fell_backward" and not fell.success
    assert fell.message.startswith("fell backward") and len(repr(fell)) < 120


def test_the_desired_trajectory_is_eq_26_and_starts_eq_27():
    p = Params(f_c=2.5, A_m=0.02)
    t = 0.13
    w = 2 * math.pi * 2.5
    np.testing.assert_allclose(p.desired(t), [0.02 * math.sin(w * t), 0.02 * w * math.cos(w * t),
                                              -0.02 * w * w * math.sin(w * t)], rtol=1e-14)
    x, t0 = p.state_after_impact(p.on_desired(4.0, t))
    assert t0 == t and x[0] == p.phi - p.alpha and x[2] == 4.0
    np.testing.assert_array_equal(x[[1, 3]], p.desired(t)[:2])


def test_the_samples_have_one_column_per_name():
    """Each column by its name; e is the tracking error L_d - L_c of Eq (26)."""
    p = Params(f_c=3.0)
    t = np.linspace(0.0, 1.0, 11)
    run = simulate(p, 1.0, t_samples=t)
    assert run.samples.shape == (11, len(kernel.SAMPLE_COLUMNS))
    np.testing.assert_array_equal(run.sample("t"), t)
    L_d = np.array([p.desired(tk)[0] for tk in t])
    np.testing.assert_allclose(run.sample("e"), L_d - run.sample("L_c"), rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="name = 'x': must be one of"):
        run.sample("x")
    with pytest.raises(ValueError, match="the run has no samples"):
        simulate(p, 1.0).sample("t")


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
@pytest.mark.parametrize("f_c, m_c", [(3.0, 1.0), (1.06, 2.87), (2.6, 0.1)])
def test_a_run_recorded_from_t_record_has_the_every_step_run_s_records_bit_for_bit(
        exact, f_c, m_c):
    """The markers (t_w both readings, the minima t_c) and the tally are located in the
    recorded steps only: a run that records from t_record gives, field by field to the bit,
    the records of the run that records every step from its first step at or after
    t_record, the same steps made. On the fast path the series are the same too; on the
    general path DOP853 prepares its dense output (three more field evaluations) in fewer
    steps, the transient's."""
    p = Params(f_c=f_c, m_c=m_c)
    every = simulate(p, 25.0, exact_tracking=exact, efficiency=True)
    late = simulate(p, 25.0, t_record=15.0, exact_tracking=exact, efficiency=True)
    kept = every.steps[every.steps["t_start"] >= 15.0]
    assert len(late.steps) == len(kept) > 0 and late.n_steps == every.n_steps
    for name in kept.dtype.names:       # by field: a copy of records leaves their padding
        assert late.steps[name].tobytes() == kept[name].tobytes(), name
    assert (late.status, late.t_final) == (every.status, every.t_final)
    assert late.nfev == every.nfev if exact else late.nfev < every.nfev


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_state_samples_are_the_whole_samples_state_columns_bit_for_bit(exact):
    """A run that samples the state only gives the same state, and the same run: its
    other columns are NaN and refused by name, and the steps are those of the whole."""
    p = Params(f_c=2.5, m_c=0.7)
    t = np.linspace(0.0, 3.0, 3001)
    whole = simulate(p, 3.0, t_samples=t, exact_tracking=exact)
    state = simulate(p, 3.0, t_samples=t, exact_tracking=exact, state_samples=True)
    n = len(kernel.STATE_COLUMNS)
    assert state.sampled == kernel.STATE_COLUMNS and whole.sampled == kernel.SAMPLE_COLUMNS
    assert state.samples[:, :n].tobytes() == whole.samples[:, :n].tobytes()
    assert np.isnan(state.samples[:, n:]).all() and not np.isnan(whole.samples[:, n:]).any()
    assert state.steps.tobytes() == whole.steps.tobytes() and state.nfev == whole.nfev
    np.testing.assert_array_equal(state.sample("L_c_d"), whole.sample("L_c_d"))
    for name in ("u", "lambda2", "e"):
        with pytest.raises(ValueError, match=f"name = '{name}'.*state_samples=True"):
            state.sample(name)
    with pytest.raises(TypeError, match="state_samples"):
        simulate(p, 1.0, t_samples=t[:10], state_samples="yes")


def test_help_documents_every_argument_of_simulate_with_its_unit():
    import inspect
    doc = inspect.getdoc(simulate)
    entries = dict(re.findall(r"^(\w[\w, ]*) : (.*)$", doc, flags=re.MULTILINE))
    documented = {name for names in entries for name in names.split(", ")}
    assert documented >= set(inspect.signature(simulate).parameters)
    for name in ("t_end", "t0", "t_record", "t_samples", "x0"):
        block = doc.split(f"\n{name} ", 1)[1].split("\n", 3)
        assert "[s]" in " ".join(block[:3]) or "[rad]" in " ".join(block[:3]), name


def test_a_record_of_the_parameters_is_json_and_gives_them_back():
    """Limits that are off (inf) are left out: no non-standard 'Infinity' in a store, and a
    store made before the limits existed reads the same."""
    import json
    for p in (Params(f_c=3.0), Params(f_c=3.0, L_rail=0.3, u_max=80.0)):
        text = json.dumps(p.record(), allow_nan=False)
        assert Params(**json.loads(text)) == p
    assert "L_rail" not in Params().record() and Params(u_max=5.0).record()["u_max"] == 5.0



def test_the_kernel_array_follows_the_generated_layout_and_names():
    """p[] by the kernel's own names (crw_param_names) lands where every generated function
    reads it (the CRW_P_* indices of crw_model.h)."""
    from crw_sym._kernel import ffi, lib
    p = Params(m_c=0.7, f_c=2.5, phi=0.05, L_rail=0.2, u_max=80.0)
    array = p.kernel_array()
    names = [ffi.string(lib.crw_param_names[i]).decode() for i in range(lib.CRW_NP)]
    assert len(set(names)) == lib.CRW_NP
    for name in names:
        assert array[getattr(lib, f"CRW_P_{name.upper()}")] == getattr(p, name), name


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_events_are_located_to_the_event_tolerance_of_1e_12_s(exact):
    """The impact guard theta1 = phi + alpha holds at every recorded impact to within
    theta1-dot times 1e-12 s (Newton: in fact to rounding); and lift-off, located by
    Brent's method on lambda2, lies within 1e-12 s of lambda2's zero: lambda2 is still
    positive 1e-12 s before it and within its rate times 1e-12 s of zero at it."""
    p = Params(f_c=3.0)
    run = simulate(p, 10.0, exact_tracking=exact)
    t = run.steps["t_impact"]
    probe = simulate(p, 10.0, exact_tracking=exact, t_samples=t)
    miss = np.abs(probe.sample("theta1") - (p.phi + p.alpha))
    assert len(t) >= 25 and np.all(miss <= np.abs(probe.sample("theta1_d")) * 1e-12 + 1e-15)
    q = Params(f_c=5.0)
    lift = simulate(q, 5.0, exact_tracking=exact)
    assert lift.status == "lift_off"
    dt = 1e-6
    at = simulate(q, lift.t_final, exact_tracking=exact,
                  t_samples=[lift.t_final - dt, lift.t_final - 1e-12, lift.t_final])
    l2_before, l2_just_before, l2_at = at.sample("lambda2")
    rate = (l2_at - l2_before) / dt
    assert l2_just_before > 0 and abs(l2_at) <= abs(rate) * 1e-12 + 1e-9


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_a_step_nobody_records_ends_its_run_where_a_recorded_one_does(exact):
    """In a step nobody records, the minimum of lambda2 is located coarsely, for the sign of
    lambda2 there, and again to its tolerance where that sign is in doubt or a lift-off must
    be located beside it: runs that lift off, fall or walk before t_record end as the runs
    recording every step do, to the bit, and make the same steps (on the general path with
    fewer field evaluations: DOP853 prepares its dense output for no marker)."""
    rng = np.random.default_rng(5)
    n = 120
    ends = set()
    for f_c, m_c, A_m in zip(rng.uniform(2.0, 6.0, n), rng.uniform(0.1, 3.0, n),
                             rng.uniform(0.02, 0.06, n)):
        p = Params(f_c=f_c, m_c=m_c, A_m=A_m)
        every = simulate(p, 12.0, exact_tracking=exact)
        late = simulate(p, 12.0, t_record=12.0, exact_tracking=exact)
        assert (late.status, late.t_final, late.n_steps) == \
            (every.status, every.t_final, every.n_steps)
        assert late.nfev == every.nfev if exact else late.nfev <= every.nfev
        assert late.x_final.tobytes() == every.x_final.tobytes()
        ends.add(every.status)
    assert {"lift_off", "fell_backward", "walking"} <= ends
