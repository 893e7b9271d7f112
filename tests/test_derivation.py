"""The derivation's own claims: two routes agree, the control linearises, energy, t_w."""
import random

import pytest
import sympy as sp

from crw_sym import Params
from derive import impact, model, reduction
from derive.algebra import DerivationError, TrigField, equal_on_circle
from derive.pipeline import _random_points
from derive.record import load
from derive.symbols import L_c_d, alpha, m_c, m_w, phi, theta1, u, x_reduced

REC = {k: v for k, (_, v) in load().items()}


def test_eq8_is_the_null_space_of_the_stance_jacobian():
    qd = REC["q_d_constrained"]
    J = model.J().xreplace(reduction.CONFIGURATION)
    assert (J * qd).applyfunc(sp.simplify) == sp.zeros(8, 1)


@pytest.mark.slow
def test_paper_route_with_inertia_limit_equals_null_space_route_at_fresh_points():
    """Eqs (4)-(7) with I1 = eps, I2 = k eps, eps -> 0, against the closed forms."""
    rng = random.Random(99)
    for pt in _random_points(rng, [theta1, phi])[:2]:
        paper = reduction.paper_route_at(pt)
        assert paper["qdd"][2] == reduction.at_point(REC["theta1_dd"], pt)
        assert paper["qdd"][9] == reduction.at_point(REC["L_c_dd"], pt)
        assert paper["lambda"][1] == reduction.at_point(REC["lambda2"], pt)
    for pt in _random_points(rng, [phi, alpha])[:2]:
        plus = impact.paper_route_at(pt)
        assert plus[2] == reduction.at_point(REC["theta1_d_plus"], pt)
        assert plus[9] == reduction.at_point(REC["L_c_d_plus"], pt)


def test_control_law_makes_L_c_ddot_equal_v():
    """Eqs (23)-(25): feedback linearisation is exact, e'' + K_D e' + K_P e = 0."""
    assert sp.simplify(REC["L_c_dd_closed_loop"] - REC["v"]) == 0
    closed = REC["L_c_dd"].subs(u, REC["u_control"])
    assert equal_on_circle(closed, REC["v"], [theta1, phi])


def test_energy_changes_only_by_actuator_power():
    flow = REC["flow"]
    rate = sum(sp.diff(REC["E"], a) * b for a, b in zip(x_reduced, flow))
    assert equal_on_circle(rate, u * L_c_d, [theta1, phi])


def test_body_com_is_highest_at_theta1_equal_phi():
    """Section 4.1's t_w: the CRW body's CoM is farthest from the floor at mid-stance."""
    assert REC["theta1_w"] == phi
    d = REC["floor_distance"]
    assert sp.simplify(sp.diff(d, theta1).subs(theta1, phi)) == 0
    assert sp.simplify(sp.diff(d, theta1, 2).subs(theta1, phi)).is_negative


def test_body_com_is_highest_in_the_vertical_with_the_stance_leg_upright():
    """Section 4.1's other reading of t_w: the CRW body's CoM is highest above the stance
    tip at theta1 = 0, phi before the text's mid-stance."""
    assert REC["theta1_w_vertical"] == 0
    h = REC["body_height"]
    assert sp.simplify(sp.diff(h, theta1).subs(theta1, 0)) == 0
    assert sp.simplify(sp.diff(h, theta1, 2).subs(theta1, 0)).is_negative
    assert REC["theta1_w"] - REC["theta1_w_vertical"] == phi


def test_the_return_map_contracts_volume_by_R_at_impacts_and_K_D_between():
    """derive/volume.py: the flow under tracking has divergence -K_D, and the impact's
    Jacobian in z's (L_c, theta1_d, L_c_d) has determinant R of Eq (22)."""
    from derive.symbols import K_D, beta
    assert REC["flow_divergence"] == -K_D
    R = REC["R"].subs(beta, m_c / m_w)
    assert sp.simplify(REC["impact_determinant_z"] - R) == 0
    assert sp.simplify(REC["impact_jacobian_x"][1:, 1:].det() - R) == 0


def test_R_follows_from_the_impact_with_m_c_equal_beta_m_w():
    from derive.symbols import beta
    ratio = (REC["theta1_d_plus"] / sp.Symbol("theta1_d", real=True)).subs(m_c, beta * m_w)
    assert sp.simplify(ratio - REC["R"]) == 0


@pytest.mark.parametrize("legs", [2, 0, 8.0, "8", True])
def test_bad_leg_count_names_the_parameter(legs):
    with pytest.raises(DerivationError, match=r"legs must be an integer >= 3.*got"):
        model.alpha_for(legs)


def test_eight_legs_give_2_alpha_of_45_degrees():
    assert 2 * model.alpha_for(8) == sp.pi / 4


def test_wheel_index_is_checked():
    with pytest.raises(DerivationError, match="wheel must be 1 .* got 3"):
        model.hub(3)


def test_non_symbols_are_refused_where_symbols_are_expected():
    with pytest.raises(DerivationError, match="needs sympy Symbols, got 0.5"):
        TrigField([0.5], [m_w])
    F = TrigField([theta1], [m_w])
    with pytest.raises(DerivationError, match="not rational in"):
        F.element(m_c * sp.sin(theta1))


def test_both_transcriptions_of_the_paper_read_it_alike():
    """derive/printed.py (behind DERIVATION.md) and tests/support/paper_printed.py agree."""
    import paper_printed as pp

    from derive import printed
    from derive.symbols import theta2, theta3
    angles = [theta1, theta2, theta3, phi, alpha]
    eq10 = printed.eq10()
    pairs = [(eq10[k], getattr(pp, k)) for k in ("N_theta1", "D_theta1", "N_L_c", "D_L_c")]
    pairs += [(printed.lambda2(), pp.lambda2), (printed.eq8(), pp.q_d_constrained),
              (printed.J_I(), pp.J_I)]
    pairs += [(e, getattr(pp, k)) for k, e in printed.eqs14_20().items()]
    pairs += [(e, getattr(pp, k)) for k, e in printed.eq22().items()]
    pairs += [(e, getattr(pp, k)) for k, e in printed.eq23().items()]
    M, h = printed.appendix_a()
    pairs += [(M, pp.M), (h, pp.h)]
    for a, b in pairs:
        for x, y in zip(sp.Matrix([a]), sp.Matrix([b])):
            assert equal_on_circle(x, y, angles), (x, y)


@pytest.mark.slow
def test_eq23_middle_line_needs_S_transpose_and_a_minus_sign():
    """Printed: M^-1 Y (Su - h) + M^-1 J^T X^-1 Jdot qdot.  Eq (6) gives, for L_c-ddot,
    S^T M^-1 Y (Su - h) - S^T M^-1 J^T X^-1 Jdot qdot; the printed '+' is wrong."""
    pt = _random_points(random.Random(3), [theta1, phi])[0]
    parts = reduction.paper_route_at(pt)
    derived = reduction.at_point(REC["L_c_dd"], pt)
    assert parts["Lc_J"] != 0
    assert parts["Lc_Y"] - parts["Lc_J"] == derived
    assert parts["Lc_Y"] + parts["Lc_J"] != derived


def test_the_zero_dynamics_are_a_driven_inverted_pendulum():
    """With L_c-ddot = v imposed (Eqs 24-25), theta1-ddot of Eq (10) reduces to
    (g sin theta1 - m_c/(m_c + m_w) v sin(theta1 - phi)) / L: no theta1-dot, so the
    flow of (theta1, theta1-dot) between impacts preserves area."""
    from derive.control import outer_loop
    from derive.symbols import theta1_d, v
    zd = REC["theta1_dd_zero_dynamics"]
    assert sp.diff(zd, theta1_d) == 0
    closed = REC["theta1_dd_closed_loop"]
    rng = random.Random(7)
    for _ in range(5):
        point = {s: sp.Rational(rng.randint(1, 999), 1000) for s in closed.free_symbols}
        lhs = closed.xreplace(point)
        rhs = zd.subs(v, outer_loop()).xreplace(point)
        assert abs(sp.N(lhs - rhs, 30)) < 1e-25


def test_lambda2_under_tracking_is_the_hubs_radial_balance_times_a_moment_arm():
    """With u of Eqs (24)-(25), lambda2 of Section 2.1 equals cos(theta1) (g cos(theta1)
    - L theta1_d^2 - m_c/(m_c + m_w) v cos(theta1 - phi)) ((m_w + m_c) L3 - m_c L_c
    tan(theta1 - phi)) / (2 L3), the form the fast path evaluates."""
    from derive.control import control_law, outer_loop
    from derive.symbols import u, v
    general = REC["lambda2"].subs(u, control_law(REC["A"], REC["B"]))
    compact = REC["lambda2_zero_dynamics"].subs(v, outer_loop())
    rng = random.Random(11)
    for _ in range(5):
        point = {s: sp.Rational(rng.randint(1, 999), 1000) for s in general.free_symbols}
        assert abs(sp.N(general.xreplace(point) - compact.xreplace(point), 30)) < 1e-25


def test_the_rate_of_lambda2_under_tracking_is_its_derivative_along_the_closed_loop():
    """Second route to the fast path's dlambda2/dt: lambda2 with u of Eqs (24)-(25),
    differentiated along the closed-loop Eq (10) (the general path's flow) and along
    L_d of Eq (26); the same at random points."""
    from derive.codegen import STATE
    from derive.control import control_law
    from derive.symbols import L_d, L_d_d, L_d_dd, f_c, u
    general = REC["lambda2"].subs(u, control_law(REC["A"], REC["B"]))
    flow = REC["closed_loop"]
    L_d_ddd = -(2 * sp.pi * f_c) ** 2 * L_d_d
    rate = (sum(sp.diff(general, s) * flow[i] for i, s in enumerate(STATE))
            + sp.diff(general, L_d) * L_d_d + sp.diff(general, L_d_d) * L_d_dd
            + sp.diff(general, L_d_dd) * L_d_ddd)
    derived = REC["lambda2_zero_dynamics_rate"]
    rng = random.Random(13)
    for _ in range(3):
        point = {s: sp.Rational(rng.randint(1, 999), 1000)
                 for s in rate.free_symbols | derived.free_symbols}
        assert abs(sp.N(rate.xreplace(point) - derived.xreplace(point), 30)) < 1e-20


def test_the_rate_of_v_is_its_derivative_along_the_closed_loop():
    """dv/dt of Eq (25), as the fast path's events use it, against v differentiated along
    the closed-loop Eq (10) and along L_d of Eq (26) (L_d-dddot = -(2 pi f_c)^2 L_d-dot)."""
    from derive.codegen import STATE
    from derive.symbols import L_d, L_d_d, L_d_dd, f_c
    v, flow = REC["v"], REC["closed_loop"]
    rate = (sum(sp.diff(v, s) * flow[i] for i, s in enumerate(STATE))
            + sp.diff(v, L_d) * L_d_d + sp.diff(v, L_d_d) * L_d_dd
            + sp.diff(v, L_d_dd) * (-(2 * sp.pi * f_c) ** 2 * L_d_d))
    rng = random.Random(17)
    for _ in range(3):
        point = {s: sp.Rational(rng.randint(1, 999), 1000)
                 for s in rate.free_symbols | REC["v_d"].free_symbols}
        assert abs(sp.N(rate.xreplace(point) - REC["v_d"].xreplace(point), 30)) < 1e-20


def test_the_landing_leg_touches_the_slope_at_theta1_equal_phi_plus_alpha():
    """Section 2.2: the landing leg's tip, 2 alpha behind the stance leg, is above the
    slope during the stance and on it at theta1 = phi + alpha, where the step ends and
    the next one starts from Eq (21)'s theta1+ = phi - alpha."""
    from derive import events
    height = events.landing_height()
    assert REC["theta1_impact"] == phi + alpha and REC["theta1_fall"] == phi - alpha
    assert sp.simplify(height.subs(theta1, REC["theta1_impact"])) == 0
    stance = {phi: sp.Rational(7, 100), alpha: sp.pi / 8}
    for theta in (-0.3, 0.0, 0.3, 0.46):
        assert height.subs(stance).subs(theta1, theta).evalf() > 0, theta


def test_the_passive_rate_of_lambda2_is_its_derivative_along_eq_10():
    """crw_lambda2_rate against a central difference of the generated lambda2 along the
    generated flow at u = 0."""
    from crw_sym._kernel import ffi, lib
    p = Params(m_c=0.8).kernel_array()
    rng = random.Random(5)
    for _ in range(10):
        x = [rng.uniform(-0.3, 0.4), rng.uniform(-0.03, 0.03), rng.uniform(0.5, 5),
             rng.uniform(-1, 1)]
        dx, out = ffi.new("double[4]"), ffi.new("double[1]")
        lib.crw_flow(x, 0.0, p, dx)
        sides = []
        for h in (1e-6, -1e-6):
            lib.crw_lambda2([a + h * b for a, b in zip(x, dx)], 0.0, p, out)
            sides.append(out[0])
        lib.crw_lambda2_rate(x, 0.0, p, out)
        assert abs(out[0] - (sides[0] - sides[1]) / 2e-6) <= 1e-5 * (1 + abs(out[0]))
