"""Every quantity by name, defined once: its unit, its sense (what a design asks of it),
its kind, what it is (with the paper's equation or section), and, for the quantities
built from others, its formula; with the one evaluation of a formula and of its
gradient by the chain rule.

The efficiency of n steps (core.efficiency, from the kernel's step tally) and the
gradients of a gait (gait.sensitivity, from the kernel's sensitivities) supply the same
bases: the works (the sums of the steps' integrals of the actuator's power P = u L_c-dot
on the wobbling mass, derive/energy.py), gravity's work, the impacts' losses, the period
T, the distance d, the masses and g; ``formed`` builds every other quantity from them,
the value and, where the bases' gradients are given, the gradient. The design (problem,
export, front), the command line's options and the CSV sidecars (io.export) read their
units and senses here. A parameter's unit is Params.RANGES' (or LIMITS'); ``unit``
answers for both.

A formula is a sum of quantities times a product of them over another (Formula). On a
periodic gait (the walker back in its posture d further down the slope, so that the
potential of gravity has fallen by M g d sin(phi) and the kinetic energy is what it was:
derive/energy.py's balance) gravity's work and the impacts' losses follow from the other
bases (PERIODIC).
"""
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .descriptors import MID_STANCE, N_PSI, psi_field
from .params import LIMITS, RANGES


class Formula(NamedTuple):
    """sum(top) prod(times) / prod(per), of quantities by name; a name of ``top`` with a
    leading "-" is subtracted."""

    top: tuple[str, ...]
    times: tuple[str, ...] = ()
    per: tuple[str, ...] = ()

    def reads(self) -> tuple[str, ...]:
        """The quantities it reads."""
        return (*(t.lstrip("-") for t in self.top), *self.times, *self.per)


@dataclass(frozen=True)
class Quantity:
    """One quantity: ``unit`` ("" for a ratio, a count or a label), ``meaning`` (one line,
    with its equation), ``of`` (what it is of: "gait", n steps, with a gradient of each
    by gait_sensitivity; "walker", of Params; "step", "run", "design"), ``kind`` ("real",
    "integer", "text"), ``sense``
    ("maximise", "minimise": an objective of the design; None) and ``formula`` (None for a
    base: summed or located by the kernel, or computed where ``meaning`` says)."""

    unit: str
    meaning: str
    of: str = "gait"
    kind: str = "real"
    sense: str | None = None
    formula: Formula | None = None


#: The quantities, a formula's quantities before it.
QUANTITIES: dict[str, Quantity] = {
    # what a formula reads of the walker besides Params.RANGES' m_c and g
    "m_w": Quantity("kg", "mass of the CRW without the wobbling mass, 2 m1 + m3 (Section 2.1)",
                    of="walker"),
    "sin_phi": Quantity("", "sin(phi), the slope phi of Table 1 (theta3 = phi, Section 2.1)",
                        of="walker"),
    # a gait's n steps (impact to impact), or a run's recorded steps
    "n_steps": Quantity("", "the steps summed over", kind="integer"),
    "period": Quantity("s", "the steps' duration T, impact to impact (Section 4.1)"),
    "distance": Quantity("m", "d = n 2 L sin(alpha), n chords between adjacent leg tips"),
    "work": Quantity("J", "W: the integral of P = u L_c-dot (u of Eq 24), derive/energy.py"),
    "work_positive": Quantity("J", "W+: the integral of max(P, 0), what the actuator pays"),
    "work_absolute": Quantity("J", "W_abs: the integral of |P|"),
    "gravity_work": Quantity("J", "W_g: gravity's work over the flows, the potential's "
                                  "decrease (derive/energy.py)"),
    "impact_loss": Quantity("J", "the kinetic energy the impacts take (Eqs 16-21, Carnot)"),
    "u_peak": Quantity("N", "the largest |u| (Eq 24) over the steps, located"),
    "lambda2_min": Quantity("N", "the least rear-tip ground reaction lambda2 (Section 2.1) "
                                 "over the steps, located; > 0 walks"),
    "L_c_min": Quantity("m", "the wobbling mass's least L_c over the steps, located"),
    "L_c_max": Quantity("m", "the wobbling mass's largest L_c over the steps, located"),
    "weight": Quantity("N", "M g, M = m_w + m_c", of="walker",
                       formula=Formula(("m_w", "m_c"), ("g",))),
    "speed": Quantity("m/s", "v = d / T, the walking speed (Section 4.2)", sense="maximise",
                      formula=Formula(("distance",), per=("period",))),
    "mean_power": Quantity("W", "W_abs / T", formula=Formula(("work_absolute",), per=("period",))),
    "cost_of_transport": Quantity(
        "", "W+ / (M g d), what the actuator pays per weight and distance", sense="minimise",
        formula=Formula(("work_positive",), per=("weight", "distance"))),
    "specific_resistance": Quantity(
        "", "mean power / (M g v) = W_abs / (M g d)", sense="minimise",
        formula=Formula(("work_absolute",), per=("weight", "distance"))),
    "total_cost_of_transport": Quantity(
        "", "(W_g + W+) / (M g d): gravity's share with the actuator's, passive and active "
            "drives alike", sense="minimise",
        formula=Formula(("gravity_work", "work_positive"), per=("weight", "distance"))),
    # the design's quantities of a gait (design.grid, design.problem)
    "multiplier": Quantity("", "the largest |Floquet multiplier| of the return map",
                           of="design"),
    "flip_torus": Quantity("", "the largest |multiplier| but the real positive ones (a flip, "
                               "a torus)", of="design"),
    "fold_test": Quantity("", "D = prod (1 - mu_i), > 0 on the stable side of the fold",
                          of="design"),
    "fold_distance": Quantity("range", "D / (2 |grad D|), the distance to the fold in shares "
                                       "of the varied ranges", of="design"),
    "travel": Quantity("m", "L_c_max - L_c_min, the rail the wobbling mass uses", of="design",
                       formula=Formula(("L_c_max", "-L_c_min"))),
    # a recorded step's descriptors (Section 4.1, core.descriptors)
    "k": Quantity("", "the recorded step's index", of="step", kind="integer"),
    "t_start": Quantity("s", "the impact beginning the step", of="step"),
    "t_impact": Quantity("s", "the impact ending the step", of="step"),
    "T": Quantity("s", "the step's period, impact to impact (Section 4.1)", of="step"),
    "f_w": Quantity("Hz", "f_w = 1 / T, the CRW's walking frequency (Section 4.1)", of="step"),
    "n_tc": Quantity("", "the minima t_c of L_c in the step (Section 4.1)", of="step",
                     kind="integer"),
    **{f"t_w_{reading}": Quantity("s", f"mid-stance t_w read as {reading} (Section 4.1)",
                                  of="step") for reading in MID_STANCE},
    **{psi_field(i + 1, reading): Quantity(
        "rad", f"psi = 2 pi (t_c{i + 1} - t_w) / T, t_w read as {reading} (Section 4.1)",
        of="step") for reading in MID_STANCE for i in range(N_PSI)},
    # a procedure run (core.schema.RUN_FIELDS)
    "status": Quantity("", "how the run ended", of="run", kind="text"),
    "t_final": Quantity("s", "the run's end (a failed run's failure time)", of="run"),
    "entrainment": Quantity("", "the entrainment's kind (Section 4.2)", of="run", kind="text"),
    "n": Quantity("", "n of the n:m entrainment: steps", of="run", kind="integer"),
    "m": Quantity("", "m of the n:m entrainment: forcing periods (Eq 26)", of="run",
                  kind="integer"),
    "rotation": Quantity("steps per forcing period", "the mean steps per forcing period",
                         of="run"),
    "walking_speed": Quantity("m/s", "the run's distance over its time (Figs 6, 10, 13)",
                              of="run"),
    "lyapunov": Quantity("1/step", "the largest Lyapunov exponent of the return map",
                         of="run"),
    "lyapunov_error": Quantity("1/step", "its error", of="run"),
    "gait": Quantity("", "the exponent's verdict", of="run", kind="text"),
    "sensitive": Quantity("", "the outcome changed at tighter tolerances", of="run",
                          kind="integer"),
    "confirmed_outcome": Quantity("", "the outcome at tighter tolerances", of="run",
                                  kind="text"),
    "confirmed_rtol": Quantity("", "the tolerance of the confirmation", of="run"),
    "legs": Quantity("", "legs of each rimless wheel, alpha = pi / legs (Table 1)",
                     of="walker", kind="integer"),
    "drive": Quantity("", "what drives the wobbling mass", of="walker", kind="text"),
}

#: Over a periodic gait: gravity's work is the potential's fall M g d sin(phi), and the
#: impacts take what gravity and the actuator give, W_g + W (derive/energy.py's balance
#: summed over a period, the kinetic energy back where it was).
PERIODIC: dict[str, Formula] = {
    "gravity_work": Formula(("weight",), ("distance", "sin_phi")),
    "impact_loss": Formula(("gravity_work", "work")),
}

#: The formulas ``formed`` applies, without and with ``periodic``, each by the quantity it
#: forms with the quantities it reads (Formula.reads), read once.
_FORMULAS = {periodic: {name: (formula, formula.reads()) for name, formula in {
    **{name: q.formula for name, q in QUANTITIES.items() if q.formula},
    **(PERIODIC if periodic else {})}.items()} for periodic in (False, True)}

#: The quantities of a gait with gradients: gait.sensitivity's, Efficiency's (with n_steps).
GAIT = tuple(name for name, q in QUANTITIES.items() if q.of == "gait" and q.kind == "real")


def quantity(name: str) -> Quantity:
    """The Quantity ``name``.

    Raises
    ------
    KeyError
        Naming ``name``, if it is not one of QUANTITIES.
    """
    if name not in QUANTITIES:
        raise KeyError(f"{name!r}: not a quantity (crw_sym.core.quantities.QUANTITIES), "
                       "nor a parameter")
    return QUANTITIES[name]


def unit(name: str, missing: str | None = None) -> str:
    """The unit of the quantity or parameter ``name`` (Params.RANGES, LIMITS), a
    quantity's first; ``missing`` for any other name when given.

    Raises
    ------
    KeyError
        If ``name`` is neither and ``missing`` is None.
    """
    if name in QUANTITIES:
        return QUANTITIES[name].unit
    if name in RANGES:
        return RANGES[name][2]
    if name in LIMITS:
        return LIMITS[name]
    if missing is None:
        quantity(name)
    return missing


def column(name: str) -> str:
    """The heading of a table's column of the quantity or parameter ``name``: the name,
    with its unit (``unit``) in brackets where it has one ("period [s]", "n_steps")."""
    u = unit(name)
    return f"{name} [{u}]" if u else name


def kind(name: str) -> str:
    """"real", "integer" or "text": a quantity's kind; a parameter of RANGES or LIMITS is
    real (a quantity's name first, as in ``unit``: ``k`` is the step's index)."""
    if name not in QUANTITIES and (name in RANGES or name in LIMITS):
        return "real"
    return quantity(name).kind


def sense(name: str) -> str | None:
    """"maximise", "minimise" or None (not an objective)."""
    return quantity(name).sense


def _product(names: tuple[str, ...], values: dict[str, float],
             gradients: dict[str, np.ndarray] | None) -> tuple[float, np.ndarray | float]:
    """prod f_i and its gradient, sum_i df_i prod_(j != i) f_j (0 for no factor)."""
    value, grad = 1.0, 0.0
    for name in names:
        if gradients is not None:
            grad = grad * values[name] + value * np.asarray(gradients[name], dtype=float)
        value *= values[name]
    return value, grad


def evaluate(formula: Formula, values: dict[str, float],
             gradients: dict[str, np.ndarray] | None = None) -> tuple[float, np.ndarray | None]:
    """The value of ``formula`` at ``values`` and, with ``gradients`` (of every quantity
    it reads), its gradient by the chain rule: of S P / Q, (dS P + S dP) / Q - value dQ / Q;
    the one place a gradient of a formula is made."""
    signs = [-1.0 if t.startswith("-") else 1.0 for t in formula.top]
    S = 0.0
    for sign, t in zip(signs, formula.top):
        S += sign * values[t.lstrip("-")]
    P, dP = _product(formula.times, values, gradients)
    Q, dQ = _product(formula.per, values, gradients)
    value = S * P / Q
    if gradients is None:
        return value, None
    dS = sum(sign * np.asarray(gradients[t.lstrip("-")], dtype=float)
             for sign, t in zip(signs, formula.top))
    return value, (dS * P + S * dP) / Q - value * dQ / Q


def formed(values: dict[str, float], gradients: dict[str, np.ndarray] | None = None, *,
           periodic: bool = False) -> tuple[dict[str, float], dict[str, np.ndarray] | None]:
    """``values`` (and ``gradients``) with every quantity of a formula whose quantities
    they hold, or come to hold; with ``periodic`` gravity's work and the impacts' losses
    too, over a periodic gait (PERIODIC).

    Returns
    -------
    values : dict of str to float
    gradients : dict of str to ndarray, or None without ``gradients``
    """
    values = dict(values)
    gradients = None if gradients is None else dict(gradients)
    formulas = _FORMULAS[periodic]
    while True:         # until no formula finds all it reads (a pass per level)
        ready = [name for name, (_, reads) in formulas.items() if name not in values
                 and all(f in values for f in reads)]
        if not ready:
            return values, gradients
        for name in ready:
            values[name], grad = evaluate(formulas[name][0], values, gradients)
            if gradients is not None:
                gradients[name] = grad
