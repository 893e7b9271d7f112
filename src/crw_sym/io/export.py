"""Tidy CSV from a store: one row per recorded step, with its run's parameters and status,
and beside it a JSON sidecar (CSV.json) saying what every column is.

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
with a quote; numbers are never altered. The CSV and its sidecar are published together
(files.published_together), never over the store they read.

The sidecar holds the unit and type of every column (``columns``, core.quantities'), what every run
of the store shares (``fixed``: Procedure.identity, the procedure, its transient,
recorded steps and fixed parameters), the ``code_version`` that made the store, whether
that is another code version than this (``stale``), the ``command`` that wrote the CSV,
what it was made from (``source``: the store's content, its staleness and this module's
code), its ``rows`` and its ``csv_sha256``: a CSV whose store is unchanged is not written
again (current_rows).
"""
import csv
import hashlib
import io
import json
import shlex
import sys
from pathlib import Path

from ..core import quantities
from ..core.descriptors import STEP_FIELDS
from ..util import files
from ..util.files import atomic_output, check_output
from ..util.fingerprint import code_digest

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


def table(store) -> tuple[list[str], list[list]]:
    """The rows of the CSV of ``store`` as values (None where missing), and its header."""
    runs = store.runs()
    params = [json.loads(r["params"]) for r in runs]
    names = list(params[0]) if params else []
    varied = [n for n in names if len({p[n] for p in params}) > 1]
    shown = ["m_c", "f_c", "phi"] + [n for n in varied if n not in ("m_c", "f_c", "phi")]
    steps = {}
    for s in store.steps():
        steps.setdefault((s["m_c"], s["value"]), []).append(s)
    rows = []
    for run, p in zip(runs, params):
        head = [p[n] for n in shown] + [run[c] for c in RUN_COLUMNS]
        recorded = steps.get((run["m_c"], run["value"]), [])
        rows += [head + [s["k"]] + [s[c] for c in STEP_FIELDS] for s in recorded]
        if not recorded:
            rows.append(head + [None] * (1 + len(STEP_FIELDS)))
    return [*shown, *RUN_COLUMNS, "k", *STEP_FIELDS], rows


def sidecar_path(path) -> Path:
    """The sidecar of the CSV at ``path``: ``path`` with .json appended."""
    return Path(f"{path}.json")


def write_csv(store, path, command: str | None = None) -> int:
    """Write ``store`` to ``path`` as CSV, and its sidecar (``sidecar_path``).

    Parameters
    ----------
    store : crw_sym.io.store.Store
        An open store.
    path : path-like
        The CSV file; written under a temporary name and renamed into place.
    command : str, optional
        The command that writes it, for the sidecar (default: this process's command
        line).

    Returns
    -------
    int
        The number of rows written (header excluded).

    Raises
    ------
    crw_sym.util.files.OutputError
        ``path`` or its sidecar is the store itself, another SQLite store, or a folder.
    """
    path = Path(path)
    for target, name in ((path, "csv"), (sidecar_path(path), "csv sidecar")):
        check_output(target, [store.path], name=name)
    files.check_writable(path.parent, "csv")          # /proc: before the rows are read
    header, rows = table(store)
    sidecar = {"csv": Path(path).name, "source": _source(store), "rows": len(rows),
               "columns": [{"name": name, "unit": quantities.unit(name),
                            "type": quantities.kind(name)} for name in header],
               "fixed": store.identity, "code_version": store.code_version,
               "stale": store.stale,
               "command": shlex.join(sys.argv) if command is None else command}
    write_pair(path, header, rows, sidecar)
    return len(rows)


def _source(store) -> str:
    """What the CSV of ``store`` is made from: the store's content (Store.content_digest),
    whether it is stale, and the code of this module."""
    return hashlib.sha256(f"{store.content_digest()} {store.stale} ".encode()
                          + code_digest([__name__]).encode()).hexdigest()


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def current_rows(store, path) -> int | None:
    """The number of rows of the CSV at ``path`` when write_csv wrote it, and its
    sidecar, from what ``store`` holds now and the file is as written (its sidecar's
    ``source`` and ``csv_sha256``); else None: it must be written again."""
    path = Path(path)
    try:
        sidecar = json.loads(sidecar_path(path).read_text())
        unchanged = sidecar["csv_sha256"] == _sha256(path.read_bytes())
    except (OSError, ValueError, KeyError, TypeError, RecursionError):   # a sidecar not ours
        return None
    return sidecar["rows"] if unchanged and sidecar.get("source") == _source(store) else None


def write_pair(path, header, rows, sidecar) -> None:
    """The CSV at ``path`` and its ``sidecar`` (JSON at sidecar_path) with the CSV's sha256
    (``csv_sha256``), published together (files.published_together): never a CSV beside
    another CSV's sidecar."""
    path = Path(path)
    text = io.StringIO(newline="")
    out = csv.writer(text, lineterminator="\n")
    out.writerow(header)
    out.writerows([_cell(v) for v in row] for row in rows)
    data = text.getvalue().encode()
    with files.published_together(path.parent, name="csv") as stage:
        with atomic_output(stage / path.name, name="csv") as tmp:
            tmp.write_bytes(data)
        with atomic_output(sidecar_path(stage / path.name), name="csv sidecar") as tmp:
            tmp.write_text(json.dumps({**sidecar, "csv_sha256": _sha256(data)}, indent=1,
                                      sort_keys=True) + "\n")
