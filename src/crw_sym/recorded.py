"""One run of a procedure (A2-A3, B2-B3): a transient, then recorded steps, as plain data.

The definition every workflow shares: the sweep engine stores these records, basins,
tongues and hysteresis label their runs with ``outcome``, the summary reads them back.
RUN_FIELDS is the record's layout, field by field with its type: the store's schema,
``Store.add`` and ``run_point`` all read it.
"""
import json
import math
from typing import Any

from .descriptors import STEP_FIELDS, classify, describe, rotation_number, walking_speed
from .efficiency import steps_efficiency
from .lyapunov import largest_exponent
from .params import Params
from .simulate import Run, simulate

#: The record of one run, in the store's column order, with each field's type. The first
#: two are its point (m_c [kg] and the varied parameter's value); ``params`` is the run's
#: Params as JSON; ``t_final`` [s] the end (the failure time of a failed run); ``n``, ``m``
#: the entrainment ratio; ``steps_total`` the impacts of the whole run; ``nfev`` the
#: kernel's right-hand-side evaluations; ``rotation`` the mean steps per forcing period,
#: n/m when entrained, else over the recorded steps (descriptors.rotation_number);
#: ``walking_speed`` the run's speed, distance over time (descriptors.walking_speed) [m/s];
#: ``lyapunov``, ``lyapunov_error`` the largest Lyapunov exponent of the return map and
#: its error [per step], and ``gait`` its verdict (lyapunov.Exponent.kind), for unlocked
#: runs only; ``sensitive``, ``confirmed_outcome``, ``confirmed_rtol``: the confirmation
#: of the outcome at tighter tolerances (sweep.confirm); over the recorded steps
#: (efficiency.steps_efficiency; walking_speed is their mean speed): ``cost_of_transport``
#: and ``specific_resistance`` [-], ``u_peak`` the largest |u| [N], ``L_c_min``, ``L_c_max``
#: the rail travel [m].
RUN_FIELDS = {"m_c": float, "value": float, "params": str, "status": str, "t_final": float,
              "entrainment": str, "n": int, "m": int, "steps_total": int, "nfev": int,
              "rotation": float, "walking_speed": float, "lyapunov": float,
              "lyapunov_error": float, "gait": str, "sensitive": int, "confirmed_outcome": str,
              "confirmed_rtol": float, "cost_of_transport": float,
              "specific_resistance": float, "u_peak": float, "L_c_min": float, "L_c_max": float}

#: The efficiency's fields (efficiency.Efficiency's names), over the recorded steps.
EFFICIENCY_FIELDS = ("cost_of_transport", "specific_resistance", "u_peak", "L_c_min", "L_c_max")

#: The fields that may be missing (None; NaN in the computation): no forcing, no
#: recorded step, no exponent; and in a store made before the efficiency was recorded.
OPTIONAL_FIELDS = ("rotation", "walking_speed", "lyapunov", "lyapunov_error",
                   *EFFICIENCY_FIELDS)

#: The fields that sweep.confirm fills in.
CONFIRMATION_FIELDS = ("sensitive", "confirmed_outcome", "confirmed_rtol")

#: The fields that key a run in a store: its point.
POINT_FIELDS = ("m_c", "value")

#: Kernel status of a run that recorded all its steps, as the store names it.
STATUS = {"step_limit": "walking", "walking": "too_slow"}

#: Longest a recorded step may take [s] before the run is called too slow.
MAX_STEP_TIME = 10.0


def recorded_run(params: Params, t_transient: float, n_steps: int, rtol: float,
                 x0=None, t0: float = 0.0) -> Run:
    """The simulation of procedure A2-A3 / B2-B3.

    Parameters
    ----------
    params : Params
        The run's parameters.
    t_transient : float
        Seconds walked before recording [s].
    n_steps : int
        Steps recorded after the transient, each within MAX_STEP_TIME.
    rtol : float
        Integrator tolerance (relative and absolute).
    x0 : sequence of 4 floats, optional
        Start (theta1, L_c, theta1_d, L_c_d) [rad, m, rad/s, m/s]; default Eq (27).
    t0 : float
        Time of the start [s] (the forcing phase is 2 pi f_c t0).

    Returns
    -------
    Run
        Status "step_limit" when all ``n_steps`` were recorded; their efficiency tallied
        (the transient's steps are not).
    """
    return simulate(params, t0 + t_transient + MAX_STEP_TIME * n_steps, x0=x0, t0=t0,
                    t_record=t0 + t_transient, max_steps=n_steps, rtol=rtol, atol=rtol,
                    efficiency=True)


def run_point(params: Params, t_transient: float, n_steps: int, rtol: float,
              x0=None, t0: float = 0.0, *, lyapunov_steps: int = 0) -> dict:
    """recorded_run as plain data.

    Parameters are those of ``recorded_run``, and

    lyapunov_steps : int, optional
        Impacts over which the largest Lyapunov exponent of an unlocked walking run is
        measured from its last recorded impact (lyapunov.largest_exponent); 0, the
        default: none is.

    Returns
    -------
    dict
        The fields of RUN_FIELDS but the point and CONFIRMATION_FIELDS, each of its type
        (None for a missing one of OPTIONAL_FIELDS), and ``steps``: one tuple of
        STEP_FIELDS per recorded step.
    """
    run = recorded_run(params, t_transient, n_steps, rtol, x0, t0)
    d = describe(run)
    ent = classify(d["t_impact"], params.f_c)
    status = STATUS.get(run.status, run.status)
    exponent = math.nan, math.nan, ""
    if lyapunov_steps and status == "walking" and ent.kind == "unlocked":
        e = largest_exponent(params, run.z_after_impact(), lyapunov_steps, rtol=rtol)
        exponent = e.value, e.error, e.kind
    raw: dict[str, Any] = {"params": json.dumps(params.record(), sort_keys=True),
           "status": status, "t_final": run.t_final,
           "entrainment": ent.kind, "n": ent.n, "m": ent.m, "steps_total": run.n_steps,
           "nfev": run.nfev,
           "rotation": ent.n / ent.m if ent.m else rotation_number(d["t_impact"], params.f_c),
           "walking_speed": walking_speed(d, params), "lyapunov": exponent[0],
           "lyapunov_error": exponent[1], "gait": exponent[2]}
    efficiency = steps_efficiency(run) if len(run.steps) else None
    raw.update({f: getattr(efficiency, f) if efficiency else math.nan for f in EFFICIENCY_FIELDS})
    record = {f: None if f in OPTIONAL_FIELDS and math.isnan(raw[f]) else kind(raw[f])
              for f, kind in RUN_FIELDS.items()
              if f not in POINT_FIELDS and f not in CONFIRMATION_FIELDS}
    record["steps"] = [tuple(int(d[f][k]) if f == "n_tc" else float(d[f][k])
                             for f in STEP_FIELDS) for k in range(len(run.steps))]
    return record


def outcome(record: dict) -> str:
    """A run's record as one label: its entrainment if it walked, else its status."""
    return record["entrainment"] if record["status"] == "walking" else record["status"]
