"""The design method: the best gait over varied parameters under limits (a grid, SLSQP
from its best points, the KKT conditions and their Lagrange multipliers, what ends the gait
at a box's edge, whether Eq (27)'s start reaches it, a start-up schedule onto it), the
speed-cost front, and the design questions answered and saved.

``optimize`` and ``pareto`` are the entry points; their results are ``Optimum`` and
``Front``.
"""
from .front import Front, pareto
from .optimizer import NoFeasibleDesign, Optimum, optimize
from .startup import Startup, startup

__all__ = ["Front", "NoFeasibleDesign", "Optimum", "Startup", "optimize", "pareto", "startup"]
