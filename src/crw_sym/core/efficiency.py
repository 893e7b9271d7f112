"""How efficiently the walker walks: the actuator's work, the cost of transport, the
specific resistance, the peak force, the rail travel and the lambda2 margin, per gait or
over a run's recorded steps, from the step records the kernel tallies (tally.h; the
energy balance of derive/energy.py).

Per step (impact to impact) the kernel integrates the actuator's power P = u L_c-dot on
the wobbling mass: ``work`` = integral of P, ``work_positive`` of max(P, 0),
``work_absolute`` of |P| [J]; ``gravity_work`` is gravity's work over the flow and
``impact_loss`` the kinetic energy the impact takes [J]. Their sums over n steps, the
steps' duration T and distance d = n 2 L sin(alpha) are the bases of core.quantities,
whose formulas make the rest (speed, mean power, cost of transport, specific resistance,
total cost of transport).
"""
from dataclasses import dataclass

import numpy as np

from ..util.reprs import brief_repr
from . import quantities
from .descriptors import step_length
from .params import Params
from .simulate import Run


@dataclass(frozen=True)
class Efficiency:
    """The efficiency of n steps (a gait's period, or a run's recorded steps): each field
    the quantity of its name in core.quantities (quantities.GAIT and n_steps).

    Attributes
    ----------
    n_steps : int
        Steps summed over.
    period : float
        Their duration T, impact to impact [s].
    distance : float
        d = n_steps 2 L sin(alpha) [m].
    speed : float
        v = d / T [m/s].
    work, work_positive, work_absolute : float
        The sums of the steps' integrals of P, max(P, 0) and |P|, P = u L_c-dot the
        actuator's power on the wobbling mass [J].
    gravity_work, impact_loss : float
        The sums of gravity's work over the flows and of the impacts' losses of kinetic
        energy [J].
    mean_power : float
        work_absolute / T [W].
    cost_of_transport : float
        work_positive / (M g d), M = m_w + m_c [-].
    specific_resistance : float
        mean_power / (M g v) = work_absolute / (M g d) [-].
    total_cost_of_transport : float
        (gravity_work + work_positive) / (M g d) [-].
    u_peak : float
        The largest |u| over the steps, located [N].
    lambda2_min : float
        The smallest rear-tip ground reaction lambda2 over the steps [N].
    L_c_min, L_c_max : float
        The wobbling mass's travel along its rail over the steps [m].
    """

    __repr__ = brief_repr

    n_steps: int
    period: float
    distance: float
    speed: float
    work: float
    work_positive: float
    work_absolute: float
    gravity_work: float
    impact_loss: float
    mean_power: float
    cost_of_transport: float
    specific_resistance: float
    total_cost_of_transport: float
    u_peak: float
    lambda2_min: float
    L_c_min: float
    L_c_max: float


def of_steps(params: Params, steps: np.ndarray) -> Efficiency:
    """The Efficiency of step records (kernel.STEP_DTYPE) of a walker ``params``.

    Raises
    ------
    ValueError
        If there is no step, or the steps' efficiency was not tallied (NaN: a run of
        simulate() without ``efficiency=True``).
    """
    if len(steps) == 0:
        raise ValueError("no step to measure the efficiency of")
    if np.isnan(steps["work"]).any():
        raise ValueError("the steps' efficiency was not tallied: simulate(..., efficiency=True)")
    n = len(steps)
    sums = {name: float(np.sum(steps[name])) for name in
            ("work", "work_positive", "work_absolute", "gravity_work", "impact_loss")}
    bases = {**sums, "period": float(np.sum(steps["t_impact"] - steps["t_start"])),
             "distance": n * step_length(params), "m_w": params.m_w, "m_c": params.m_c,
             "g": params.g,
             "u_peak": float(np.max(steps["u_peak"])),
             "lambda2_min": float(np.min(steps["lambda2_min"])),
             "L_c_min": float(np.min(steps["L_c_min"])), "L_c_max": float(np.max(steps["L_c_max"]))}
    values, _ = quantities.formed(bases)
    return Efficiency(n_steps=n, **{name: values[name] for name in quantities.GAIT})


def steps_efficiency(run: Run) -> Efficiency:
    """The Efficiency of a simulate() Run over its recorded steps.

    Parameters
    ----------
    run : Run
        What simulate(..., efficiency=True) returned; its recorded steps are summed.

    Returns
    -------
    Efficiency
        Over ``run.steps``.

    Raises
    ------
    ValueError
        If the run recorded no step, or was made without ``efficiency=True``.
    """
    return of_steps(run.params, run.steps)
