"""The full 10-DOF model of Section 2.1, built from geometry and energy.

Positions (Fig. 1, read off the structure of Appendix A and of J_I):
each rimless wheel i = 1, 2 has its stance-leg tip at (x_i, z_i) and its hub,
where its mass m_i sits, at (x_i + L sin theta_i, z_i + L cos theta_i); the
body frame's CoM is (x3, z3), its ends, where the hubs are pinned, at
(x3 -+ L3 cos theta3, z3 +- L3 sin theta3); the wobbling mass rides a rail
perpendicular to the frame, L_c below its centre:
(x3 - L_c sin theta3, z3 - L_c cos theta3).  As in Eq (31) the frame itself
has no moment of inertia.

From these alone come M(q) and h(q, qdot) by Euler-Lagrange (the second,
independent route to Appendix A), the stance constraint Jacobian J(q) and the
impact Jacobian J_I(q) (gradients of the constraint positions), and S (Eq 1).
"""
import functools

import sympy as sp

from .algebra import DerivationError
from .symbols import (
    I1,
    I2,
    L3,
    L,
    L_c,
    alpha,
    g,
    m1,
    m2,
    m3,
    m_c,
    q,
    q_d,
    q_dd,
    theta1,
    theta2,
    theta3,
    x1,
    x2,
    x3,
    z1,
    z2,
    z3,
)


def _wheel(i):
    if i not in (1, 2):
        raise DerivationError(f"wheel must be 1 (rear) or 2 (fore), got {i!r}")
    return {1: (x1, z1, theta1), 2: (x2, z2, theta2)}[i]


def alpha_for(legs):
    """Half the inter-leg angle of a rimless wheel with ``legs`` legs: 2 alpha = 2 pi / legs."""
    if isinstance(legs, bool) or not isinstance(legs, int) or legs < 3:
        raise DerivationError(f"legs must be an integer >= 3 (a wheel that can roll), got {legs!r}")
    return sp.pi / legs


def hub(i):
    """Hub (wheel CoM) of wheel i from its stance-leg tip."""
    x, z, th = _wheel(i)
    return sp.Matrix([x + L * sp.sin(th), z + L * sp.cos(th)])


def frame_end(i):
    """The rear (i = 1) and fore (i = 2) ends of the body frame."""
    _wheel(i)
    sign = {1: -1, 2: 1}[i]
    return sp.Matrix([x3 + sign * L3 * sp.cos(theta3), z3 - sign * L3 * sp.sin(theta3)])


def wobbling_mass():
    """Position of m_c, L_c along the frame's downward normal."""
    return sp.Matrix([x3 - L_c * sp.sin(theta3), z3 - L_c * sp.cos(theta3)])


def next_tip(i):
    """Tip of the leg 2*alpha behind the stance leg of wheel i: the landing leg."""
    _, _, th = _wheel(i)
    return hub(i) - L * sp.Matrix([sp.sin(th - 2 * alpha), sp.cos(th - 2 * alpha)])


def _rate(expr):
    """d/dt of an expression in q, qdot (chain rule; qddot where qdot appears)."""
    pairs = zip([*q, *q_d], [*q_d, *q_dd])
    return sum((sp.diff(expr, a) * b for a, b in pairs), sp.zeros(*expr.shape)
               if isinstance(expr, sp.MatrixBase) else sp.S.Zero)


def kinetic_energy():
    """T: translation of the four masses plus the wheels' rotation (I1, I2)."""
    bodies = [(m1, hub(1)), (m2, hub(2)), (m3, sp.Matrix([x3, z3])), (m_c, wobbling_mass())]
    T = sum(m * (_rate(p).T * _rate(p))[0] for m, p in bodies) / 2
    return sp.expand(T + (I1 * q_d[2] ** 2 + I2 * q_d[5] ** 2) / 2)


def potential_energy():
    """V: gravity along -z on the four masses."""
    heights = [(m1, hub(1)[1]), (m2, hub(2)[1]), (m3, z3), (m_c, wobbling_mass()[1])]
    return sum(m * g * z for m, z in heights)


def lagrange_M_h():
    """M(q) and h(q, qdot) of Eq (1) by Euler-Lagrange.

    d/dt dT/dqdot - dT/dq + dV/dq = M qddot + h: M is the Hessian of T in qdot,
    h holds the Coriolis, centrifugal and gravity terms (Eqs 28-35). Derived once a
    process (a dozen callers, seconds each); each caller gets matrices of its own.
    """
    M, h = _lagrange_M_h()
    return M.copy(), h.copy()


@functools.cache
def _lagrange_M_h():
    T, V = kinetic_energy(), potential_energy()
    p = sp.Matrix([sp.diff(T, a) for a in q_d])
    M = p.jacobian(q_d)
    h = p.jacobian(q) * q_d - sp.Matrix([sp.diff(T, a) for a in q]) \
        + sp.Matrix([sp.diff(V, a) for a in q])
    return M.applyfunc(sp.simplify), h.applyfunc(lambda e: sp.factor_terms(sp.simplify(e)))


def S():
    """Input matrix of Eq (1): u acts along L_c only."""
    return sp.Matrix([0] * 9 + [1])


def _closure():
    """Hubs pinned to the frame ends: the four rows shared by J and J_I."""
    return sp.Matrix([*(hub(1) - frame_end(1)), *(hub(2) - frame_end(2))])


def stance_constraints():
    """Eq (2) in position form: both stance tips fixed, both hubs on the frame."""
    return sp.Matrix([x1, z1, x2, z2, *_closure()])


def impact_constraints():
    """Eq (12) in position form: the landing tips fixed, both hubs on the frame."""
    return sp.Matrix([*next_tip(1), *next_tip(2), *_closure()])


def J():
    """Stance constraint Jacobian J(q), 8 x 10 (Eq 2)."""
    return stance_constraints().jacobian(q)


def J_I():
    """Impact Jacobian J_I(q), 8 x 10 (under Eq 12)."""
    return impact_constraints().jacobian(q)


def J_d_q_d():
    """Jdot(q, qdot) qdot of Eq (3): d/dt (J qdot) with qddot held out."""
    Jq = J() * q_d
    return Jq.jacobian(q) * q_d
