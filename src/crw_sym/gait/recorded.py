"""One run of a procedure (A2-A3, B2-B3): a transient, then recorded steps, as plain data.

The definition every workflow shares: the sweep engine stores these records, basins,
tongues and hysteresis label their runs with ``outcome``, the summary reads them back.
Its layout, field by field with its type, is core.schema.RUN_FIELDS: the store's schema,
``Store.add`` and ``run_point`` all read it.
"""
import json
import math
from typing import Any

from ..core.descriptors import STEP_FIELDS, classify, describe, rotation_number, walking_speed
from ..core.efficiency import steps_efficiency
from ..core.params import Params
from ..core.schema import (
    CONFIRMATION_FIELDS,
    EFFICIENCY_FIELDS,
    OPTIONAL_FIELDS,
    POINT_FIELDS,
    RUN_FIELDS,
)
from ..core.simulate import (
    Run,
    simulate,
    simulate_each,
    simulate_many,
    step_records,
    unrecorded_walk,
)
from ..util import checks
from .lyapunov import largest_exponent

#: Kernel status of a run that recorded all its steps, as the store names it.
STATUS = {"step_limit": "walking", "walking": "too_slow"}

#: Longest a recorded step may take [s] before the run is called too slow.
MAX_STEP_TIME = 10.0


def recorded_run(params: Params, t_transient: float, n_steps: int, rtol: float,
                 x0=None, t0: float = 0.0, *, efficiency: bool = True) -> Run:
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
    efficiency : bool, optional
        Whether the recorded steps' efficiency is tallied (simulate's ``efficiency``);
        default True. False where only the run's outcome or its impacts are read (basins,
        tongues, hysteresis, the sweep's confirmation at a tighter tolerance): the
        efficiency fields are NaN, and the run does not pay for them.

    Returns
    -------
    Run
        Status "step_limit" when all ``n_steps`` were recorded; their efficiency tallied
        if asked for (the transient's steps never are).
    """
    t_end, window = _window(t_transient, n_steps, t0)
    return simulate(params, t_end, x0=x0, t0=t0, rtol=rtol, atol=rtol, efficiency=efficiency,
                    **window)


def _window(t_transient: float, n_steps: int, t0: float = 0.0) -> tuple[float, dict]:
    """simulate()'s t_end and the recording of recorded_run: t_record and max_steps."""
    return (t0 + t_transient + MAX_STEP_TIME * n_steps,
            {"t_record": t0 + t_transient, "max_steps": n_steps})


def checked(t_transient: float, n_steps: int, rtol: float) -> tuple[float, int, float]:
    """The settings of recorded_run as simulate() will hold them, checked before the first
    run of a workflow: t_transient [s] finite, >= 0 and within checks.limit("seconds"),
    n_steps an integer >= 1 with room within checks.limit("bytes"), rtol a tolerance."""
    t_transient = checks.real("t_transient", t_transient, 0.0, unit="s")
    unrecorded_walk(f"t_transient = {t_transient!r}", t_transient)
    return t_transient, step_records("n_steps", n_steps), checks.tolerance("rtol", rtol)


def run_point(params: Params, t_transient: float, n_steps: int, rtol: float,
              x0=None, t0: float = 0.0, *, lyapunov_steps: int = 0,
              efficiency: bool = True) -> dict:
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
    return _record(params, recorded_run(params, t_transient, n_steps, rtol, x0, t0,
                                        efficiency=efficiency), rtol, lyapunov_steps,
                   efficiency)


def run_points(params_list: list[Params], t_transient: float, n_steps: int, rtol: float, *,
               lyapunov_steps: int = 0, efficiency: bool = True) -> list[dict]:
    """run_point for each of ``params_list`` from Eq (27) at t = 0, the runs advanced
    together on this thread (simulate_many, kernel.run_batch): each record run_point's to
    the bit, in the order of ``params_list``."""
    t_end, window = _window(t_transient, n_steps)
    runs = simulate_many(params_list, t_end, workers=1, rtol=rtol, atol=rtol,
                         efficiency=efficiency, **window)
    return [_record(params, run, rtol, lyapunov_steps, efficiency)
            for params, run in zip(params_list, runs)]


def run_points_from(params: Params, starts: list[tuple[Any, float]], t_transient: float,
                    n_steps: int, rtol: float, *, efficiency: bool = True
                    ) -> list[dict | ValueError]:
    """run_point(params, t_transient, n_steps, rtol, x0, t0) for each (x0, t0) of
    ``starts``, the runs advanced together on this thread (simulate_each): each record
    run_point's to the bit, in the order of ``starts``; in place of a start that simulate()
    refuses (lambda2 < 0 there, say), its ValueError."""
    calls = []
    for x0, t0 in starts:
        t_end, window = _window(t_transient, n_steps, t0)
        calls.append((params, t_end, {"x0": x0, "t0": t0, "rtol": rtol, "atol": rtol,
                                      "efficiency": efficiency, **window}))
    return [run if isinstance(run, ValueError) else _record(params, run, rtol, 0, efficiency)
            for run in simulate_each(calls)]


def _record(params: Params, run: Run, rtol: float, lyapunov_steps: int,
            efficiency: bool) -> dict:
    """run_point's record of ``run``, recorded_run's at ``params``."""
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
    tally = steps_efficiency(run) if efficiency and len(run.steps) else None
    raw.update({f: getattr(tally, f) if tally else math.nan for f in EFFICIENCY_FIELDS})
    record = {f: None if f in OPTIONAL_FIELDS and math.isnan(raw[f]) else kind(raw[f])
              for f, kind in RUN_FIELDS.items()
              if f not in POINT_FIELDS and f not in CONFIRMATION_FIELDS}
    record["steps"] = [tuple(int(d[f][k]) if f == "n_tc" else float(d[f][k])
                             for f in STEP_FIELDS) for k in range(len(run.steps))]
    return record


def outcome(record: dict) -> str:
    """A run's record as one label: its entrainment if it walked, else its status."""
    return record["entrainment"] if record["status"] == "walking" else record["status"]
