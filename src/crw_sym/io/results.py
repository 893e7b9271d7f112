"""Saved results of the commands beside the sweep (continued branches, tongues, basins,
hysteresis): one SQLite file each, versioned like a sweep's store.

A file has a ``meta`` table (name, value) holding its ``kind`` ("branch", "tongue",
"basin", "hysteresis"), the ``code_version`` that computed it (store.STORE_VERSION),
the base ``params`` as JSON, the workflow's ``settings`` as JSON and the ``digest`` of
everything else (a flipped byte, or an edit, is refused on reading); and one table per
group of equally long columns, each column of one type (REAL, INTEGER or TEXT).
A file is written whole under a temporary name and renamed into place
(files.atomic_output), so a reader never sees half of one; it replaces an earlier saved
result, never a sweep's store or any other file.
"""
import hashlib
import json
import sqlite3
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core import quantities
from ..core.descriptors import PSI_READING, STEP_FIELDS, describe
from ..core.params import Params
from ..core.schema import Z_NAMES
from ..util.files import OutputError, atomic_output, check_output
from . import export
from .store import STORE_VERSION, StoreError, connect_read_only, damage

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
    crw_sym.util.files.OutputError
        ``path`` holds something other than a saved result (a sweep's store, a folder),
        or cannot be written (a full disk); the earlier file is then left whole.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # An earlier result is replaced (by the rename, so a full disk or a kill leaves it
    # whole); any other SQLite file is refused.
    with atomic_output(path, name="result", replaces_sqlite=is_result(path)) as tmp:
        db = sqlite3.connect(tmp)
        try:
            _write(db, kind, params, tables, settings)
        except sqlite3.OperationalError as e:       # a full disk: name the file
            raise OutputError(f"result = {str(path)!r}: cannot be written ({e})") from None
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
        db.execute("INSERT INTO meta VALUES ('digest', ?)", (_digest(db),))


def _digest(db):
    """A hash of everything in the file but itself, as SQLite gives it back: a flipped
    byte in a value, which no PRAGMA check sees, changes it."""
    h = hashlib.sha256()
    for (table,) in db.execute("SELECT name FROM sqlite_master WHERE type = 'table' "
                               "ORDER BY name").fetchall():
        rows = db.execute("SELECT * FROM meta WHERE name != 'digest' ORDER BY name"
                          if table == "meta" else f"SELECT * FROM {table} ORDER BY rowid")
        h.update(repr((table, rows.fetchall())).encode())
    return h.hexdigest()


def _column(values, kind):
    """One column read back as the array it was written from (SQLite keeps NaN as NULL)."""
    if kind == "REAL":
        return np.array([np.nan if v is None else v for v in values], dtype=float)
    return np.array(values, dtype=int if kind == "INTEGER" else str)


def is_result(path) -> bool:
    """True when ``path`` is an SQLite file that says it is a saved result (its meta names
    a kind and a code version), whole or not: ``load`` then says what is wrong with it."""
    try:
        db = connect_read_only(Path(path))
    except sqlite3.Error:
        return False
    try:
        names = {r[0] for r in db.execute("SELECT name FROM meta")}
    except sqlite3.Error:
        return False
    finally:
        db.close()
    return {"kind", "code_version"} <= names and not {"identity"} & names


def meta(path) -> dict | None:
    """The meta table of a file written by ``save`` (kind, code_version, params, settings
    and the digest of the rest), as written, its tables neither read nor checked; None
    where there is no such file or table (``load`` then says what is wrong)."""
    try:
        db = connect_read_only(Path(path))
    except sqlite3.Error:
        return None
    try:
        return dict(db.execute("SELECT name, value FROM meta"))
    except sqlite3.Error:
        return None
    finally:
        db.close()


def load(path, verify: str = "quick") -> Saved:
    """Read a file written by ``save``.

    Parameters
    ----------
    path : path-like
        The file.
    verify : {"quick", "full"}
        SQLite's quick_check of its pages, or the full integrity_check.

    Raises
    ------
    StoreError
        No such file, a damaged file, or a file that is not a saved result.
    """
    path = Path(path)
    if not path.is_file():
        raise StoreError(f"result = {str(path)!r}: no such file")
    try:
        db = connect_read_only(path)
    except sqlite3.Error as e:
        raise StoreError(f"result = {str(path)!r}: cannot be read ({e})") from None
    try:
        pragma = {"quick": "quick_check", "full": "integrity_check"}[verify]
        found = damage(db, pragma)
        if found:
            raise StoreError(f"result = {str(path)!r}: is damaged ({pragma}: {found})")
        meta = dict(db.execute("SELECT name, value FROM meta"))
        if not {"kind", "code_version"} <= set(meta):
            raise StoreError(f"result = {str(path)!r}: is not a saved result (its meta names "
                             "no kind and code version)")
        if "digest" not in meta:
            raise StoreError(f"result = {str(path)!r}: has no digest (made before 0.1.0's "
                             "results had one, or not by crw): compute it again")
        if meta["digest"] != _digest(db):
            raise StoreError(f"result = {str(path)!r}: is altered (its contents do not match "
                             "the digest written with them)")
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
    except (sqlite3.Error, KeyError, TypeError, ValueError, RecursionError) as e:
        raise StoreError(f"result = {str(path)!r}: is not a saved result "
                         f"({str(e)[:80]})") from None
    finally:
        db.close()


def write_result_csv(saved: Saved, source, path, command: str) -> int:
    """Write a saved result as tidy CSV at ``path`` (`crw export`): one row per row of
    each of its tables, the column ``table`` naming it, then the union of their columns
    (empty where a table has none); beside it (export.sidecar_path) the kind, base
    parameters, settings, code version (``stale`` where it is not this one's) and
    command. Returns the rows written."""
    header = ["table", *dict.fromkeys(n for t in saved.tables.values() for n in t)]
    rows = [[table, *(columns[n][k].item() if n in columns else None for n in header[1:])]
            for table, columns in saved.tables.items()
            for k in range(len(next(iter(columns.values()), ())))]
    for target, name in ((path, "csv"), (export.sidecar_path(path), "csv sidecar")):
        check_output(target, [source], name=name)
    sidecar = {"csv": Path(path).name, "kind": saved.kind, "code_version": saved.code_version,
               "stale": saved.code_version != STORE_VERSION,
               "params": saved.params.record(), "settings": saved.settings, "command": command,
               "columns": [{"name": n, "unit": quantities.unit(n, "")} for n in header]}
    export.write_pair(path, header, rows, sidecar)
    return len(rows)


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
        "psi": {f"psi_{PSI_READING}": np.asarray(gait.psi(), float)}}, n=gait.n, m=gait.m,
        stable=bool(gait.stable))
