"""A sweep's store: one SQLite file (WAL mode), one committed transaction per finished run.

The store holds the sweep's identity (the procedure's shared parameters, see
Procedure.identity) and the code version (CODE_VERSION, a hash of generated/
and the kernel's C, with the package version). A sweep reopening the store
with another identity or code version is refused before anything is written.
Runs are keyed by their point (m_c and the varied value), so a resumed or
extended sweep computes only the points the store lacks.
"""
import json
import sqlite3
from pathlib import Path

from .descriptors import STEP_FIELDS

SCHEMA = f"""
CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS runs (
    m_c REAL NOT NULL, value REAL NOT NULL, params TEXT NOT NULL, status TEXT NOT NULL,
    t_final REAL NOT NULL, entrainment TEXT NOT NULL, n INTEGER NOT NULL, m INTEGER NOT NULL,
    steps_total INTEGER NOT NULL, nfev INTEGER NOT NULL,
    PRIMARY KEY (m_c, value)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS steps (
    m_c REAL NOT NULL, value REAL NOT NULL, k INTEGER NOT NULL,
    {", ".join(f"{name} {'INTEGER' if name == 'n_tc' else 'REAL'}" for name in STEP_FIELDS)},
    PRIMARY KEY (m_c, value, k)) WITHOUT ROWID;
"""

#: Columns of Store.runs() rows, in order.
RUN_FIELDS = ("m_c", "value", "params", "status", "t_final", "entrainment", "n", "m",
              "steps_total", "nfev")


class StoreError(RuntimeError):
    """A store that cannot be opened, or belongs to another sweep or code version."""


class Store:
    """One sweep's results on disk; see the module docstring."""

    def __init__(self, path, identity=None, code_version=None):
        """Open (or create) the store at ``path`` for the sweep ``identity`` made by
        ``code_version``; with neither given, open an existing store to read it."""
        self.path = Path(path)
        if identity is None:
            if not self.path.is_file():
                raise StoreError(f"store = {str(self.path)!r}: no such store")
            # Read-write, though nothing is written: the last connection to close
            # then folds the WAL back into the file.
            self._db = sqlite3.connect(self.path, isolation_level=None)
            return
        if self.path.is_dir():
            raise StoreError(f"store = {str(self.path)!r}: is a directory, not a file")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path, isolation_level=None)
            self._db.execute("PRAGMA journal_mode=WAL")
            self._db.execute("PRAGMA synchronous=NORMAL")
        except (OSError, sqlite3.Error) as e:
            raise StoreError(f"store = {str(self.path)!r}: cannot be opened for writing ({e})") \
                from None
        try:
            self._check_or_create(identity, code_version)
        except sqlite3.Error as e:
            self._db.close()
            raise StoreError(f"store = {str(self.path)!r}: cannot be written ({e})") from None
        except BaseException:
            self._db.close()
            raise

    def _check_or_create(self, identity, code_version):
        wanted = {"identity": json.dumps(identity, sort_keys=True),
                  "code_version": code_version}
        tables = {r[0] for r in self._db.execute("SELECT name FROM sqlite_master")}
        if "meta" in tables:
            have = dict(self._db.execute("SELECT name, value FROM meta"))
            if have.get("code_version") != code_version:
                raise StoreError(
                    f"store = {str(self.path)!r} was made by code version "
                    f"{have.get('code_version')!r}, this is {code_version!r}: "
                    "its runs would not be reproduced; use another output path")
            if have.get("identity") != wanted["identity"]:
                raise StoreError(
                    f"store = {str(self.path)!r} holds another sweep: {have.get('identity')} "
                    f"(this sweep: {wanted['identity']}); use another output path")
            return
        with self._transaction():
            for statement in SCHEMA.split(";"):
                if statement.strip():
                    self._db.execute(statement)
            self._db.executemany("INSERT INTO meta VALUES (?, ?)", wanted.items())

    def _transaction(self):
        db = self._db

        class _Tx:
            def __enter__(self):
                db.execute("BEGIN IMMEDIATE")

            def __exit__(self, kind, *_):
                db.execute("COMMIT" if kind is None else "ROLLBACK")

        return _Tx()

    @property
    def identity(self):
        return json.loads(self._meta("identity"))

    @property
    def code_version(self):
        return self._meta("code_version")

    def _meta(self, name):
        return self._db.execute("SELECT value FROM meta WHERE name = ?", (name,)).fetchone()[0]

    def done(self):
        """The (m_c, value) points already finished."""
        return set(self._db.execute("SELECT m_c, value FROM runs"))

    def add(self, m_c, value, result):
        """Commit one finished run (a dict from sweep.run_point) and its steps, atomically."""
        run = (m_c, value, result["params"], result["status"], result["t_final"],
               result["entrainment"], result["n"], result["m"], result["steps_total"],
               result["nfev"])
        with self._transaction():
            self._db.execute(f"INSERT INTO runs VALUES ({', '.join('?' * len(RUN_FIELDS))})",
                             run)
            self._db.executemany(
                f"INSERT INTO steps VALUES ({', '.join('?' * (3 + len(STEP_FIELDS)))})",
                [(m_c, value, k, *row) for k, row in enumerate(result["steps"])])

    def runs(self):
        """Every finished run as a dict (RUN_FIELDS), ordered by m_c, then value."""
        cur = self._db.execute(f"SELECT {', '.join(RUN_FIELDS)} FROM runs ORDER BY m_c, value")
        return [dict(zip(RUN_FIELDS, row)) for row in cur]

    def steps(self):
        """Every recorded step as a dict (m_c, value, k, STEP_FIELDS), in run order."""
        names = ("m_c", "value", "k", *STEP_FIELDS)
        cur = self._db.execute(f"SELECT {', '.join(names)} FROM steps ORDER BY m_c, value, k")
        return [dict(zip(names, row)) for row in cur]

    def close(self):
        self._db.close()

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.close()
