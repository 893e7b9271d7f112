"""The two readings of mid-stance, t_w of Section 4.1, as properties of the geometry.

Section 4.1 defines t_w as the instant at which "the perpendicular distance between the
CoM position of the CRW body and the floor is maximized". The body's CoM (x3, z3) is
carried by the stance hub, so both readings below depend on theta1 alone:

* floor (the text's): the CoM's distance from the slope line through the stance tip,
  along the slope's upward normal (sin phi, cos phi); largest at theta1 = phi.
* vertical: the CoM's height above the stance tip; largest at theta1 = 0, the stance
  leg upright. This is the reading that reproduces the paper's Figs 7 and 11.

Each instant is proved a strict maximum within the stance: d' = 0 with d'' < 0, the only
such point.
"""
import sympy as sp

from . import model
from .reduction import CONFIGURATION
from .symbols import phi, theta1, x1, x3, z1, z3


def body_com():
    """The CRW body's CoM (x3, z3) from the stance tip (x1, z1): the frame's rear end
    pinned at the stance hub, in the stance configuration (theta2 = theta1,
    theta3 = phi)."""
    closure = sp.solve(list(model.frame_end(1) - model.hub(1)), [x3, z3], dict=True)[0]
    com = sp.Matrix([x3, z3]).xreplace(closure).xreplace(CONFIGURATION)
    return com - sp.Matrix([x1, z1])


def floor_distance():
    """Perpendicular distance from the CRW body's CoM to the slope line (the text's
    reading): the floor passes through the stance tip with direction (cos phi, -sin phi),
    so its upward normal is (sin phi, cos phi)."""
    return sp.simplify((sp.Matrix([sp.sin(phi), sp.cos(phi)]).T * body_com())[0])


def vertical_height():
    """Height of the CRW body's CoM above the stance tip, along the vertical (the
    figures' reading)."""
    return sp.simplify(body_com()[1])


def theta1_at_top(d):
    """The theta1 where d is largest within a stance: d' = 0 with d'' < 0, the only such
    point."""
    candidates = sp.solve(sp.diff(d, theta1), theta1)
    tops = [c for c in candidates if sp.simplify(sp.diff(d, theta1, 2).subs(theta1, c)).is_negative]
    if len(tops) != 1:
        raise ValueError(f"no unique maximum of {d}: {candidates}")
    return tops[0]
