"""The paper as printed, checked against the derivation.

Every printed equation (``paper_printed``, typed from the paper) is compared
with the expression the derivation recorded in ``generated/expressions.json``
twice: by an exact symbolic zero test and numerically at random points of the
physical range.  Where the print and the derivation disagree, the test says so
explicitly and proves a stated corrected form instead.
"""
import mpmath
import numpy as np
import paper_printed as P
import pytest
import sympy as sp
from sympy.functions.elementary.trigonometric import TrigonometricFunction

from derive.record import PATH, load
from derive.symbols import (
    I1,
    I2,
    K_D,
    K_P,
    L3,
    A_m,
    L,
    L_c,
    L_c_d,
    L_d,
    L_d_d,
    L_d_dd,
    alpha,
    beta,
    f_c,
    g,
    m1,
    m2,
    m3,
    m_c,
    m_w,
    phi,
    q,
    q_d,
    t,
    theta1,
    theta1_d,
    theta2,
    theta3,
    theta3_d,
    u,
    v,
    x_reduced,
)

# --- an exact zero test for trigonometric rational expressions -------------

ANGLES = (theta1, theta2, theta3, phi, alpha)
_SIN = {a: sp.Symbol(f"s_{a.name}") for a in ANGLES}
_COS = {a: sp.Symbol(f"c_{a.name}") for a in ANGLES}
_CIRCLE = [_COS[a]**2 + _SIN[a]**2 - 1 for a in ANGLES]


def _as_polynomial_in_sin_cos(expr):
    """Rewrite sin/cos/tan of sums and multiples of the angles as s_k, c_k."""
    expr = expr.replace(sp.tan, lambda x: sp.sin(x) / sp.cos(x))
    expr = sp.expand_trig(expr)
    expr = expr.xreplace({**{sp.sin(a): _SIN[a] for a in ANGLES},
                          **{sp.cos(a): _COS[a] for a in ANGLES}})
    leftover = expr.atoms(TrigonometricFunction)
    assert not leftover, f"trigonometric terms outside the angle set: {leftover}"
    return expr


def is_identically_zero(expr):
    """True iff ``expr`` vanishes for all values of its symbols.

    The numerator of the expression, a polynomial in s_k, c_k and the other
    symbols, is reduced modulo the Groebner basis {c_k**2 + s_k**2 - 1}; a
    zero remainder proves the identity.
    """
    numerator, _ = sp.fraction(sp.together(_as_polynomial_in_sin_cos(sp.sympify(expr))))
    numerator = sp.expand(numerator)
    if numerator == 0:
        return True
    others = sorted(numerator.free_symbols - set(_SIN.values()) - set(_COS.values()),
                    key=lambda s: s.name)
    gens = [_COS[a] for a in ANGLES] + [_SIN[a] for a in ANGLES] + others
    _, remainder = sp.reduced(numerator, _CIRCLE, *gens, order="lex")
    return remainder == 0


def test_zero_test_proves_identities_and_rejects_near_misses():
    s, c = sp.sin(theta1 - phi), sp.cos(theta1 - phi)
    assert is_identically_zero(sp.sin(2 * (theta1 - phi)) - 2 * s * c)
    assert is_identically_zero(sp.tan(theta1 - phi) * c - s)
    assert is_identically_zero(1 / (1 - sp.sin(alpha)**2) - 1 / sp.cos(alpha)**2)
    assert not is_identically_zero(sp.sin(theta1)**2 - sp.cos(theta1)**2 - 1)
    assert not is_identically_zero(sp.cos(alpha - phi) - sp.cos(alpha + phi))


def entries(expr):
    """The scalar entries of an expression or a matrix."""
    return list(expr) if isinstance(expr, sp.MatrixBase) else [expr]


def symbolically_equal(a, b):
    a, b = entries(a), entries(b)
    assert len(a) == len(b), "shapes differ"
    return all(is_identically_zero(x - y) for x, y in zip(a, b))


# --- random points of the physical range ------------------------------------

N_POINTS = 200
RTOL = 1e-12
mpmath.mp.dps = 30


def physical_points(n=N_POINTS, seed=836):
    """``n`` points: masses 0.01..10 kg, L, L3 0.05..1 m, 0 < alpha <= pi/4,
    |phi| < alpha, theta1, theta2 within one step of the slope, velocities
    -10..10, |L_c| <= 0.1 m, |u| <= 100 N, inertias and gains positive."""
    rng = np.random.default_rng(seed)

    def uni(lo, hi):
        return rng.uniform(lo, hi, n)

    pts = {s: uni(0.01, 10.0) for s in (m1, m2, m3, m_c, m_w)}
    pts.update({s: uni(0.05, 1.0) for s in (L, L3)})
    pts[g] = np.full(n, 9.81)
    pts[alpha] = np.pi / 4 * (1 - rng.uniform(0, 1, n))      # (0, pi/4]
    pts[phi] = pts[alpha] * uni(-1, 1)
    pts[theta1] = pts[phi] + pts[alpha] * uni(-1, 1)
    pts[theta2] = pts[phi] + pts[alpha] * uni(-1, 1)
    pts[theta3] = pts[alpha] * uni(-1, 1)
    pts.update({s: uni(-1.0, 1.0) for s in q if s not in pts and s != L_c})
    pts.update({s: uni(-10.0, 10.0) for s in q_d})
    pts[L_c] = uni(-0.1, 0.1)
    pts[u] = uni(-100.0, 100.0)
    pts.update({s: uni(0.001, 1.0) for s in (I1, I2)})
    pts[beta] = 10 ** uni(-3, 3)
    pts[L_d] = uni(-0.1, 0.1)
    pts[L_d_d] = uni(-10.0, 10.0)
    pts.update({s: uni(-1000.0, 1000.0) for s in (L_d_dd, v)})
    pts.update({s: uni(1.0, 3000.0) for s in (K_D, K_P)})
    pts.update({A_m: uni(0.001, 0.1), f_c: uni(0.0, 5.0), t: uni(0.0, 10.0)})
    return pts


POINTS = physical_points()


def evaluate(expr):
    """Values of every entry of ``expr`` at ``POINTS`` (30 digits), shape (entries, points)."""
    rows = []
    for e in entries(expr):
        syms = sorted(sp.sympify(e).free_symbols, key=lambda s: s.name)
        f = sp.lambdify(syms, e, "mpmath")
        rows.append([f(*(mpmath.mpf(POINTS[s][i]) for s in syms)) for i in range(N_POINTS)])
    return rows


def relative_errors(a, b):
    """|a - b| / max(|a|, |b|) per entry and point (0 where both vanish)."""
    out = []
    for ra, rb in zip(evaluate(a), evaluate(b)):
        out.append([abs(x - y) / max(abs(x), abs(y)) if x != y else 0 for x, y in zip(ra, rb)])
    return np.array(out, dtype=float)


def numerically_equal(a, b):
    return relative_errors(a, b).max() <= RTOL


# --- the record -------------------------------------------------------------


@pytest.fixture(scope="module")
def rec():
    if not PATH.exists():
        pytest.skip(f"{PATH} has not been generated yet")
    return {name: expr for name, (_, expr) in load().items()}


# Table 1 and the text under Eq. (10): m1 = m2 and m_w := 2 m1 + m3.
M3_OF_M_W = sp.solve(sp.Eq(m_w, P.m_w_definition), m3)[0]


def in_m_w(expr):
    """A reduced-model expression written, as the paper does, with m_w."""
    return expr.subs(m2, m1).subs(m3, M3_OF_M_W)


# (record name, printed form, reduced model?) for every printed equation that
# the derivation reproduces exactly.
MATCHING = [
    ("q_d_constrained", P.q_d_constrained, True),       # Eq. (8)
    ("M", P.M, False),                                  # Eqs. (28)-(31)
    ("J_I", P.J_I, False),                              # under Eq. (12)
    ("theta1_dd", P.theta1_dd, True),                   # Eq. (10)
    ("L_c_dd", P.L_c_dd, True),                         # Eq. (10)
    ("lambda2", P.lambda2, True),                       # Section 2.1
    ("x1_d_plus", P.x1_d_plus, True),                   # Eq. (14)
    ("x2_d_plus", P.x2_d_plus, True),                   # Eq. (14)
    ("z1_d_plus", P.z1_d_plus, True),                   # Eq. (15)
    ("z2_d_plus", P.z2_d_plus, True),                   # Eq. (15)
    ("theta1_d_plus", P.theta1_d_plus, True),           # Eq. (16)
    ("theta2_d_plus", P.theta2_d_plus, True),           # Eq. (16)
    ("x3_d_plus", P.x3_d_plus, True),                   # Eq. (17)
    ("z3_d_plus", P.z3_d_plus, True),                   # Eq. (18)
    ("theta3_d_plus", P.theta3_d_plus, True),           # Eq. (19)
    ("L_c_d_plus", P.L_c_d_plus, True),                 # Eq. (20)
    ("theta1_plus", P.theta1_plus_at_impact, True),     # Eq. (21), right-hand form
    ("L_c_plus", P.L_c_plus, True),                     # Eq. (21)
    ("R", P.R, True),                                   # Eq. (22)
    ("dR_dalpha", P.dR_dalpha, True),                   # under Eq. (22)
    ("dR_dbeta", P.dR_dbeta, True),                     # under Eq. (22)
    ("A", P.A, True),                                   # Eq. (23)
    ("B", P.B, True),                                   # Eq. (23)
    ("u_control", P.u_control, True),                   # Eqs. (24)-(25)
    ("v", P.v_tracking, True),                          # Eq. (25)
    ("L_d", P.L_d_of_t, True),                          # Eq. (26)
]
MATCHING_IDS = [name for name, _, _ in MATCHING]


def derived(rec, name, reduced):
    return in_m_w(rec[name]) if reduced else rec[name]


@pytest.mark.parametrize("name, printed, reduced", MATCHING, ids=MATCHING_IDS)
def test_printed_equation_equals_derivation_symbolically(rec, name, printed, reduced):
    assert symbolically_equal(derived(rec, name, reduced), printed)


@pytest.mark.parametrize("name, printed, reduced", MATCHING, ids=MATCHING_IDS)
def test_printed_equation_equals_derivation_numerically(rec, name, printed, reduced):
    assert numerically_equal(derived(rec, name, reduced), printed)


# --- Appendix A: where the print and the Lagrangian disagree -----------------


def assert_printed_differs(printed, derived_expr):
    """The printed form is wrong: symbolically and at (nearly) every point."""
    assert not is_identically_zero(printed - derived_expr)
    assert np.median(relative_errors(printed, derived_expr)) > 1e-6


H3_1 = 6  # index of the first entry of h3 in h, Eq. (32)


def test_h_as_printed_equals_the_lagrangian_except_h3_1(rec):
    keep = [i for i in range(10) if i != H3_1]
    assert symbolically_equal(rec["h"].extract(keep, [0]), P.h.extract(keep, [0]))
    assert numerically_equal(rec["h"].extract(keep, [0]), P.h.extract(keep, [0]))


def test_h3_1_printed_has_extra_theta3_dot_power(rec):
    """Eq. (35) prints h3(1) = m_c theta3_dot**2 (L_c theta3_dot sin theta3 -
    2 L_c_dot cos theta3); the Lagrangian gives one theta3_dot in front of the
    bracket, as in the printed h3(2)."""
    corrected = m_c * theta3_d * (L_c * theta3_d * sp.sin(theta3) - 2 * L_c_d * sp.cos(theta3))
    assert_printed_differs(P.h[H3_1], rec["h"][H3_1])
    assert is_identically_zero(rec["h"][H3_1] - corrected)
    assert numerically_equal(rec["h"][H3_1], corrected)
    assert is_identically_zero(P.h[H3_1] - theta3_d * corrected)


# --- Eq. (10): the reduced 2-DOF model ---------------------------------------


@pytest.mark.parametrize("name, numerator, denominator", [
    ("theta1_dd", P.N_theta1, P.D_theta1),
    ("L_c_dd", P.N_L_c, P.D_L_c),
], ids=["theta1", "L_c"])
def test_eq10_derived_acceleration_times_printed_denominator_is_printed_numerator(
        rec, name, numerator, denominator):
    lhs = in_m_w(rec[name]) * denominator
    assert is_identically_zero(lhs - numerator)
    assert numerically_equal(lhs, numerator)


@pytest.mark.parametrize("name", ["theta1_dd", "L_c_dd", "A", "B", "u_control", "x1_d_plus",
                                  "z1_d_plus", "theta1_d_plus", "x3_d_plus", "z3_d_plus",
                                  "L_c_d_plus"])
def test_reduced_model_depends_on_the_crw_masses_only_through_m_w(rec, name):
    """Only m_w = m1 + m2 + m3 survives the reduction, even for m1 != m2."""
    reduced = rec[name].subs(m3, m_w - m1 - m2)
    assert not reduced.free_symbols & {I1, I2, theta2, theta3}
    for mass in (m1, m2):
        assert is_identically_zero(sp.diff(reduced, mass))


def test_reduced_dynamics_depends_only_on_theta1_theta1_d_and_u(rec):
    """Text above Eq. (10): numerators and denominators are functions only of
    theta1, theta1_dot and u (besides the parameters)."""
    state = set(x_reduced) | {u}
    for name in ("theta1_dd", "L_c_dd"):
        assert rec[name].free_symbols & state <= {theta1, theta1_d, u}


def test_m_w_is_the_total_mass_of_the_crw_without_the_wobbling_mass():
    """Text under Eq. (10): m_w := 2 m1 + m3, i.e. m1 + m2 + m3 since m1 = m2."""
    assert sp.expand(P.m_w_definition - (m1 + m2 + m3)).subs(m2, m1) == 0


# --- Section 2.2: collision --------------------------------------------------


def test_eq16_is_R_times_the_pre_impact_angular_velocity():
    """Eq. (22) rearranges Eq. (16) with beta := m_c / m_w."""
    assert is_identically_zero(P.theta1_d_plus - P.R.subs(beta, m_c / m_w) * theta1_d)


def test_eq21_leg_exchange_from_the_impact_posture_lands_on_the_derived_reset(rec):
    """Eq. (21): theta1^+ = theta1^- - 2 alpha, which is phi - alpha at theta1^- = phi + alpha."""
    assert sp.expand(P.theta1_plus.subs(theta1, P.theta1_at_impact) - rec["theta1_plus"]) == 0


def test_eq20_wobbling_velocity_jumps_up_when_theta1_d_is_positive(rec):
    """Text after Fig. 2: L_c_dot^+ > L_c_dot^- because theta1_dot^- > 0."""
    jump_per_theta1_d = sp.cancel(sp.diff(in_m_w(rec["L_c_d_plus"]), theta1_d))
    assert is_identically_zero(sp.diff(in_m_w(rec["L_c_d_plus"]), L_c_d) - 1)
    jump = sp.lambdify((alpha, m_w, m_c, L), jump_per_theta1_d, "numpy")
    assert np.all(jump(POINTS[alpha], POINTS[m_w], POINTS[m_c], POINTS[L]) > 0)


# --- Eq. (22): properties of R(alpha, beta) stated in the text --------------

ALPHA_GRID, BETA_GRID = np.meshgrid(np.linspace(1e-3, np.pi / 4 - 1e-3, 200),
                                    np.logspace(-3, 3, 200))


def on_grid(expr):
    return sp.lambdify((alpha, beta), expr, "numpy")(ALPHA_GRID, BETA_GRID)


def test_R_lies_strictly_between_0_and_1(rec):
    values = on_grid(rec["R"])
    assert np.all(values > 0) and np.all(values < 1)


def test_R_at_zero_wobbling_mass_is_the_single_rimless_wheel_cos_2alpha(rec):
    assert is_identically_zero(rec["R"].subs(beta, 0) - sp.cos(2 * alpha))


def test_R_tends_to_1_for_a_heavy_wobbling_mass_or_a_vanishing_leg_angle(rec):
    assert sp.limit(rec["R"], beta, sp.oo) == 1
    assert sp.limit(rec["R"], alpha, 0) == 1


def test_R_decreases_with_alpha_and_increases_with_beta(rec):
    assert np.all(on_grid(rec["dR_dalpha"]) < 0)
    assert np.all(on_grid(rec["dR_dbeta"]) > 0)


def test_printed_partial_derivatives_are_those_of_printed_R():
    assert is_identically_zero(sp.diff(P.R, alpha) - P.dR_dalpha)
    assert is_identically_zero(sp.diff(P.R, beta) - P.dR_dbeta)


# --- Section 2.3: trajectory tracking -----------------------------------------


def test_eq24_control_makes_the_wobbling_mass_follow_the_outer_loop_input(rec):
    """Eq. (23) with u of Eqs. (24)-(25) gives L_c_ddot = v."""
    closed_loop = in_m_w(rec["L_c_dd"]).subs(u, in_m_w(rec["u_control"]))
    assert is_identically_zero(closed_loop - P.v_tracking)


def test_eq27_initial_wobbling_velocity_is_the_desired_one_of_eq26():
    assert sp.diff(P.L_d_of_t, t).subs(t, 0) == P.L_c_d_initial
