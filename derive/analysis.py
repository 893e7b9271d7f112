"""What later work needs beyond the paper's equations: energy, Jacobians.

* The mechanical energy of the reduced model (I = 0), from the same
  positions as :mod:`derive.model`, with the stance tip as height reference;
  along the flow dE/dt = u L_c-dot, so E is conserved when u = 0.
* Jacobians of the reduced vector field (state x = (theta1, L_c, theta1_d,
  L_c_d)) and of the impact map, for variational equations and stability.
(t_w of Section 4.1, under both its readings, is derive/mid_stance.py's.)
"""
import sympy as sp

from . import model
from .reduction import CONFIGURATION, MASSES, stance_velocities
from .symbols import I1, I2, L_c, q_d, theta1, x1, x3, x_reduced, z1, z3


def on_stance(expr):
    """Substitute the stance configuration, its velocities (Eq 8) and frame position."""
    closure = sp.solve(list(model.frame_end(1) - model.hub(1)), [x3, z3], dict=True)[0]
    sub = dict(CONFIGURATION)
    sub.update({a: b for a, b in zip(q_d, stance_velocities()) if a in q_d[:9]})
    sub.update(MASSES)
    sub.update({I1: 0, I2: 0})
    expr = expr.xreplace(closure).xreplace(sub)
    return expr.xreplace({x1: 0, z1: 0})


def energy():
    """E = T + V on the stance manifold, constants dropped (Eqs 8, 28-35)."""
    T = on_stance(model.kinetic_energy())
    V = on_stance(model.potential_energy())
    V = V - V.subs({theta1: sp.pi / 2, L_c: 0})       # drop the constant part
    return sp.factor_terms(sp.simplify(sp.expand(T + V)))


def energy_rate(E, flow):
    """dE/dt along the reduced flow (x_dot = flow)."""
    return sp.simplify(sum(sp.diff(E, a) * b for a, b in zip(x_reduced, flow)))


def jacobian(vector, wrt=x_reduced):
    """Jacobian of a vector of expressions with respect to the reduced state."""
    return sp.Matrix(vector).jacobian(sp.Matrix(wrt)).applyfunc(sp.factor)
