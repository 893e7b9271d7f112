"""Tidy CSV from a store: one row per recorded step, with its run's parameters and status.

Columns: the run's m_c, f_c, phi and every other parameter that varies in the
store, its status, time of the end (t_final: the failure time for a failed
run), entrainment (kind, n, m), rotation number, walking speed, Lyapunov exponent with
its error and verdict (gait), the confirmation of its outcome (sensitive,
confirmed_outcome, confirmed_rtol), then the step's index k and the descriptors of
STEP_FIELDS. A run without recorded steps (it failed during the transient)
keeps one row with empty descriptor fields; a missing value is an empty cell.
Floats are written with repr, so the file is byte-identical for identical stores
and reads back to the same doubles. A text cell that a spreadsheet would read as
a formula (it begins with =, +, -, @, a tab or a carriage return) is prefixed
with a quote; numbers are never altered. The file is written atomically and
never over the store it reads (files.atomic_output).
"""
import csv
import json

from .descriptors import STEP_FIELDS
from .files import atomic_output

RUN_COLUMNS = ("status", "t_final", "entrainment", "n", "m", "rotation", "walking_speed",
               "lyapunov", "lyapunov_error", "gait", "sensitive", "confirmed_outcome",
               "confirmed_rtol")
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str) and value.startswith(FORMULA_START):
        return "'" + value
    return str(value)


def write_csv(store, path):
    """Write ``store`` to ``path`` as CSV.

    Parameters
    ----------
    store : crw_sym.store.Store
        An open store.
    path : path-like
        The CSV file; written under a temporary name and renamed into place.

    Returns
    -------
    int
        The number of rows written (header excluded).

    Raises
    ------
    crw_sym.files.OutputError
        ``path`` is the store itself, another SQLite store, or a folder.
    """
    runs = store.runs()
    params = [json.loads(r["params"]) for r in runs]
    names = list(params[0]) if params else []
    varied = [n for n in names if len({p[n] for p in params}) > 1]
    shown = ["m_c", "f_c", "phi"] + [n for n in varied if n not in ("m_c", "f_c", "phi")]
    steps = {}
    for s in store.steps():
        steps.setdefault((s["m_c"], s["value"]), []).append(s)
    n_rows = 0
    with atomic_output(path, [store.path], name="csv") as tmp, \
            open(tmp, "w", newline="") as f:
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
