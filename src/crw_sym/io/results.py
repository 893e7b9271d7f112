"""Saved results of the commands beside the sweep (continued branches, tongues, basins,
hysteresis): one SQLite file each, versioned like a sweep's store.

A file has a ``meta`` table (name, value) holding its ``kind`` ("branch", "tongue",
"basin", "hysteresis"), the ``code_version`` that computed it (store.STORE_VERSION),
the base ``params`` as JSON and the workflow's ``settings`` as JSON; and one table per
group of equally long columns, each column of one type (REAL, INTEGER or TEXT).
A file is written whole under a temporary name and renamed into place
(files.atomic_output), so a reader never sees half of one; it replaces an earlier saved
result, never a sweep's store or any other file.
"""
import json
import sqlite3
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.descriptors import STEP_FIELDS, describe
from ..core.params import Params
from ..core.schema import Z_NAMES
from ..util.files import atomic_output
from .store import STORE_VERSION, StoreError, connect_read_only

_SQL_TYPE = {"f": "REAL", "i": "INTEGER", "b": "INTEGER", "U": "TEXT", "O": "TEXT"}


@dataclass(frozen=True)
class Saved:
    """A saved result as read back: its kind, code version, base parameters, settings,
    and its tables (table name -> column name -> 1-d array)."""

    kind: str
    code_version: str
    params: Params
    settings: dict
    tables: dict


def save(path, kind: str, params: Params, tables: dict, **settings) -> Path:
    """Write a result to ``path``, replacing any earlier file there.

    Parameters
    ----------
    path : path-like
        The SQLite file (its folder is created).
    kind : str
        What the result is ("branch", "tongue", "basin", "hysteresis").
    params : Params
        The parameters it was computed from.
    tables : dict
        Table name -> {column name: 1-d sequence}, the columns of a table equally long.
    **settings
        JSON-serialisable settings of the workflow (ranges, grid sizes, n and m).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        Columns of one table of different lengths.
    OSError
        The file cannot be written.
    crw_sym.util.files.OutputError
        ``path`` holds something other than a saved result (a sweep's store, a folder).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if _is_result(path):
        path.unlink()           # an earlier result is replaced; any other file is refused
    with atomic_output(path, name="result") as tmp:
        db = sqlite3.connect(tmp)
        try:
            _write(db, kind, params, tables, settings)
        finally:
            db.close()
    return path


def _write(db, kind, params, tables, settings):
    with db:
        db.execute("CREATE TABLE meta (name TEXT PRIMARY KEY, value TEXT NOT NULL)")
        db.executemany("INSERT INTO meta VALUES (?, ?)", [
            ("kind", kind), ("code_version", STORE_VERSION),
            ("params", json.dumps(params.record(), sort_keys=True)),
            ("settings", json.dumps(settings, sort_keys=True))])
        for table, columns in tables.items():
            arrays = {name: np.asarray(column) for name, column in columns.items()}
            shapes = {name: a.shape for name, a in arrays.items()}
            if len(set(shapes.values())) > 1 or any(len(s) != 1 for s in shapes.values()):
                raise ValueError(f"table {table!r}: columns of shapes {shapes}: must be "
                                 "1-d and equally long")
            db.execute(f"CREATE TABLE {table} ("
                       + ", ".join(f"{name} {_SQL_TYPE[a.dtype.kind]}"
                                   for name, a in arrays.items()) + ")")
            db.executemany(f"INSERT INTO {table} VALUES ({', '.join('?' * len(arrays))})",
                           zip(*(a.tolist() for a in arrays.values())))


def _column(values, kind):
    """One column read back as the array it was written from (SQLite keeps NaN as NULL)."""
    if kind == "REAL":
        return np.array([np.nan if v is None else v for v in values], dtype=float)
    return np.array(values, dtype=int if kind == "INTEGER" else str)


def _is_result(path):
    try:
        load(path)
    except StoreError:
        return False
    return True


def load(path) -> Saved:
    """Read a file written by ``save``.

    Raises
    ------
    StoreError
        No such file, or a file that is not a saved result.
    """
    path = Path(path)
    if not path.is_file():
        raise StoreError(f"result = {str(path)!r}: no such file")
    db = connect_read_only(path)
    try:
        meta = dict(db.execute("SELECT name, value FROM meta"))
        names = [r[0] for r in db.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table' AND name != 'meta'")]
        tables = {}
        for table in names:
            types = [(r[1], r[2]) for r in db.execute(f"PRAGMA table_info({table})")]
            rows = db.execute(f"SELECT * FROM {table}").fetchall()
            tables[table] = {name: _column([r[k] for r in rows], kind)
                             for k, (name, kind) in enumerate(types)}
        return Saved(meta["kind"], meta["code_version"], Params(**json.loads(meta["params"])),
                     json.loads(meta["settings"]), tables)
    except (sqlite3.Error, KeyError) as e:
        raise StoreError(f"result = {str(path)!r}: is not a saved result ({e})") from None
    finally:
        db.close()


# The saved forms of the two commands without a workflow module of their own: one run
# (`crw simulate`) and one gait (`crw orbit`), with their file stems.

def run_stem(params: Params) -> str:
    """A run of `crw simulate`."""
    return f"run_fc{params.f_c:g}_mc{params.m_c:g}_phi{params.phi:g}"


def gait_stem(gait) -> str:
    """A gait of `crw orbit`."""
    return f"gait_{gait.n}to{gait.m}_fc{gait.params.f_c:g}_mc{gait.params.m_c:g}"


def save_run(run, path, t_end: float) -> Path:
    """Write a simulate.Run of ``t_end`` seconds [s] as a saved result (kind "run"):
    table ``steps``, one row per recorded step with the descriptors of Section 4.1
    (descriptors.STEP_FIELDS: times [s], f_w [Hz], psi [rad], speed [m/s], lambda2_min
    [N]); its status and final time [s] in the settings."""
    d = describe(run)
    return save(path, "run", run.params, {"steps": {name: d[name] for name in STEP_FIELDS}},
                t_end=t_end, status=run.status, t_final=run.t_final)


def save_gait(gait, path) -> Path:
    """Write an orbits.Gait as a saved result (kind "gait"): table ``z`` (its one row:
    L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s], period [s], f_w [Hz], speed [m/s]),
    table ``multipliers`` (re, im, largest modulus first) and table ``psi`` (its phase
    differences [rad]); n, m and stability in the settings."""
    mu = np.asarray(gait.multipliers)
    return save(path, "gait", gait.params, {
        "z": {**{name: [v] for name, v in zip(Z_NAMES, gait.z)}, "period": [gait.period],
              "f_w": [gait.f_w], "speed": [gait.speed]},
        "multipliers": {"re": mu.real, "im": mu.imag},
        "psi": {"psi": np.asarray(gait.psi(), float)}}, n=gait.n, m=gait.m,
        stable=bool(gait.stable))
