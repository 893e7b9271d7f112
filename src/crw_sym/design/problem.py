"""A design problem as data: the objective, the varied parameters and their bounds, the
constraints, written g >= 0, and the scaling the optimiser works in.

The quantities of a gait are its Efficiency (crw_sym.core.efficiency) and those of
design.grid.quantities: the Floquet multipliers' largest modulus, the fold's test
function and the rail it uses. Each constraint bounds one of them (CONSTRAINTS); the
objective is one of OBJECTIVES.

The gait's existence is a constraint like the others. An n:m gait (or an autonomous one)
ends in a fold, where a real multiplier reaches +1 and the stable gait meets an unstable
one; beyond it there is no gait. Its test function D = prod (1 - mu_i) (positive on the
stable side) falls as the square root of the distance to the fold, so D / (2 |grad D|)
is that distance to first order, with the fold's unit normal as its gradient: the
constraint ``fold``, g = that distance (in shares of the varied ranges) minus the margin
asked for, is smooth up to the fold, where SLSQP and the KKT conditions can see it.
The stability constraint then watches the other multipliers (a flip through -1, a
torus: a complex pair on the unit circle) when rho >= 1; with a margin rho < 1 every
multiplier.
"""
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields

import numpy as np

from ..core import quantities as table
from ..core.params import RANGES, Params
from ..gait.orbits import impacts
from ..util import checks

#: The objectives: the quantities with a sense (core.quantities: their senses and units).
OBJECTIVES = tuple(name for name, q in table.QUANTITIES.items() if q.sense)

#: The constraints: name -> (quantity, +1 for quantity >= limit or -1 for <=, the limit's
#: field of Constraints); g = sign (quantity - limit) >= 0, in the quantity's unit.
CONSTRAINTS = {"stability": ("multiplier", -1, "rho"),
               "fold": ("fold_distance", +1, "fold_margin"),
               "lambda2": ("lambda2_min", +1, "lambda2_margin"),
               "force": ("u_peak", -1, "u_max"),
               "rail": ("travel", -1, "rail"),
               "speed": ("speed", +1, "speed_min"),
               "cost": ("cost_of_transport", -1, "cost_max")}


def unit(name: str) -> str:
    """The unit of a parameter (Params.RANGES: a design varies parameters, and ``k`` is
    the spring's stiffness, not a step's index), a quantity (core.quantities.unit) or a
    limit of Constraints: that of the quantity it bounds (speed_min: m/s).

    Raises
    ------
    KeyError
        If ``name`` is none of these.
    """
    if name in RANGES:
        return RANGES[name][2]
    bounded = {limit: q for q, _, limit in CONSTRAINTS.values()}
    return table.unit(bounded.get(name, name))


#: A scaled constraint within ACTIVE of zero binds (about the trust region's least size,
#: design.BOX_MIN); a point is feasible down to -FEASIBLE.
ACTIVE = 1e-3
FEASIBLE = 1e-7


@dataclass(frozen=True)
class Constraints:
    """The limits of a design, each off at its default but the stability.

    Parameters
    ----------
    rho : float
        Largest |Floquet multiplier| allowed, > 0 (1: stable; less: a margin). Default 1.
    lambda2_margin : float
        Least rear-tip ground reaction lambda2 over the gait [N]; default 0.
    u_max : float
        Largest |u| over the gait [N], > 0; default inf (no limit).
    rail : float
        Largest travel L_c_max - L_c_min of the wobbling mass [m], > 0; default inf.
    speed_min : float
        Least speed [m/s], >= 0; default 0.
    cost_max : float
        Largest cost of transport, > 0; default inf.
    fold_margin : float
        Least distance to the gait's fold, in shares of the varied parameters' ranges
        (the scaled variables), >= 0; default 0 (the gait exists).
    """

    rho: float = 1.0
    fold_margin: float = 0.0
    lambda2_margin: float = 0.0
    u_max: float = math.inf
    rail: float = math.inf
    speed_min: float = 0.0
    cost_max: float = math.inf

    def __post_init__(self):
        for name, low, low_open, finite in (("rho", 0.0, True, True),
                                            ("fold_margin", 0.0, False, True),
                                            ("lambda2_margin", -math.inf, False, True),
                                            ("u_max", 0.0, True, False),
                                            ("rail", 0.0, True, False),
                                            ("speed_min", 0.0, False, True),
                                            ("cost_max", 0.0, True, False)):
            object.__setattr__(self, name, checks.real(name, getattr(self, name), low,
                                                       low_open=low_open, finite=finite))

    def on(self) -> tuple[str, ...]:
        """The constraints in force (CONSTRAINTS): stability, the fold and lambda2
        always, the others when their limit is finite and not zero."""
        return tuple(name for name, (_, _, limit) in CONSTRAINTS.items()
                     if name in ("stability", "fold", "lambda2")
                     or math.isfinite(getattr(self, limit)) and getattr(self, limit) != 0)

    def record(self) -> dict[str, float]:
        """The limits in force as a dict (JSON-safe: no inf)."""
        return {CONSTRAINTS[name][2]: getattr(self, CONSTRAINTS[name][2]) for name in self.on()}


def constraints_from(value: "Constraints | Mapping[str, float] | None") -> Constraints:
    """``value`` as Constraints: a Constraints, a dict of its fields, or None."""
    if value is None or isinstance(value, Constraints):
        return value or Constraints()
    checks.instance("constraints", value, Mapping, "a Constraints or a mapping of limits")
    allowed = [f.name for f in fields(Constraints)]
    for name in value:
        if name not in allowed:
            raise ValueError(f"constraints: {name!r} = {value[name]!r}: unknown constraint; "
                             f"must be one of {', '.join(allowed)}")
    return Constraints(**value)


@dataclass(frozen=True)
class Problem:
    """An objective over bounded parameters, under Constraints (see ``problem``)."""

    objective: str
    bounds: tuple[tuple[str, tuple[float, float]], ...]
    constraints: Constraints
    gait: tuple[int, ...]
    base: Params

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.bounds)

    @property
    def autonomous(self) -> bool:
        """An n-step autonomous gait (free period), not an n:m forced one."""
        return len(self.gait) == 1

    def _low_span(self):
        low = np.array([b[0] for _, b in self.bounds])
        return low, np.array([b[1] for _, b in self.bounds]) - low

    def scaled(self, x) -> np.ndarray:
        low, span = self._low_span()
        return (np.asarray(x, dtype=float) - low) / span

    def unscaled(self, s) -> np.ndarray:
        low, span = self._low_span()
        return low + np.asarray(s, dtype=float) * span

    def x_dict(self, x) -> dict[str, float]:
        return {name: float(v) for name, v in zip(self.names, x)}

    @property
    def sense(self) -> float:
        """-1 for an objective to maximise (core.quantities.sense), +1 to minimise."""
        return -1.0 if table.sense(self.objective) == "maximise" else 1.0

    def value(self, quantities) -> float:
        return float(quantities[self.objective])

    def minimised(self, quantities) -> float:
        """The objective as minimised: -speed, or the cost itself."""
        return self.sense * self.value(quantities)

    def quantity(self, name: str) -> str:
        """The quantity the constraint ``name`` bounds: for the stability with rho >= 1,
        ``flip_torus`` (a real multiplier reaching +1 is the fold's)."""
        if name == "stability" and self.constraints.rho >= 1.0:
            return "flip_torus"
        return CONSTRAINTS[name][0]

    def _fold(self, point) -> tuple[float, np.ndarray]:
        """The distance to the fold in the scaled variables, D / (2 |grad_s D|), and its
        gradient in x, the unit normal grad_s D / |grad_s D| over the spans; without
        gradients (a grid point) +-1 by the sign of D: the side of the fold."""
        D = float(point.quantities["fold_test"])
        if point.gradients is None:
            return (1.0 if D > 0 else -1.0), np.zeros(len(self.names))
        _, span = self._low_span()
        slope = point.gradients["fold_test"] * span
        size = float(np.linalg.norm(slope))
        if size == 0.0:         # D flat in every varied parameter: no fold in reach
            return (1.0 if D > 0 else -1.0), np.zeros(len(self.names))
        return D / (2 * size), point.gradients["fold_test"] / size

    def _value_gradient(self, name: str, point) -> tuple[float, np.ndarray | None]:
        """The quantity of the constraint ``name`` at ``point`` and its gradient in x
        (None without gradients)."""
        if name == "fold":
            value, grad = self._fold(point)
            return value, grad if point.gradients is not None else None
        quantity = self.quantity(name)
        grads = point.gradients
        return float(point.quantities[quantity]), None if grads is None else grads[quantity]

    def g(self, point) -> dict[str, float]:
        """Each constraint in force at ``point`` (a design.grid.Point), g = sign
        (quantity - limit) >= 0, in its unit."""
        out = {}
        for name in self.constraints.on():
            _, sign, limit = CONSTRAINTS[name]
            out[name] = sign * (self._value_gradient(name, point)[0]
                                - getattr(self.constraints, limit))
        return out

    def scale(self, name) -> float:
        """The size a constraint is divided by for the optimiser: its limit, or 1."""
        limit = abs(getattr(self.constraints, CONSTRAINTS[name][2]))
        return limit if math.isfinite(limit) and limit > 0 and name != "fold" else 1.0

    def violation(self, point) -> float:
        """The sum of the scaled constraints' shortfalls (0 when feasible)."""
        return sum(max(0.0, -v / self.scale(n)) for n, v in self.g(point).items())

    def feasible(self, point) -> bool:
        """Every constraint met to FEASIBLE, and the gait on the fold's stable side (D > 0:
        a gait just across it is the unstable one of the same branch)."""
        return point.quantities["fold_test"] > 0 and \
            all(v / self.scale(n) >= -FEASIBLE for n, v in self.g(point).items())

    def gradient(self, name: str, point) -> np.ndarray:
        """dg/dx of the constraint ``name`` at ``point`` (with gradients), in its unit
        per the parameters' units."""
        grad = self._value_gradient(name, point)[1]
        assert grad is not None, "a point with gradients"
        return CONSTRAINTS[name][1] * grad

    def scaled_objective(self, point, size: float) -> tuple[float, np.ndarray]:
        """The minimised objective over ``size`` (its size at the start, so that SLSQP's
        tolerance is relative) and its gradient in the scaled variables."""
        _, span = self._low_span()
        return (self.sense * self.value(point.quantities) / size,
                self.sense * point.gradients[self.objective] * span / size)

    def scaled_constraints(self, point) -> tuple[np.ndarray, np.ndarray]:
        """The constraints in force over their scales, and their Jacobian in the scaled
        variables."""
        _, span = self._low_span()
        names = self.constraints.on()
        g = self.g(point)
        values = np.array([g[n] / self.scale(n) for n in names])
        rows = [self.gradient(n, point) * span / self.scale(n) for n in names]
        return values, np.array(rows).reshape(len(names), len(self.names))

    def all_constraints(self, point) -> dict[str, float]:
        """g of every constraint in force and of every bound, in their units."""
        out = self.g(point)
        for (name, (low, high)), v in zip(self.bounds, point.x):
            out[f"bound:{name}:low"], out[f"bound:{name}:high"] = v - low, high - v
        return out


def problem(objective: str, vary: Mapping[str, tuple[float, float]],
            constraints: "Constraints | Mapping[str, float] | None",
            gait: "int | tuple[int, int]", base: Params) -> Problem:
    """A Problem, every argument checked (optimize's Raises)."""
    if objective not in OBJECTIVES:
        raise ValueError(f"objective = {objective!r}: unknown; must be one of "
                         f"{', '.join(OBJECTIVES)}")
    checks.instance("base", base, Params, "a crw_sym.Params")
    if not isinstance(vary, Mapping):
        raise TypeError(f"vary = {vary!r}: must be a mapping of parameter names to "
                        "(low, high)")
    if not vary:
        raise ValueError("vary = {}: name at least one parameter to vary")
    bounds = []
    for name, pair in vary.items():
        if name not in RANGES:
            raise ValueError(f"vary: {name!r}: unknown parameter; must be one of "
                             f"{', '.join(RANGES)}")
        ends = checks.collected(f"vary[{name!r}]", pair, "ends")
        if len(ends) != 2:
            raise ValueError(f"vary[{name!r}] = {pair!r}: must be 2 ends, (low, high)")
        low, high, unit, low_open = RANGES[name]
        lo, hi = (checks.real(f"vary[{name!r}]", v, low, high, unit=unit, low_open=low_open)
                  for v in ends)
        if not hi > lo:
            raise ValueError(f"vary[{name!r}] = ({lo!r}, {hi!r}): low must be < high")
        bounds.append((name, (lo, hi)))
    return Problem(objective, tuple(bounds), constraints_from(constraints), gait_spec(gait),
                   base)


def gait_spec(gait: "int | tuple[int, int]") -> tuple[int, ...]:
    """(n, m) of a forced gait or (n,) of an autonomous one, checked."""
    spec = (gait,) if not isinstance(gait, (tuple, list)) else tuple(gait)
    if len(spec) not in (1, 2):
        raise ValueError(f"gait = {gait!r}: must be (n, m) (tracking drive) or n "
                         "(autonomous drives)")
    return tuple(impacts(f"gait {name}", v, what) for name, v, what in
                 zip(("n", "m"), spec, ("impacts", "forcing periods")))
