"""Hysteresis: a quasi-static sweep that carries each run's final state to the next value.

Procedures A and B restart every run from Eq (27); here each value of the swept
parameter starts from the state just after the last impact of the previous value,
with the forcing phase 2 pi f_c t kept continuous, walks ``t_transient`` seconds and
records ``n_steps`` steps. Swept up and then down, the two passes differ wherever
two attractors coexist: the gait is kept past the point where a start from Eq (27)
loses it, up to its fold. A run that fails restarts the next value from Eq (27).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..core.descriptors import classify, describe
from ..core.params import Params
from ..io.results import save
from ..util import checks
from ..util.reprs import brief_repr
from .recorded import checked, recorded_run

#: Parameters a quasi-static sweep may vary.
SWEPT = ("f_c", "phi", "A_m", "m_c")

#: Default grid step of the swept parameter, and seconds walked at each value [s].
STEP = 0.05
T_TRANSIENT = 30.0


@dataclass(frozen=True)
class Pass:
    """One direction of a quasi-static sweep: per value, the label and the mean f_w."""

    __repr__ = brief_repr

    values: np.ndarray
    labels: tuple
    f_w: np.ndarray


def _carry(params, new, run):
    """(x0, t0) for ``new`` from the last impact of ``run`` (forcing phase continuous)."""
    x0, t_impact = new.state_after_impact(run.z_after_impact())
    phase = (params.f_c * t_impact) % 1.0
    return x0, (phase / new.f_c if new.f_c > 0 else 0.0)


def quasistatic(params: Params, parameter: str, values, *, t_transient: float = T_TRANSIENT,
                n_steps: int = 20, rtol: float = 1e-9) -> Pass:
    """One pass over ``values`` (in the order given); see the module docstring.

    Parameters
    ----------
    params : Params
        Parameters of every run but ``parameter``.
    parameter : str
        One of SWEPT.
    values : sequence of float
        The values of ``parameter``, in the order walked.
    t_transient : float
        Seconds walked at each value before recording [s].
    n_steps : int
        Steps recorded at each value.
    rtol : float
        Integrator tolerance.

    Returns
    -------
    Pass

    Raises
    ------
    TypeError
        A value that is not a real number, or a setting of the wrong kind.
    ValueError
        A parameter not in SWEPT, more values than checks.limit("points"), a value the
        parameters refuse, or a setting recorded.checked refuses: all before the first run.
    """
    if parameter not in SWEPT:
        raise ValueError(f"parameter = {parameter!r}: must be one of {SWEPT}")
    t_transient, n_steps, rtol = checked(t_transient, n_steps, rtol)
    checks.instance("params", params, Params, "a crw_sym.Params")
    points = [params.with_value(parameter, v)                      # each refused by Params
              for v in checks.collected("values", values, "values")]
    values = [getattr(p, parameter) for p in points]
    labels: list[str] = []
    f_w, run, prev = [], None, None
    for p in points:
        start = (None, 0.0) if run is None else _carry(prev, p, run)
        r = recorded_run(p, t_transient, n_steps, rtol, *start, efficiency=False)
        if r.status == "step_limit":
            d = describe(r)
            labels.append(classify(d["t_impact"], p.f_c).kind)
            f_w.append(float(np.mean(d["f_w"])))
            run, prev = r, p
        else:
            labels.append(r.status)
            f_w.append(math.nan)
            run, prev = None, None
    return Pass(np.asarray(values, float), tuple(labels), np.array(f_w))


def hysteresis(params: Params, parameter: str, lo: float, hi: float, step: float = STEP,
               **options) -> tuple[Pass, Pass]:
    """The up pass (lo to hi) and the down pass (hi to lo), each carried from its start.

    Parameters
    ----------
    params, parameter
        As for ``quasistatic``.
    lo, hi : float
        The ends of the range of ``parameter``.
    step : float
        Its grid step.
    **options
        t_transient, n_steps, rtol: as for ``quasistatic``.

    Returns
    -------
    (Pass, Pass)
        The up pass and the down pass.

    Raises
    ------
    TypeError
        An end or the step that is not a real number.
    ValueError
        A step that is not finite and positive, hi <= lo, an end that is not finite, a
        grid above checks.limit("points") (one of the whole range of doubles too), or as
        ``quasistatic``.
    """
    lo, hi = checks.real("lo", lo), checks.real("hi", hi)
    step = checks.real("step", step, 0.0, low_open=True)
    if not hi > lo:
        raise ValueError(f"hi = {hi!r}: must be > lo = {lo!r}")
    span = (hi - lo) / step                 # inf for -1e308 to 1e308
    checks.within_limit(f"step = {step!r}", 2 * (span + 1), "points",
                        f"both passes of {parameter} from {lo:g} to {hi:g}")
    n = math.floor(span + 1e-9)
    values = [round(lo + k * step, 12) for k in range(n + 1)]
    return quasistatic(params, parameter, values, **options), \
        quasistatic(params, parameter, values[::-1], **options)


def differences(up: Pass, down: Pass) -> list[tuple[float, str, str]]:
    """(value, label up, label down) at every value of the up pass."""
    by_value = dict(zip(down.values, down.labels))
    return [(v, a, by_value[v]) for v, a in zip(up.values, up.labels)]


def save_hysteresis(up: Pass, down: Pass, params: Params, parameter: str, path):
    """Write both passes as a saved result (results.save, kind "hysteresis"): table
    ``passes``, one row per value walked: direction ("up", "down"), the value, the label
    and the mean f_w [Hz] (NaN for a failed run).

    Returns
    -------
    Path
        ``path``.
    """
    passes = (("up", up), ("down", down))
    return save(path, "hysteresis", params, {"passes": {
        "direction": [d for d, p in passes for _ in p.values],
        "value": np.concatenate([p.values for _, p in passes]),
        "label": [lab for _, p in passes for lab in p.labels],
        "f_w": np.concatenate([p.f_w for _, p in passes])}}, parameter=parameter)
