"""Where the bodies are (Fig 1), in the reduced coordinates of Eq (10): the points a
drawing of the walker needs, from the positions of derive/model.py.

The rear stance tip is the origin (x1 = z1 = 0); the wheels turn together
(theta2 = theta1) and the frame lies along the slope (theta3 = phi), as in Eq (8).
The hubs pinned to the frame's ends then fix the frame's CoM (x3, z3) and the fore
stance tip (x2, z2), which must lie on the slope, 2 L3 down it from the rear tip.
"""
import sympy as sp

from . import model
from .algebra import DerivationError
from .reduction import CONFIGURATION
from .symbols import L3, phi, x1, x2, x3, z1, z2, z3

#: The points, in the order of crw_positions' outputs (x, then z, of each).
POINTS = ("rear hub", "fore hub", "body CoM", "wobbling mass", "fore tip", "landing tip")


def stance():
    """Each point of POINTS as a 2-vector in (theta1, L_c) and the parameters.

    Raises
    ------
    DerivationError
        The fore tip does not lie on the slope 2 L3 from the rear tip.
    """
    tips = {x1: 0, z1: 0}
    rear = sp.solve(list(model.frame_end(1) - model.hub(1)), [x3, z3], dict=True)[0]
    fore = sp.solve(list(model.frame_end(2) - model.hub(2)), [x2, z2], dict=True)[0]

    def reduced(vector):
        return sp.simplify(vector.xreplace(fore).xreplace(rear).xreplace(tips)
                           .xreplace(CONFIGURATION))

    points = dict(zip(POINTS, map(reduced, (
        model.hub(1), model.hub(2), sp.Matrix([x3, z3]), model.wobbling_mass(),
        sp.Matrix([x2, z2]), model.next_tip(1)))))
    tip = points["fore tip"]
    if sp.simplify(tip - 2 * L3 * sp.Matrix([sp.cos(phi), -sp.sin(phi)])) != sp.zeros(2, 1):
        raise DerivationError(f"the fore tip {list(tip)} is not 2 L3 down the slope")
    return points


def flat(points):
    """The points as one column (x, z of each in POINTS' order), for the generator."""
    return sp.Matrix([c for name in POINTS for c in points[name]])
