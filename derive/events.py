"""The events of the hybrid walker, as functions of the state: where each one fires.

* The impact (Section 2.2): the landing leg, 2 alpha behind the stance leg, touches
  the slope; its tip's height above the slope vanishes at theta1 = phi + alpha.
* Falling backward: theta1 back at the posture the step began in, theta1+ of Eq (21)
  (the landing leg of the last impact behind the stance leg again).
* Mid-stance (Section 4.1, derive/mid_stance.py): theta1 = theta1_w, the body's CoM
  farthest from the floor, and theta1 = theta1_w_vertical, highest in the vertical.
* Beyond the paper, two limits of the machine: the rail of the wobbling mass, L_rail
  long and centred on the frame (L_c = 0, the start of Eq 27), ends at
  |L_c| = L_rail / 2; the actuator delivers at most |u| = u_max. Each limit is a
  margin that falls through zero when it is reached.
"""
import sympy as sp

from . import model
from .symbols import L_c, L_rail, alpha, phi, theta1, theta3, u, u_max, x1, z1


def landing_height():
    """Height of the landing leg's tip above the slope through the stance tip (x1, z1):
    along the slope's upward normal (sin phi, cos phi), with the frame along the slope."""
    normal = sp.Matrix([sp.sin(phi), sp.cos(phi)])
    tip = model.next_tip(1).xreplace({theta3: phi}) - sp.Matrix([x1, z1])
    return sp.simplify((normal.T * tip)[0])


def theta1_at_impact():
    """The theta1 where the landing leg touches the slope: landing_height is a product
    whose one factor in theta1 is a sine; its zero within the stance,
    phi < theta1 < phi + pi/2 (checked at Table 1's slope and 8 legs)."""
    _, factors = sp.factor_list(landing_height())
    sines = [f.args[0] for f, _ in factors if theta1 in f.free_symbols and isinstance(f, sp.sin)]
    if len(sines) != 1:
        raise ValueError(f"the landing height is not one sine in theta1: {factors}")
    sample = {phi: sp.Rational(7, 100), alpha: sp.pi / 8}
    roots = [sp.solve(sines[0] + k * sp.pi, theta1)[0] for k in (-1, 0, 1)]
    inside = [r for r in roots if 0 < (r - phi).subs(sample) < sp.pi / 2]
    if len(inside) != 1:
        raise ValueError(f"no unique touchdown of the landing leg: {roots}")
    return inside[0]


def guard(level):
    """theta1 - level, kept in that form (not re-sorted), so that the C reads
    theta1 - (level) as the event's definition does."""
    return theta1 - sp.UnevaluatedExpr(level)


def rail_margin():
    """How far the wobbling mass is from the nearer end of its rail: L_rail/2 - |L_c|."""
    return L_rail / 2 - sp.Abs(L_c)


def force_margin():
    """How far the actuator force is from its limit: u_max - |u| (u of Eq 1)."""
    return u_max - sp.Abs(u)
