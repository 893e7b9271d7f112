"""The energy balance of a step: the actuator's work, gravity's work and the impact loss.

From the reduced model of Eq (10) (Appendix A with I1, I2 -> 0), on the stance
manifold of Eq (8):

* E = T + V, the kinetic energy T and the potential V of gravity (the stance tip at
  height zero, the constant of analysis.energy dropped alike);
* gravity's power is -m g z-dot summed over the four masses, which is -dV/dt by the
  chain rule: gravity's work over a flow is the potential's decrease V(a) - V(b);
* along Eq (10), dT/dt = u L_c-dot + gravity's power, i.e. dE/dt = u L_c-dot: the
  constraint forces (lambda of Eq 4) do no work, and P = u L_c-dot is the actuator's
  power on the wobbling mass;
* at an impact (Eqs 16, 20, 21) the loss T(x-) - T(x+) is 1/2 (qdot- - qdot+)^T M
  (qdot- - qdot+) (Carnot's theorem for a plastic impact; the cross term vanishes since
  G_I^T M (qdot+ - qdot-) = 0 is the momentum balance itself), hence >= 0: M is the
  Hessian of a sum of squares.

Per step (from just after one impact to just after the next) these add up to the balance
T(after the impact) - T(start) = gravity's work + the actuator's work - the impact loss.
"""
import sympy as sp

from . import analysis, model
from .impact import IMPACT, impact_field, momentum_route, reset
from .reduction import MASSES, at_point, stance_velocities, substitutions
from .symbols import I1, I2, L_c, L_c_d, g, m1, m2, m3, m_c, q_d, theta1, theta1_d, u, z3


def kinetic():
    """T on the stance manifold (Eqs 8, 28-31), I1 = I2 = 0."""
    return sp.factor_terms(sp.simplify(sp.expand(analysis.on_stance(model.kinetic_energy()))))


def potential():
    """V of gravity on the stance manifold (Eqs 32-35), the constant of analysis.energy
    dropped (V = 0 at theta1 = pi/2, L_c = 0)."""
    V = analysis.on_stance(model.potential_energy())
    return sp.simplify(V - V.subs({theta1: sp.pi / 2, L_c: 0}))


def gravity_power():
    """Gravity's power on the four masses, -g (m1 z1-dot + m2 z2-dot + m3 z3-dot + m_c
    z_c-dot) at the hubs, the frame's centre and the wobbling mass, on the stance manifold."""
    heights = [(m1, model.hub(1)[1]), (m2, model.hub(2)[1]), (m3, z3),
               (m_c, model.wobbling_mass()[1])]
    power = -g * sum(m * model._rate(sp.Matrix([z]))[0] for m, z in heights)
    return sp.simplify(analysis.on_stance(power))


def rate(expr, flow):
    """d/dt of an expression of the reduced state along x-dot = flow (Eq 10)."""
    return analysis.energy_rate(expr, flow)


def power():
    """The actuator's power on the wobbling mass, u L_c-dot (u the force along the rail,
    Eq 1)."""
    return u * L_c_d


def impact_loss_check(points):
    """T(x-) - T(x+) = 1/2 (qdot- - qdot+)^T M (qdot- - qdot+) at the impact (Eqs 13-21),
    exactly at ``points`` (derive.reduction.rational_point over phi and alpha), with the
    reduced T at x- (theta1 = phi + alpha) and at x+ (Eq 21: theta1 = phi - alpha, and
    theta1_d+, L_c_d+ of Eqs 16, 20) each equal to the full T of qdot- and of qdot+.

    Returns the reduced loss T(x-) - T(x+) as an expression of (L_c, theta1_d, L_c_d)."""
    T_red = kinetic()
    plus = momentum_route()
    field = impact_field()
    qd_plus = sp.Matrix([field.expr(e, factor=False) for e in plus])
    qd_minus = stance_velocities().xreplace(IMPACT)
    M, _ = model.lagrange_M_h()
    sub = substitutions(stance_velocities())
    sub = {a: b for a, b in sub.items() if a not in q_d}
    sub.update(MASSES)
    sub.update({I1: 0, I2: 0})
    M0 = M.xreplace(sub).xreplace(IMPACT)
    T_full = model.kinetic_energy().xreplace(sub).xreplace(IMPACT)
    theta1_plus = reset(theta1)["theta1_plus"].xreplace(IMPACT)
    x_minus = {theta1: IMPACT[theta1]}
    x_plus = {theta1: theta1_plus, theta1_d: qd_plus[2], L_c_d: qd_plus[9]}
    T_minus = T_red.xreplace(x_minus)
    T_plus = T_red.xreplace(x_plus)
    delta = qd_minus - qd_plus
    for pt in points:
        full_minus = at_point(T_full.xreplace(dict(zip(q_d, qd_minus))), pt)
        full_plus = at_point(T_full.xreplace(dict(zip(q_d, qd_plus))), pt)
        carnot = at_point((delta.T * M0 * delta)[0] / 2, pt)
        red_minus, red_plus = at_point(T_minus, pt), at_point(T_plus, pt)
        for name, a, b in (("T(x-)", red_minus, full_minus), ("T(x+)", red_plus, full_plus),
                           ("T(x-) - T(x+)", red_minus - red_plus, carnot)):
            if sp.simplify(a - b) != 0:
                raise AssertionError(f"{name}: the reduced and the full kinetic energy differ")
    return T_minus - T_plus

