"""The results of the workflows as JSON documents: what `crw ... --json` prints.

Each function turns one result into plain dicts and lists of numbers and text, in the
units of the API (SI, angles in rad, frequencies in Hz). A value that is not finite
(NaN for a missing psi or a failed run's f_w) becomes null, so that every document is
standard JSON (``dumps`` refuses anything else).
"""
import json
import math
from dataclasses import fields

import numpy as np

from ..core.descriptors import PSI_READING, STEP_FIELDS, classify, describe
from ..core.schema import Z_NAMES


def plain(value):
    """``value`` with numpy scalars and arrays as Python numbers and lists, non-finite
    floats as None."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [plain(v) for v in value]
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, (complex, np.complexfloating)):
        return [plain(value.real), plain(value.imag)]
    return value if value is None else str(value)


def dumps(document) -> str:
    """``document`` as one line of standard JSON (no NaN, no Infinity)."""
    return json.dumps(plain(document), allow_nan=False, sort_keys=True)


def params(p) -> dict:
    """Every parameter of a Params, the drive and the machine limits included (a limit
    that is off, inf, as null)."""
    return {f.name: getattr(p, f.name) for f in fields(p)}


def run(r, last: int | None = None) -> dict:
    """A simulate.Run: its parameters (every one), status, end, entrainment of the last 20
    steps and the descriptors (STEP_FIELDS, as descriptors.describe) of its last ``last``
    recorded steps (default: every one), with ``steps_shown`` saying how many."""
    d = describe(r)
    ent = classify(d["t_impact"][-20:], r.params.f_c)
    shown = len(d["t_impact"]) if last is None else min(last, len(d["t_impact"]))
    return {"params": params(r.params), "status": r.status, "message": r.message,
            "t_final": r.t_final, "steps_total": r.n_steps, "steps_shown": shown,
            "entrainment": {"kind": ent.kind, "n": ent.n, "m": ent.m},
            "steps": {name: d[name][len(d[name]) - shown:] for name in STEP_FIELDS}}


def gait(g) -> dict:
    """An orbits.Gait: z = (L_c, theta1_d, L_c_d, t) [m, rad/s, m/s, s], period [s], f_w
    [Hz], speed [m/s], psi_vertical [rad] (descriptors.PSI_READING), the Floquet
    multipliers as [re, im], stability and Newton's residuals."""
    return {"params": params(g.params), "n": g.n, "m": g.m, "z": dict(zip(Z_NAMES, g.z)),
            "period": g.period, "f_w": g.f_w, "speed": g.speed,
            f"psi_{PSI_READING}": g.psi(),
            "multipliers": g.multipliers, "stable": g.stable, "residuals": g.residuals}


def branch(item, path) -> dict:
    """A continuation.Continued saved at ``path``: every point with its value, z, kind,
    stability and multipliers, and why no switch was made at a period doubling."""
    b = item.branch
    return {"n": b.n, "m": b.m, "depth": item.depth, "parameter": b.parameter,
            "file": str(path), "no_switch": item.no_switch,
            "points": [{"value": q.value, "z": dict(zip(Z_NAMES, q.z)), "kind": q.kind,
                        "stable": q.stable, "multipliers": q.multipliers}
                       for q in b.points]}


def tongue(t) -> dict:
    """A tongues.Tongue: each fold curve's (f_c, q) and the brute-force grid's labels
    (labels[i][j] at f_c[i], q[j])."""
    return {"n": t.gait.n, "m": t.gait.m, "second": t.second,
            "curves": [{"f_c": c.f_c, "q": c.q} for c in t.curves],
            "grid": {"f_c": t.f_c, "q": t.q, "labels": t.labels}}


def hysteresis(up, down, parameter) -> dict:
    """Both passes of a quasi-static sweep: per value its label and mean f_w [Hz]."""
    return {"parameter": parameter,
            **{name: {"values": p.values, "labels": p.labels, "f_w": p.f_w}
               for name, p in (("up", up), ("down", down))}}


def basin(b) -> dict:
    """A basins.Basin: the grid (theta1_d [rad/s], phase [rad]), the label of every start
    (labels[i][j] at theta1_d[i], phase[j]) and the share of each label."""
    return {"params": params(b.params), "theta1_d": b.theta1_d, "phase": b.phase,
            "labels": b.labels, "fractions": b.fractions()}
