"""Trajectory tracking control, Section 2.3: Eqs (23)-(26).

Eq (23) writes the output L_c-ddot as A(theta1) u + B(theta1, theta1_d).
Both come from the reduced L_c-ddot of Eq (10): A is its coefficient of u,
B what is left at u = 0, since L_c-ddot is affine in u.  Substituting the
control law of Eqs (24)-(25) then gives L_c-ddot = v exactly: the tracking
error e = L_d - L_c obeys e'' + K_D e' + K_P e = 0 between impacts.
"""
import sympy as sp

from .symbols import (
    FOURIER_A,
    FOURIER_B,
    K_D,
    K_P,
    L3,
    L_0,
    A_m,
    L,
    L_c,
    L_c_d,
    L_d,
    L_d_d,
    L_d_dd,
    L_d_ddd,
    c,
    f_c,
    g,
    k,
    m_c,
    m_w,
    phase_0,
    phi,
    t,
    tau,
    theta1,
    theta1_d,
    u,
    v,
)


def affine_form(L_c_dd):
    """A and B of Eq (23) from the reduced L_c-ddot."""
    if sp.diff(L_c_dd, u, 2) != 0:
        raise ValueError("L_c-ddot is not affine in u")
    A = sp.factor(sp.diff(L_c_dd, u))
    B = sp.factor(L_c_dd.subs(u, 0))
    return A, B


def outer_loop():
    """Eq (25): the PD outer loop v."""
    return L_d_dd + K_D * (L_d_d - L_c_d) + K_P * (L_d - L_c)


def desired():
    """Eq (26) and its first two time derivatives: L_d, L_d-dot, L_d-ddot."""
    L_d_t = A_m * sp.sin(2 * sp.pi * f_c * t)
    return [L_d_t, sp.diff(L_d_t, t), sp.diff(L_d_t, t, 2)]


def desired_phase_reset():
    """The phase-reset drive: Eq (26) restarted at every impact, L_d = A_m sin(2 pi f_c tau
    + phase_0), tau the time since the last impact (or the start), and its first two
    derivatives; Eq (26) itself at tau = t, phase_0 = 0 (checked)."""
    L_d_tau = A_m * sp.sin(2 * sp.pi * f_c * tau + phase_0)
    out = [L_d_tau, sp.diff(L_d_tau, tau), sp.diff(L_d_tau, tau, 2)]
    if any(sp.simplify(a.subs({tau: t, phase_0: 0}) - b) != 0 for a, b in zip(out, desired())):
        raise AssertionError("the phase reset at phase_0 = 0 is not Eq (26) restarted")
    if sp.simplify(out[2] + (2 * sp.pi * f_c) ** 2 * out[0]) != 0:
        raise AssertionError("the phase reset's L_d is not on Eq (26)'s ODE")
    return out


def desired_fourier():
    """The Fourier drive: a general periodic waveform in the time since the last impact,
    L_d = L_0 + sum_k (a_k cos(2 pi k f_c tau) + b_k sin(2 pi k f_c tau)), k = 1..3,
    restarted at every impact like the phase reset, and its first three derivatives (the
    third, the jerk, enters the rate of Eq 25's v). The phase reset is its special case
    L_0 = a2 = a3 = b2 = b3 = 0, a1 = A_m sin(phase_0), b1 = A_m cos(phase_0) (checked)."""
    L_d_tau = L_0 + sum(a * sp.cos(2 * sp.pi * (i + 1) * f_c * tau)
                        + b * sp.sin(2 * sp.pi * (i + 1) * f_c * tau)
                        for i, (a, b) in enumerate(zip(FOURIER_A, FOURIER_B)))
    out = [sp.diff(L_d_tau, tau, n) for n in range(4)]
    special = {L_0: 0, FOURIER_A[0]: A_m * sp.sin(phase_0), FOURIER_B[0]: A_m * sp.cos(phase_0),
               **{s: 0 for s in FOURIER_A[1:] + FOURIER_B[1:]}}
    if any(sp.simplify(sp.expand_trig(a.subs(special) - b)) != 0
           for a, b in zip(out, desired_phase_reset())):
        raise AssertionError("the Fourier drive does not contain the phase reset")
    return out


def jerk_gains(A, B, theta1_dd):
    """What the rates of u and of lambda2 under the tracking owe to L_d's jerk beyond the
    sinusoid's: control_rate and rate_under_tracking(lambda2) take L_d-dddot =
    -(2 pi f_c)^2 L_d-dot (Eq 26's); for another waveform each rate gains its coefficient of
    L_d-dddot (d/dv of u = (v - B)/A and of lambda2's compact form) times the excess jerk
    L_d-dddot + (2 pi f_c)^2 L_d-dot. Checked: each rate, with the jerk as a symbol, is
    linear in it with exactly this coefficient."""
    lam = lambda2_zero_dynamics_compact()
    gains = []
    for expr in ((v - B) / A, lam):
        gain = sp.diff(expr, v).subs(v, outer_loop())
        general = _rate_with_jerk(expr, theta1_dd)
        sinusoid = rate_under_tracking(expr, theta1_dd)
        excess = L_d_ddd + (2 * sp.pi * f_c) ** 2 * L_d_d
        if sp.simplify(general - sinusoid - gain * excess) != 0:
            raise AssertionError("a rate under tracking is not linear in L_d's jerk")
        gains.append(gain)
    return gains


def _rate_with_jerk(expr, theta1_dd):
    """rate_under_tracking with L_d-dddot left as the symbol L_d_ddd."""
    rate_v = K_D * (L_d_dd - outer_loop()) + K_P * (L_d_d - L_c_d) + L_d_ddd
    rate = (sp.diff(expr, theta1) * theta1_d + sp.diff(expr, theta1_d) * theta1_dd
            + sp.diff(expr, L_c) * L_c_d + sp.diff(expr, v) * rate_v)
    return rate.subs(v, outer_loop())


def spring():
    """The passive drive: a spring and damper in the rail, u = -k (L_c - L_0) - c L_c-dot,
    with its gradient in (L_c, L_c-dot) (the return map's variations, the rate of u)."""
    law = -k * (L_c - L_0) - c * L_c_d
    return [law, sp.diff(law, L_c), sp.diff(law, L_c_d)]


def spring_potential():
    """k (L_c - L_0)^2 / 2: with c = 0, u L_c-dot = -d/dt of it (checked), so E plus it is
    conserved between impacts (dE/dt = u L_c-dot, derive/energy.py)."""
    U = k * (L_c - L_0) ** 2 / 2
    if sp.simplify(spring()[0].subs(c, 0) * L_c_d + sp.diff(U, L_c) * L_c_d) != 0:
        raise AssertionError("the spring's power is not minus the rate of its potential")
    return U


def control_law(A, B):
    """Eq (24) with v of Eq (25): u in terms of the state and L_d, its derivatives."""
    return sp.factor((outer_loop() - B) / A)


def closed_loop(expr, A, B):
    """An expression of the reduced model with u replaced by the control law (composed)."""
    return expr.subs(u, control_law(A, B))



def zero_dynamics(expr, A, B):
    """An expression of the reduced model (the theta1 row of Eq 10, lambda2) once the
    tracking imposes L_c-ddot = v (Eqs 24-25): u = (v - B)/A, as the derivation gives it."""
    return expr.subs(u, (v - B) / A)


def zero_dynamics_compact():
    """The same, in the form the pipeline proves equal to zero_dynamics: an inverted
    pendulum of length L driven by the wobbling mass's acceleration v along the frame,
    theta1-ddot = (g sin(theta1) - m_c/(m_c + m_w) v sin(theta1 - phi)) / L; it does not
    depend on theta1-dot."""
    return (g * sp.sin(theta1) - m_c / (m_c + m_w) * v * sp.sin(theta1 - phi)) / L


def lambda2_zero_dynamics_compact():
    """lambda2 of Section 2.1 under the same tracking, in the form the pipeline proves
    equal to zero_dynamics(lambda2): u cancels into the hub's radial balance,
    lambda2 = cos(theta1) (g cos(theta1) - L theta1_d^2 - m_c/(m_c + m_w) v cos(theta1 - phi))
              ((m_w + m_c) L3 - m_c L_c tan(theta1 - phi)) / (2 L3)."""
    radial = g * sp.cos(theta1) - L * theta1_d ** 2 - m_c / (m_c + m_w) * v * sp.cos(theta1 - phi)
    arm = (m_w + m_c) * L3 - m_c * L_c * sp.sin(theta1 - phi) / sp.cos(theta1 - phi)   # tan
    return sp.cos(theta1) * radial * arm / (2 * L3)


def outer_loop_rate():
    """dv/dt: Eq (25) differentiated under the tracking (L_c-ddot = v, v again by
    Eq 25), with L_d-dddot = -(2 pi f_c)^2 L_d_d (Eq 26): a function of the state and L_d."""
    return (K_D * (L_d_dd - outer_loop()) + K_P * (L_d_d - L_c_d)
            - (2 * sp.pi * f_c) ** 2 * L_d_d)


def rate_under_tracking(expr, theta1_dd):
    """d/dt of an expression of (theta1, L_c, theta1_d, v) along the zero dynamics: theta1
    by ``theta1_dd``, L_c by L_c_d, and v by outer_loop_rate. Then v itself by Eq (25):
    the result is a function of the state and L_d."""
    rate = (sp.diff(expr, theta1) * theta1_d + sp.diff(expr, theta1_d) * theta1_dd
            + sp.diff(expr, L_c) * L_c_d + sp.diff(expr, v) * outer_loop_rate())
    return rate.subs(v, outer_loop())


def control_rate(A, B, theta1_dd):
    """du/dt of Eqs (24)-(25) along the closed loop: u = (v - B)/A with L_c-ddot = v,
    differentiated by rate_under_tracking (theta1 by ``theta1_dd``, the zero dynamics; v by
    outer_loop_rate); a function of the state and L_d. It locates the extrema of u."""
    return rate_under_tracking((v - B) / A, theta1_dd)


#: The tracking error e = L_d - L_c and its rates, and the forcing's angular frequency.
e, e_d, e_dd = sp.symbols("e e_d e_dd", real=True)
omega = sp.Symbol("omega", positive=True)


def desired_ode():
    """Eq (26) as an ODE: L_d'' = a1 L_d' + a0 L_d, with a1 = 0 and a0 = -omega^2,
    omega = 2 pi f_c; returns (a1, a0, omega's definition), checked against desired()."""
    L_d_t, _, L_d_dd_t = desired()
    definition = 2 * sp.pi * f_c
    a1, a0 = sp.S.Zero, -omega ** 2
    if sp.simplify(L_d_dd_t - a0.subs(omega, definition) * L_d_t) != 0:
        raise AssertionError("Eq (26) is not L_d'' = -(2 pi f_c)^2 L_d")
    return a1, a0, definition


def _in_errors(expr):
    """An expression of L_c, L_c_d rewritten in e = L_d - L_c and e_d = L_d_d - L_c_d."""
    return sp.expand(expr.subs({L_c: L_d - e, L_c_d: L_d_d - e_d}))


def tracking_error_ode():
    """Eqs (24)-(25): with L_c'' = v, e'' = L_d'' - v = a1 e' + a0 e; returns (a1, a0)."""
    rhs = _in_errors(L_d_dd - outer_loop())
    a1, a0 = rhs.coeff(e_d), rhs.coeff(e)
    if sp.simplify(rhs - a1 * e_d - a0 * e) != 0:
        raise AssertionError(f"the tracking error's law is not linear homogeneous: {rhs}")
    return a1, a0


#: The terms of outer_loop_in_errors: (0 for L_d or 1 for e, derivative order).
ERROR_TERMS = ((0, 2), (0, 1), (0, 0), (1, 2), (1, 1), (1, 0))


def outer_loop_in_errors():
    """Eq (25) in the desired trajectory and the tracking error: v = L_d'' + K_D e' + K_P e,
    as {term of ERROR_TERMS: coefficient}, every term present."""
    v_e = _in_errors(outer_loop())
    names = dict(zip(ERROR_TERMS, (L_d_dd, L_d_d, L_d, e_dd, e_d, e)))
    out = {key: v_e.coeff(s) for key, s in names.items()}
    if sp.simplify(v_e - sum(c * names[key] for key, c in out.items())) != 0:
        raise AssertionError(f"v is not linear in L_d and e: {v_e}")
    return out
