"""Level ground (derive/level_ground.py; its record generated/level_ground.json): the impact's
loss and the centre of mass's velocity along the new tangent against the compiled kernel, the
actuator's work on level ground split as derived against dense samples, the bound's building
blocks against every simulated level step, a push-off gait on the paper's printed equations
(which the bound must admit), and the verdicts of DERIVATION.md."""
import math
import random

import numpy as np
import push_off
import pytest
import sympy as sp

from crw_sym import Params, simulate
from crw_sym.core import kernel
from crw_sym.core.params import PROTOTYPE
from crw_sym.design import level
from derive import level_ground as lg
from derive import symbols as S
from derive.record import LEVEL_PATH, load

RECORD = {name: expr for name, (_, expr) in load(LEVEL_PATH).items()}
WALKER = (S.m_w, S.m_c, S.L, S.g, S.alpha)
STATE = (S.theta1, S.L_c, S.theta1_d, S.L_c_d)


def of_params(expr, params):
    """A record expression at a Params' walker (phi from the Params too)."""
    return expr.subs({S.m_w: params.m_w, S.m_c: params.m_c, S.L: params.L, S.g: params.g,
                      S.alpha: params.alpha, S.phi: params.phi})


def function(expr, params, args=STATE):
    return sp.lambdify(args, of_params(expr, params), "numpy")


def kinetic(params, x):
    return kernel.energy_parts(params.kernel_array(), np.asarray(x, dtype=float))[0]


# --- The impact --------------------------------------------------------------------------

SLOPED = {"Table 1, f_c = 2.5 Hz": Params(f_c=2.5),
          "m_c = 0.3 kg, f_c = 3 Hz": Params(f_c=3.0, m_c=0.3),
          "prototype, f_c = 3 Hz": Params(**{**PROTOTYPE.record(), "f_c": 3.0})}


@pytest.mark.parametrize("walker", SLOPED)
def test_every_impact_loses_what_the_closed_form_says_whatever_the_masss_speed(walker):
    params = SLOPED[walker]
    s = simulate(params, 4.0, rtol=1e-12, atol=1e-12, efficiency=True).steps
    assert len(s) >= 4 and np.ptp(s["L_c_d_minus"]) > 0.1     # the mass's speed varies
    loss = function(RECORD["bound.loss"], params)(0.0, 0.0, s["theta1_d_minus"], 0.0)
    np.testing.assert_allclose(s["impact_loss"], loss, rtol=1e-12)


@pytest.mark.parametrize("walker", SLOPED)
def test_the_impact_keeps_the_centre_of_masss_velocity_along_the_new_tangent(walker):
    params = SLOPED[walker]
    s = simulate(params, 4.0, rtol=1e-12, atol=1e-12).steps
    p = function(RECORD["p"], params)
    after = p(params.phi - params.alpha, 0.0, s["theta1_d_plus"], s["L_c_d_plus"])
    predicted = function(RECORD["p_plus"], params)(0.0, 0.0, s["theta1_d_minus"],
                                                   s["L_c_d_minus"])
    np.testing.assert_allclose(after, predicted, rtol=1e-12, atol=1e-14)


def random_walker(rng):
    legs = rng.choice([4, 6, 8, 10, 12])
    alpha = math.pi / legs
    return Params(m1=rng.uniform(0.2, 2.0), m3=rng.uniform(0.2, 3.0), m_c=rng.uniform(0.05, 5.0),
                  L=rng.uniform(0.05, 0.5), legs=legs, phi=rng.uniform(-0.8, 0.8) * alpha)


def test_the_impact_keeps_the_derived_share_of_the_kinetic_energy_at_random_states():
    rng = random.Random(2112)
    for _ in range(40):
        params = random_walker(rng)
        x = np.array([params.phi + params.alpha, rng.uniform(-0.1, 0.1), rng.uniform(0.5, 8.0),
                      rng.uniform(-2.0, 2.0)])
        x_plus = kernel.impact(params.kernel_array(), x)
        loss = float(of_params(RECORD["bound.loss"], params).subs(S.theta1_d, x[2]))
        assert kinetic(params, x) - kinetic(params, x_plus) == pytest.approx(loss, rel=1e-11)
        still = x.copy()
        still[3] = 0.0                                  # the mass at rest on its rail
        kept = kinetic(params, kernel.impact(params.kernel_array(), still)) / kinetic(params, still)
        assert kept == pytest.approx(float(of_params(RECORD["kept_fraction"], params)), rel=1e-12)
    assert float(RECORD["kept_fraction"].subs({S.m_c: 0, S.alpha: sp.pi / 8})) == 0.5


def test_the_kinetic_energy_is_the_centre_of_masss_tangential_part_and_the_rails():
    rng = random.Random(7)
    for _ in range(20):
        params = random_walker(rng)
        x = np.array([rng.uniform(-1, 1) * params.alpha + params.phi, rng.uniform(-0.1, 0.1),
                      rng.uniform(0.5, 8.0), rng.uniform(-2, 2)])
        p = function(RECORD["p"], params)(*x)
        mu = function(RECORD["rail_inertia"], params)(*x)
        M = params.m_w + params.m_c
        assert kinetic(params, x) == pytest.approx(M * p ** 2 / 2 + mu * x[3] ** 2 / 2, rel=1e-12)


# --- Level ground: the actuator's work, step by step ---------------------------------------

LEVEL = {"tracking, f_c = 3 Hz": (Params(phi=0.0, f_c=3.0), 6.0),
         "tracking, f_c = 2 Hz, A_m = 0.04 m": (Params(phi=0.0, f_c=2.0, A_m=0.04), 7.0),
         "spring-damper": (Params(phi=0.0, drive="spring", k=300.0, c=3.0), 7.0)}
DT = 2e-5


def level_run(walker):
    params, theta1_d = LEVEL[walker]
    x0 = params.initial_state()
    x0[2] = theta1_d
    t = np.arange(0.0, 2.0, DT)
    run = simulate(params, 2.0, x0=x0, rtol=1e-12, atol=1e-12, exact_tracking=False, t_samples=t,
                   efficiency=True)
    assert run.n_steps >= 2
    return params, x0, run


def flows(params, x0, run):
    """Each completed step's flow: (t, x) from just after its first impact (the record's
    post-impact state, or x0) through the dense samples strictly inside to just before its
    impact."""
    s, t = run.steps, run.sample("t")
    X = np.array([run.sample(n) for n in ("theta1", "L_c", "theta1_d", "L_c_d")])
    start = x0
    for k in range(len(s)):
        inside = (t > s["t_start"][k]) & (t < s["t_impact"][k])
        end = np.array([params.alpha, s["L_c_impact"][k], s["theta1_d_minus"][k],
                        s["L_c_d_minus"][k]])
        tt = np.concatenate([[s["t_start"][k]], t[inside], [s["t_impact"][k]]])
        xx = np.column_stack([start, X[:, inside], end])
        yield k, tt, xx
        start = np.array([-params.alpha, s["L_c_impact"][k], s["theta1_d_plus"][k],
                          s["L_c_d_plus"][k]])


def integral(y, t):
    return float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2)


@pytest.mark.parametrize("walker", LEVEL)
def test_on_level_ground_the_actuators_work_is_the_rails_energy_pumping_and_the_parametric_term(
        walker):
    params, x0, run = level_run(walker)
    G = function(RECORD["G"], params)
    mu = function(RECORD["rail_inertia"], params)
    M, mc = params.m_w + params.m_c, params.m_c
    for k, t, x in flows(params, x0, run):
        rail = mu(*x[:, -1]) * x[3, -1] ** 2 / 2 - mu(*x[:, 0]) * x[3, 0] ** 2 / 2
        pumping = -mc * integral(G(*x) * x[3], t)
        parametric = mc ** 2 / M * integral(np.sin(x[0]) * np.cos(x[0]) * x[2] * x[3] ** 2, t)
        assert run.steps["work"][k] == pytest.approx(rail + pumping + parametric, abs=2e-7)


@pytest.mark.parametrize("walker", LEVEL)
def test_every_level_step_obeys_the_bounds_half_stance_inequalities(walker):
    """lambda2 >= 0 makes theta1_d and G rise to mid-stance and fall after it; a step that
    vaults has vault >= 0 with its own rail travel; theta1_d(0)^2 is at least the second half's
    lower bound (with the parametric term bounded by the step's largest |L_c_d|)."""
    params, x0, run = level_run(walker)
    G = function(RECORD["G"], params)
    H = function(RECORD["H"], params)
    p = function(RECORD["p"], params)
    M, mc, L, g, a = params.m_w + params.m_c, params.m_c, params.L, params.g, params.alpha
    for k, _, x in flows(params, x0, run):
        assert run.steps["lambda2_min"][k] >= 0
        first, second = x[0] <= 0, x[0] >= 0
        for half, sign in ((first, 1), (second, -1)):
            assert np.all(sign * np.diff(G(*x[:, half])) >= -1e-9)
            assert np.all(-sign * np.diff(x[2, half]) >= -1e-9)
        s = run.steps["L_c_max"][k] - run.steps["L_c_min"][k]
        vault = M * p(*x[:, 0]) ** 2 / 2 + mc * s * H(*x[:, 0]) - M * g * L * (1 - np.cos(a))
        assert vault >= 0
        i0 = int(np.argmin(np.abs(x[0])))
        P2 = mc ** 2 * np.sin(a) ** 2 * np.max(np.abs(x[3, second])) ** 2 / (2 * M)
        lower = (p(*x[:, -1]) ** 2 - 2 * g * L * (1 - np.cos(a)) - 2 * mc / M * s * H(*x[:, -1])
                 - 2 * P2 / M) / L ** 2
        assert x[2, i0] ** 2 >= lower - 1e-6


# --- The push-off gait and the bound --------------------------------------------------------

@pytest.fixture(scope="module")
def push_off_gait():
    drive = {k: lg.WITNESS[k] for k in ("a_stop", "a_low", "a_kick", "theta_kick", "L_low")}
    walker = {**push_off.TABLE1, "L3": lg.WITNESS["L3"]}
    return push_off.gait(lg.WITNESS["theta1_d"], drive, walker, n=40)


def test_a_push_off_gait_walks_table_1s_walker_on_level_ground(push_off_gait):
    step, change = push_off_gait
    assert change < 1e-10                                   # a period-one gait
    assert step.theta1_d_min > 0                            # it vaults mid-stance
    assert step.lambda2_min > 0                             # the rear tip never lifts
    lo, hi = step.L_c_range
    assert -0.03 <= lo and hi <= 0.03 + 1e-12               # within a 2 A_m rail
    assert step.work == pytest.approx(step.loss, rel=1e-6)  # the mass returns the loss
    assert step.x_minus[3] < 0                              # thrown up at the impact


def test_the_printed_equations_give_the_witness_the_derivation_reports(push_off_gait):
    step, _ = push_off_gait
    lo, hi = step.L_c_range
    ours = {"theta1_d_minus": step.x_minus[2], "L_c_d_minus": step.x_minus[3],
            "theta1_d_plus": step.x_plus[2], "stroke": hi - lo, "u_peak": step.u_peak,
            "lambda2_min": step.lambda2_min, "loss": step.loss, "work": step.work}
    for name, value in ours.items():
        assert value == pytest.approx(float(RECORD[f"witness.{name}"]), rel=2e-5), name


def chain_at(values, theta1_d, push=True):
    return lg.Evaluator(lg.bound_chain(push))(values, np.atleast_1d(theta1_d))


def test_the_bound_admits_the_push_off_gait(push_off_gait):
    step, _ = push_off_gait
    lo, hi = step.L_c_range
    values = lg._values("Table 1", hi - lo, step.u_peak)
    b = chain_at(values, step.x_minus[2])
    assert b["vault"][0] >= 0
    assert b["returned"][0] >= step.loss
    assert b["loss"][0] == pytest.approx(step.loss, rel=1e-9)
    assert b["V_hat"][0] >= -step.x_minus[3]                # its push-off within V_hat
    assert lg.least_stroke(lg.Evaluator(lg.bound_chain()), "Table 1", step.u_peak) <= hi - lo
    # Without a push-off the bound rules this stroke out: the kick is what walks.
    plain = chain_at(values, np.linspace(0.01, 40, 20001), push=False)
    assert not np.any((plain["vault"] >= 0) & (plain["margin"] >= 0))


@pytest.mark.parametrize("theta_kick, a_kick", [(0.31, 45.0), (0.33, 50.0)])
def test_every_push_off_gait_found_lies_inside_the_bounds_region(theta_kick, a_kick):
    drive = {**lg.WITNESS, "theta_kick": theta_kick, "a_kick": a_kick, "steps": 40}
    w = lg.witness(load(), drive=drive)
    assert w["lambda2_min"] > 0 and w["work"] == pytest.approx(w["loss"], rel=1e-6)
    s_min = lg.least_stroke(lg.Evaluator(lg.bound_chain()), "Table 1", w["u_peak"])
    assert s_min <= w["stroke"]


# --- The verdicts -----------------------------------------------------------------------------

def test_the_record_holds_the_chain_derive_builds():
    for push, prefix in ((True, "bound"), (False, "bound_without_push_off")):
        for name, expr in lg.bound_chain(push).items():
            assert sp.srepr(RECORD[f"{prefix}.{name}"]) == sp.srepr(expr), name


def test_the_derivations_walkers_are_the_packages():
    for name, params, stroke in (("Table 1", Params(), 2 * Params().A_m),
                                 ("prototype", PROTOTYPE, 2 * PROTOTYPE.A_m)):
        w = lg.WALKERS[name]
        assert (w["m_w"], w["m_c"], w["L"], w["g"], w["legs"]) == pytest.approx(
            (params.m_w, params.m_c, params.L, params.g, params.legs))
        assert w["stroke"] == pytest.approx(stroke)


@pytest.mark.parametrize("walker", ["Table 1", "prototype"])
def test_the_bound_does_not_rule_out_level_walking_at_the_papers_stroke(walker):
    ev = lg.Evaluator(lg.bound_chain())
    for u_limit in (math.inf, 58.0):
        v = lg.verdict(ev, lg._values(walker, lg.WALKERS[walker]["stroke"], u_limit))
        assert v["vaults"] and v["walk"]
        assert v["least_loss"] < v["returned"]


def test_the_bound_rules_out_level_walking_below_its_least_stroke():
    """Table 1's walker: below s_min (6.5 mm at 58 N, 2.3 mm without a force limit) no step
    both vaults and gets its loss back; without a push-off, below 57 mm (the paper's stroke
    is 60 mm): the rough estimate's pumping alone is marginal."""
    ev, plain = lg.Evaluator(lg.bound_chain()), lg.Evaluator(lg.bound_chain(False))
    for evaluate, u_limit, s_min in ((ev, 58.0, 6.47e-3), (ev, math.inf, 2.27e-3),
                                     (plain, math.inf, 57.2e-3)):
        assert not lg.verdict(evaluate, lg._values("Table 1", 0.99 * s_min, u_limit))["walk"]
        assert lg.verdict(evaluate, lg._values("Table 1", 1.01 * s_min, u_limit))["walk"]


# --- The package's numbers ---------------------------------------------------------------------

def test_the_packages_chain_is_the_records_term_for_term():
    rng = random.Random(5)
    order = list(lg.bound_chain())
    for push, prefix in ((True, "bound"), (False, "bound_without_push_off")):
        recorded = lg.Evaluator({n: RECORD[f"{prefix}.{n}"] for n in order})
        for _ in range(12):
            legs = rng.choice([6, 8, 12])
            values = {"m_w": rng.uniform(1, 6), "m_c": rng.uniform(0.1, 6),
                      "L": rng.uniform(0.1, 1), "g": 9.81, "alpha": math.pi / legs,
                      "L_rail": rng.uniform(1e-3, 1),
                      "u_max": rng.choice([math.inf, rng.uniform(5, 300)])}
            th = np.linspace(0.05, 30, 301)
            ours = level.chain(*(values[n] for n in ("m_w", "m_c", "L", "g", "alpha", "L_rail",
                                                     "u_max")), th, push_off=push)
            theirs = recorded(values, th)
            for name in order:
                np.testing.assert_allclose(ours[name], theirs[name], rtol=1e-12, atol=1e-15,
                                           err_msg=name)


def test_level_ground_bound_gives_the_derivations_verdicts():
    table1 = level.level_ground_bound(Params(L_rail=0.06))
    assert table1["walks"] and table1["least_stroke"] == pytest.approx(2.27e-3, rel=5e-3)
    forced = level.level_ground_bound(Params(), 0.06, 58.0)
    assert forced["walks"] and forced["least_stroke"] == pytest.approx(6.47e-3, rel=5e-3)
    plain = level.level_ground_bound(Params(), 0.05, push_off=False)
    assert not plain["walks"] and plain["least_stroke"] == pytest.approx(57.2e-3, rel=5e-3)
    ev = lg.Evaluator(lg.bound_chain())
    ours = level.level_ground_bound(PROTOTYPE, 0.07, 58.0)
    theirs = lg.verdict(ev, lg._values("prototype", 0.07, 58.0))
    for name in ("theta1_d_min", "least_loss", "returned", "best_margin"):
        assert ours[name] == pytest.approx(theirs[name], rel=1e-9), name
    assert level.level_ground_bound(Params())["walks"]          # no end stops: not ruled out


def test_the_region_is_everything_above_the_least_stroke():
    region = level.level_ground_region([0.1, 0.25, 0.5], [0.01, 0.05, 0.2, 0.5, 1.0],
                                       u_max=58.0)
    least = region["least_stroke_over_L"][:, None]
    assert np.array_equal(region["walks"], region["stroke_over_L"] >= least)
    assert region["least_stroke_over_L"] == pytest.approx([0.135, 0.0432, 0.0228], rel=5e-3)


@pytest.mark.parametrize("call", [
    lambda: level.level_ground_bound(Params(), -0.1),
    lambda: level.level_ground_bound(Params(), 0.05, 0.0),
    lambda: level.level_ground_region([1.2], [0.1]),
    lambda: level.level_ground_region([0.2], [-0.1])])
def test_bad_limits_name_themselves(call):
    with pytest.raises(ValueError):
        call()
