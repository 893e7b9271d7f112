"""The collision of Section 2.2: Eqs (13)-(22).

At impact theta1^- = phi + alpha (the landing legs touch the slope), the
wheels are synchronised and the frame is parallel to the slope, and the
pre-impact velocities are those of Eq (8).  Two routes again:

The momentum route gives the closed forms: with qdot^+ = G_I nu^+, G_I
spanning the null space of J_I, the impulse J_I^T lambda_I drops out of
G_I^T M (qdot^+ - qdot^-) = 0, solved at I1 = I2 = 0 directly.

The paper's route, Eq (13), needs M^-1: it runs with I1 = eps, I2 = k eps and
eps -> 0 at exact rational points, as in :mod:`derive.reduction`.
"""
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from . import model
from .algebra import TrigField, solve
from .reduction import (
    CONFIGURATION,
    MASSES,
    NU,
    at_point,
    eps,
    k,
    limit_vector,
    null_space_velocities,
    stance_velocities,
)
from .symbols import (
    I1,
    I2,
    L3,
    L,
    L_c,
    L_c_d,
    alpha,
    beta,
    m1,
    m_c,
    m_w,
    phi,
    q_d,
    theta1,
    theta1_d,
)

#: The instant of impact: the guard theta1 = phi + alpha, Section 2.2.
IMPACT = {theta1: phi + alpha}
#: Names of the elements of qdot^+, Eqs (14)-(20).
PLUS_NAMES = [n.name + "_plus" for n in q_d]


def impact_field():
    """Rational functions in sin/cos of phi, alpha and the other symbols."""
    return TrigField([phi, alpha], [L_c, theta1_d, L_c_d, m1, m_w, m_c, L, L3])


def _pre_impact():
    """qdot^- (Eq 8 at the guard) and the substitution of the configuration."""
    sub = dict(CONFIGURATION)
    sub.update(MASSES)
    qd_minus = stance_velocities().xreplace(IMPACT)
    return qd_minus, sub


def post_impact_velocities():
    """The null space of J_I at the guard: qdot^+ in terms of nu^+ = (theta1_d, L_c_d)."""
    at_guard = {a: b.xreplace(IMPACT) for a, b in CONFIGURATION.items()}
    return null_space_velocities(model.J_I().xreplace(IMPACT), at_guard)


def momentum_route():
    """qdot^+ (Eqs 14-20) as field elements, in terms of qdot^- = (theta1_d, L_c_d)."""
    F = impact_field()
    M, _ = model.lagrange_M_h()
    qd_minus, sub = _pre_impact()
    sub.update({I1: 0, I2: 0})
    M0 = F.matrix(M.xreplace(sub).xreplace(IMPACT))
    G = F.matrix(post_impact_velocities().jacobian(NU))
    nu_plus, _ = solve(F, (G.transpose() * M0 * G).to_list(),
                       (G.transpose() * M0 * F.matrix(qd_minus)).to_list())
    qd_plus = G * DomainMatrix(nu_plus, (2, 1), F.domain)
    return [F.normal(e) for e in qd_plus.to_list_flat()]


def paper_route_at(point):
    """Eq (13) at an exact rational point, I1 = eps, I2 = k eps, then eps -> 0."""
    F = TrigField([], [eps, k])
    M, _ = model.lagrange_M_h()
    qd_minus, sub = _pre_impact()
    sub.update({I1: eps, I2: k * eps})

    def here(mat):
        return F.matrix(at_point(mat.xreplace(sub).xreplace(IMPACT), point))

    Md, JI, qm = here(M), here(model.J_I()), here(qd_minus)
    Minv = Md.inv()
    n = Md.shape[0]
    P = Md.eye(n, F.domain) - Minv * JI.transpose() * (JI * Minv * JI.transpose()).inv() * JI
    return limit_vector(P * qm, F)


def R_from(theta1_d_plus):
    """Eq (22): R(alpha, beta) = theta1_d^+ / theta1_d^- with m_c = beta m_w."""
    ratio = sp.cancel(theta1_d_plus / theta1_d)
    if theta1_d in ratio.free_symbols or L_c_d in ratio.free_symbols:
        raise ValueError(f"theta1_d^+ is not proportional to theta1_d^-: {theta1_d_plus}")
    return sp.simplify(sp.factor(ratio.subs(m_c, beta * m_w)))


def reset(theta1_minus):
    """Eq (21): leg exchange: the landing leg, 2 alpha behind, becomes the stance leg."""
    return {"theta1_plus": theta1_minus - 2 * alpha, "L_c_plus": L_c}
