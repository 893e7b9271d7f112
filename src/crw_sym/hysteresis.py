"""Hysteresis: a quasi-static sweep that carries each run's final state to the next value.

Procedures A and B restart every run from Eq (27); here each value of the swept
parameter starts from the state just after the last impact of the previous value,
with the forcing phase 2 pi f_c t kept continuous, walks ``t_transient`` seconds and
records ``n_steps`` steps. Swept up and then down, the two passes differ wherever
two attractors coexist: the gait is kept past the point where a start from Eq (27)
loses it, up to its fold. A run that fails restarts the next value from Eq (27).
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from .descriptors import classify, describe
from .sweep import recorded_run


@dataclass(frozen=True)
class Pass:
    """One direction of a quasi-static sweep: per value, the label and the mean f_w."""

    values: np.ndarray
    labels: tuple
    f_w: np.ndarray


def _carry(params, new, run):
    """(x0, t0) for ``new`` from the last impact of ``run`` (forcing phase continuous)."""
    x0, t_impact = new.state_after_impact(run.z_after_impact())
    phase = (params.f_c * t_impact) % 1.0
    return x0, (phase / new.f_c if new.f_c > 0 else 0.0)


def quasistatic(params, parameter, values, *, t_transient=30.0, n_steps=20, rtol=1e-9):
    """One pass over ``values`` (in the order given); see the module docstring."""
    labels, f_w, run, prev = [], [], None, None
    for v in values:
        p = replace(params, **{parameter: float(v)})
        x0, t0 = (None, 0.0) if run is None else _carry(prev, p, run)
        r = recorded_run(p, t_transient, n_steps, rtol, x0, t0)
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


def hysteresis(params, parameter, lo, hi, step, **options):
    """The up pass (lo to hi) and the down pass (hi to lo), each carried from its start."""
    if not step > 0:
        raise ValueError(f"step = {step!r}: must be > 0")
    if not hi > lo:
        raise ValueError(f"hi = {hi!r}: must be > lo = {lo!r}")
    n = int(math.floor((hi - lo) / step + 1e-9))
    values = [round(lo + k * step, 12) for k in range(n + 1)]
    return quasistatic(params, parameter, values, **options), \
        quasistatic(params, parameter, values[::-1], **options)
