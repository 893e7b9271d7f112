"""Tidy CSV from a store: one row per recorded step, with its run's parameters and status.

Columns: the run's m_c, f_c, phi and every other parameter that varies in the
store, its status, time of the end (t_final: the failure time for a failed
run), entrainment (kind, n, m), then the step's index k and the descriptors of
STEP_FIELDS. A run without recorded steps (it failed during the transient)
keeps one row with empty descriptor fields. Floats are written with repr, so the
file is byte-identical for identical stores and reads back to the same doubles.
"""
import csv
import json

from .descriptors import STEP_FIELDS

RUN_COLUMNS = ("status", "t_final", "entrainment", "n", "m")


def _cell(value):
    return repr(value) if isinstance(value, float) else str(value)


def write_csv(store, path):
    """Write ``store`` to ``path``; returns the number of rows."""
    runs = store.runs()
    params = [json.loads(r["params"]) for r in runs]
    names = list(params[0]) if params else []
    varied = [n for n in names if len({p[n] for p in params}) > 1]
    shown = ["m_c", "f_c", "phi"] + [n for n in varied if n not in ("m_c", "f_c", "phi")]
    steps = {}
    for s in store.steps():
        steps.setdefault((s["m_c"], s["value"]), []).append(s)
    n_rows = 0
    with open(path, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow([*shown, *RUN_COLUMNS, "k", *STEP_FIELDS])
        for run, p in zip(runs, params):
            head = [_cell(p[n]) for n in shown] + [_cell(run[c]) for c in RUN_COLUMNS]
            rows = steps.get((run["m_c"], run["value"]), [])
            for s in rows:
                out.writerow(head + [_cell(s["k"])] + [_cell(s[c]) for c in STEP_FIELDS])
            if not rows:
                out.writerow(head + [""] * (1 + len(STEP_FIELDS)))
            n_rows += max(1, len(rows))
    return n_rows
