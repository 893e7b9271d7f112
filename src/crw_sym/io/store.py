"""A sweep's store: one SQLite file, one committed transaction per finished run.

The store holds the sweep's identity (the procedure's shared parameters, see
Procedure.identity) and the code version (STORE_VERSION: CODE_VERSION, a hash of
generated/ and the kernel's C, with the package version and the tables' layout). A sweep
reopening the store with another identity or code version is refused before anything is
written, and so is any file that is not a crw store. Runs are keyed by their point (m_c
and the varied value), so a resumed or extended sweep computes only the points the store
lacks. In the file the varied value's column is named after its parameter (f_c, phi: the
identity's ``varied``); runs() and steps() give it as ``value``, as RUN_FIELDS names it.

One writer at a time: a writer holds an exclusive lock on the file (util.locks: flock on
POSIX, a byte range beyond the data on Windows; released by the system when the process
ends, however it ends); a second writer waits for it.

A store is checked when it is opened: ``PRAGMA quick_check`` always, the full
``integrity_check`` and each run's digest (a hash of its row and its steps, written with
them: a flipped byte inside a value, which SQLite's checks do not see) where a sweep
resumes it or it is exported (``verify="full"``). A
damaged store, or one whose tables or meta are not a crw store's, is a StoreError naming
the file and what is wrong, and nothing of it is read as data.
While written the store is in WAL mode (readers go on reading); the writer leaves it in
rollback-journal mode, one file with nothing beside it. Readers open the file read-only,
so a store in a read-only folder can be read.
"""
import hashlib
import json
import os
import sqlite3
import tempfile
from pathlib import Path
from urllib.parse import quote

from ..core.descriptors import STEP_FIELDS
from ..core.kernel import CODE_VERSION
from ..core.schema import OPTIONAL_FIELDS, POINT_FIELDS, RUN_FIELDS
from ..util import files, locks
from ..util.version import VERSION as __version__

#: The layout of the tables, raised whenever their columns change (2: psi named by its
#: reading of mid-stance, psi_vertical_i and psi_floor_i, and wrapped to [-pi, pi)).
STORE_LAYOUT = 2

#: What a store's code version is: the kernel's hash, the package version and the layout.
STORE_VERSION = f"{CODE_VERSION}+{__version__}+layout{STORE_LAYOUT}"

_SQL_TYPE = {float: "REAL", str: "TEXT", int: "INTEGER"}
_PRAGMAS = {"quick": "quick_check", "full": "integrity_check"}



def _column(name, varied):
    """The column in the file of a field of RUN_FIELDS: the varied value's named after
    its parameter."""
    return varied if name == "value" else name


def damage(db, pragma) -> str:
    """SQLite's first finding of ``PRAGMA pragma`` (quick_check or integrity_check) on
    ``db`` as one line of at most 60 characters (its "*** in database main ***" heading
    left out); empty when the pages are whole."""
    found = [str(r[0]) for r in db.execute(f"PRAGMA {pragma}").fetchmany(3)]
    if found == ["ok"]:
        return ""
    lines = [line for f in found for line in f.splitlines()
             if line.strip() and not line.startswith("***")]
    return " ".join((lines or found)[0].split())[:60]


def schema(varied: str) -> str:
    """The store's tables, for a sweep varying the parameter ``varied``."""
    point = ", ".join(_column(f, varied) for f in POINT_FIELDS)
    runs = ", ".join(f"{_column(name, varied)} {_SQL_TYPE[kind]}"
                     + ("" if name in OPTIONAL_FIELDS else " NOT NULL")
                     for name, kind in RUN_FIELDS.items())
    step_point = ", ".join(f"{_column(name, varied)} {_SQL_TYPE[RUN_FIELDS[name]]} NOT NULL"
                           for name in POINT_FIELDS)
    steps = ", ".join(f"{name} {'INTEGER' if name == 'n_tc' else 'REAL'}"
                      for name in STEP_FIELDS)
    return f"""
CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT NOT NULL) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS runs ({runs}, PRIMARY KEY ({point})) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS steps ({step_point}, k INTEGER NOT NULL, {steps},
    PRIMARY KEY ({point}, k)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS digests ({step_point}, digest TEXT NOT NULL,
    PRIMARY KEY ({point})) WITHOUT ROWID;
"""


class StoreError(RuntimeError):
    """A store that cannot be opened, or belongs to another sweep or code version."""


def connect_read_only(path):
    """A read-only connection; ``immutable`` where the folder is not writable (no
    WAL index can be made there, and no writer can be at work) and no committed run
    waits in a write-ahead log (which ``immutable`` would not read)."""
    wal = path.with_name(path.name + "-wal")
    settled = not wal.exists() or wal.stat().st_size == 0
    immutable = "&immutable=1" if settled and not os.access(path.parent, os.W_OK) else ""
    uri = f"file:{quote(str(path.resolve()))}?mode=ro{immutable}"
    return sqlite3.connect(uri, uri=True, isolation_level=None)


class Store:
    """One sweep's results on disk; see the module docstring."""

    def __init__(self, path, identity: dict | None = None, code_version: str | None = None,
                 *, on_wait=None, verify: str = "quick"):
        """Open a store.

        Parameters
        ----------
        path : path-like
            The store's SQLite file.
        identity : dict, optional
            The sweep's identity (Procedure.identity). Given, the store is opened for
            writing (created if absent); omitted, an existing store is opened read-only.
        code_version : str, optional
            The version writing (STORE_VERSION); needed with ``identity``.
        on_wait : callable, optional
            Called once, with no argument, before waiting for another writer's lock.
        verify : {"quick", "full"}
            How an existing store's pages are checked: SQLite's quick_check, or its full
            integrity_check (a resumed sweep always has the full one).

        Raises
        ------
        StoreError
            No such store (reading), a folder or a file that is not a crw store, a
            damaged store, a store of another sweep or code version, or a path that
            cannot be written.
        """
        self.path = Path(path)
        self._lock, self._writing = None, False
        if self.path.is_dir():
            raise StoreError(f"store = {str(self.path)!r}: is a directory, not a file")
        if identity is None:
            if not self.path.is_file():
                raise StoreError(f"store = {str(self.path)!r}: no such store")
            self._db = self._guard(lambda: connect_read_only(self.path), "cannot be read")
            try:
                self._guard(lambda: self._verify(_PRAGMAS[verify]), "cannot be read")
                self._guard(self._check_is_store, "cannot be read")
                self._varied = self.identity["varied"]
                if verify == "full":
                    self._guard(self._check_digests, "cannot be read")
            except BaseException:
                self._db.close()
                raise
            return
        self._varied = identity["varied"]
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._guard(lambda: self._create_whole(identity, code_version), "cannot be written")
            self._lock = open(self.path, "ab")     # noqa: SIM115 - held while the store is open
        except OSError as e:
            raise StoreError(f"store = {str(self.path)!r}: cannot be opened for writing ({e})") \
                from None
        self._db = None
        try:
            self._acquire(on_wait)
            self._db = self._guard(lambda: sqlite3.connect(self.path, isolation_level=None),
                                   "cannot be opened for writing")
            self._guard(lambda: self._check_or_create(identity, code_version),
                        "cannot be written")
            self._writing = True
        except BaseException:
            self.close()
            raise

    def _create_whole(self, identity, code_version):
        """Make a new store appear whole: its schema and meta are written under a temporary
        name (util.files's, so a writer killed meanwhile leaves a file the next output into
        the folder removes) and linked into place, so that no reader ever finds the empty
        file a store is while its schema is being written. Another writer that links
        first wins; this one then opens its store as an existing one."""
        if self.path.exists():
            return
        files.clean(self.path.parent)
        fd, name = tempfile.mkstemp(prefix=f".{self.path.stem}.{os.getpid()}.",
                                    suffix=".tmp.sqlite", dir=self.path.parent)
        os.close(fd)
        tmp = Path(name)
        try:
            self._db = sqlite3.connect(tmp, isolation_level=None)
            try:
                self._check_or_create(identity, code_version)
            finally:
                self._db.close()
                self._db = None
            try:
                os.link(tmp, self.path)
            except FileExistsError:
                pass
            except OSError:                 # a file system without hard links
                if not self.path.exists():
                    os.replace(tmp, self.path)
        finally:
            tmp.unlink(missing_ok=True)

    def _guard(self, action, what):
        """``action()``, its SQLite errors as a StoreError saying ``what`` failed (text
        that is not UTF-8 is a damaged page too)."""
        try:
            return action()
        except (sqlite3.Error, UnicodeDecodeError) as e:
            raise StoreError(f"store = {str(self.path)!r}: {what} ({str(e)[:80]})") from None

    def _digest(self, point):
        """A hash of the run at ``point`` and its steps, as SQLite gives them back."""
        where = " AND ".join(f"{_column(f, self._varied)} = ?" for f in POINT_FIELDS)
        rows = [self._db.execute(f"SELECT * FROM {table} WHERE {where}{order}", point)
                .fetchall() for table, order in (("runs", ""), ("steps", " ORDER BY k"))]
        return hashlib.sha256(repr(rows).encode()).hexdigest()

    def _check_digests(self):
        """Refuse a store whose runs do not match the digests written with them (a flipped
        byte inside a value, which no PRAGMA check sees). Every run has one in a store
        made with digests (meta ``digests``); an older one's earlier runs have none."""
        if "digests" not in self._tables():
            return
        point = ", ".join(_column(f, self._varied) for f in POINT_FIELDS)
        digests = dict(((a, b), d) for a, b, d in self._db.execute(
            f"SELECT {point}, digest FROM digests"))
        every = self._db.execute("SELECT 1 FROM meta WHERE name = 'digests'").fetchone()
        for key in self._db.execute(f"SELECT {point} FROM runs").fetchall():
            if key in digests or every:
                if digests.pop(key, None) != self._digest(key):
                    raise StoreError(f"store = {str(self.path)!r}: is altered: the run at "
                                     f"{point} = {key} does not match its digest")
        if digests:
            raise StoreError(f"store = {str(self.path)!r}: is altered: a digest without its "
                             f"run at {point} = {next(iter(digests))}")

    def _acquire(self, on_wait):
        locks.lock(self._lock, on_wait)

    def _verify(self, pragma):
        """Refuse a store whose pages SQLite finds damaged (``pragma``: quick_check or
        integrity_check)."""
        found = damage(self._db, pragma)
        if found:
            raise StoreError(f"store = {str(self.path)!r}: is damaged ({pragma}: {found})")

    def _tables(self):
        return {r[0] for r in self._db.execute("SELECT name FROM sqlite_master")}

    def _check_is_store(self, advice=""):
        """Refuse, untouched, a database that is not a crw store."""
        tables = self._tables()
        meta = dict(self._db.execute("SELECT name, value FROM meta")) if "meta" in tables else {}
        if not {"meta", "runs", "steps"} <= tables or not {"identity", "code_version"} <= set(meta):
            raise StoreError(f"store = {str(self.path)!r}: is not a crw store (tables "
                             f"{sorted(tables)[:6]}){advice}")
        try:
            identity = json.loads(meta["identity"])
        except (ValueError, RecursionError):        # not JSON, or nested past the stack
            identity = None
        varied = identity.get("varied") if isinstance(identity, dict) else None
        columns = {r[1] for r in self._db.execute("PRAGMA table_info(runs)")} | {
            r[1] for r in self._db.execute("PRAGMA table_info(steps)")}
        wanted = {_column(f, varied) for f in (*POINT_FIELDS, *STEP_FIELDS)}
        if not isinstance(varied, str) or not wanted <= columns:
            missing = sorted(wanted - columns)[:3] if isinstance(varied, str) else "varied"
            raise StoreError(f"store = {str(self.path)!r}: is not a crw store (its identity "
                             f"or columns are altered: {missing} missing){advice}")

    def _check_or_create(self, identity, code_version):
        wanted = {"identity": json.dumps(identity, sort_keys=True),
                  "code_version": code_version}
        existing = bool(self._tables())
        if existing:
            self._verify("integrity_check")
            self._check_is_store("; use another output path")
            self._check_digests()
            have = dict(self._db.execute("SELECT name, value FROM meta"))
            if have["code_version"] != code_version:
                raise StoreError(
                    f"store = {str(self.path)!r} was made by code version "
                    f"{have['code_version']!r}, this is {code_version!r}: "
                    "its runs would not be reproduced; use another output path")
            if have["identity"] != wanted["identity"]:
                raise StoreError(
                    f"store = {str(self.path)!r} holds another sweep: {have['identity']} "
                    f"(this sweep: {wanted['identity']}); use another output path")
        self._db.execute("PRAGMA journal_mode=WAL")     # while written: readers go on reading
        with self._transaction():
            for statement in schema(self._varied).split(";"):     # IF NOT EXISTS: digests
                if statement.strip():                              # join an older store
                    self._db.execute(statement)
            if not existing:
                self._db.executemany("INSERT INTO meta VALUES (?, ?)",
                                     [*wanted.items(), ("digests", "every run")])
        self._db.execute("PRAGMA synchronous=NORMAL")

    def _transaction(self):
        db = self._db

        class _Tx:
            def __enter__(self):
                db.execute("BEGIN IMMEDIATE")

            def __exit__(self, kind, *_):
                db.execute("COMMIT" if kind is None else "ROLLBACK")

        return _Tx()

    @property
    def identity(self) -> dict:
        """The sweep's identity (Procedure.identity)."""
        return json.loads(self._meta("identity"))

    @property
    def code_version(self) -> str:
        """The code version that made the store."""
        return self._meta("code_version")

    @property
    def stale(self) -> bool:
        """True when another code version made the store: its runs would not be reproduced."""
        return self.code_version != STORE_VERSION

    def _meta(self, name):
        return self._db.execute("SELECT value FROM meta WHERE name = ?", (name,)).fetchone()[0]

    def _columns(self, names):
        """SELECT's list for fields of RUN_FIELDS, each read back under its field name;
        NULL for a run field the store has no column for (a store made before the field
        existed: OPTIONAL_FIELDS)."""
        have = {row[1] for row in self._db.execute("PRAGMA table_info(runs)")}

        def column(n):
            name = _column(n, self._varied)
            return name if name in have or n not in OPTIONAL_FIELDS else "NULL"
        return ", ".join(f"{column(n)} AS {n}" for n in names)

    def done(self) -> set:
        """The (m_c, value) points already finished."""
        return self._guard(lambda: set(self._db.execute(
            f"SELECT {self._columns(POINT_FIELDS)} FROM runs")), "cannot be read")

    def add(self, m_c: float, value: float, result: dict) -> None:
        """Commit one finished run and its steps, atomically.

        Parameters
        ----------
        m_c : float
            The run's wobbling mass [kg].
        value : float
            The run's value of the varied parameter.
        result : dict
            Its record, from recorded.run_point.
        """
        run = (m_c, value, *(result[f] for f in RUN_FIELDS if f not in POINT_FIELDS))

        def commit():
            with self._transaction():
                self._db.execute(
                    f"INSERT INTO runs VALUES ({', '.join('?' * len(RUN_FIELDS))})", run)
                self._db.executemany(
                    f"INSERT INTO steps VALUES ({', '.join('?' * (3 + len(STEP_FIELDS)))})",
                    [(m_c, value, k, *row) for k, row in enumerate(result["steps"])])
                self._db.execute("INSERT INTO digests VALUES (?, ?, ?)",
                                 (m_c, value, self._digest((m_c, value))))
        # A full disk rolls the run back: the store keeps every run before it.
        self._guard(commit, "cannot be written")

    def content_digest(self) -> str:
        """A hash of what the store holds, its identity, code version and every run with its
        steps, from the digest written with each run (checked against the run whenever a
        writer opens the store), computed where a run of an older store has none: what a
        figure or a CSV drawn from the store is made of, without reading every step."""
        def digest():
            point = ", ".join(_column(f, self._varied) for f in POINT_FIELDS)
            written = dict(((a, b), d) for a, b, d in self._db.execute(
                f"SELECT {point}, digest FROM digests")) if "digests" in self._tables() else {}
            h = hashlib.sha256(f"{self._meta('identity')} {self.code_version}".encode())
            for key in self._db.execute(f"SELECT {point} FROM runs ORDER BY {point}"):
                h.update(f"{key} {written.get(key) or self._digest(key)}".encode())
            return h.hexdigest()
        return self._guard(digest, "cannot be read")

    def runs(self) -> list[dict]:
        """Every finished run as a dict (RUN_FIELDS), ordered by m_c, then value."""
        return self._guard(lambda: [dict(zip(RUN_FIELDS, row)) for row in self._db.execute(
            f"SELECT {self._columns(RUN_FIELDS)} FROM runs ORDER BY m_c, value")],
            "cannot be read")

    def steps(self) -> list[dict]:
        """Every recorded step as a dict (m_c, value, k, STEP_FIELDS), in run order."""
        names = (*POINT_FIELDS, "k", *STEP_FIELDS)
        return self._guard(lambda: [dict(zip(names, row)) for row in self._db.execute(
            f"SELECT {self._columns(names)} FROM steps ORDER BY m_c, value, k")],
            "cannot be read")

    def close(self) -> None:
        """Close the database, then release the writer's lock. A writer leaves the store
        in rollback-journal mode, one file that readers open without a WAL index beside
        it (unless a reader still has it open: then it stays in WAL mode)."""
        if self._db is not None:
            if self._writing:
                try:
                    self._db.execute("PRAGMA busy_timeout=100")
                    self._db.execute("PRAGMA journal_mode=DELETE")
                except sqlite3.OperationalError:
                    pass            # a reader has it open; the next writer settles it
            self._db.close()
        if self._lock is not None:
            self._lock.close()

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.close()


def set_aside_if_stale(path) -> Path | None:
    """Rename the store at ``path`` (and its WAL files) aside if another code version
    made it; nothing in it is changed, and no earlier set-aside store is overwritten.

    Parameters
    ----------
    path : path-like
        The store's SQLite file; nothing happens if there is none.

    Returns
    -------
    Path or None
        The new name (``NAME.<version>.sqlite``, or ``NAME.<version>.<k>.sqlite`` with
        the first k free), or None if nothing was set aside.

    Raises
    ------
    StoreError
        The file is not a crw store.
    """
    path = Path(path)
    if not path.is_file():
        return None
    with Store(path) as store:
        version = store.code_version
    if version == STORE_VERSION:
        return None
    names = (f"{path.stem}.{version}" + (f".{k}" if k else "") + ".sqlite" for k in range(10**6))
    aside = next(path.with_name(name) for name in names
                 if not any(path.with_name(name + s).exists() for s in ("", "-wal", "-shm")))
    for suffix in ("", "-wal", "-shm"):
        old = path.with_name(path.name + suffix)
        if old.exists():
            old.rename(aside.with_name(aside.name + suffix))
    return aside
