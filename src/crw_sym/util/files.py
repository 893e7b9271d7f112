"""Output files that are never half-written and never written over an input or a store.

Every file the package writes (CSV, JSON, figures, arrays, saved results) goes through
``atomic_output``: it is written under a temporary name in the destination's folder and
renamed into place, so a reader sees the old file or the new one, never part of one, and
a full disk or a kill leaves the old one whole. A result of several files (an optimum's
JSON, CSV, sidecar and figure) is written into a staging folder through
``published_together`` and moved into place as one unit: once it is sealed, the next run
finishes the move if this one was killed half way; unsealed, it is removed. Temporary
files and staging folders left by a process that died are removed by the next output into
their folder (``clean``). ``check_output`` refuses, before anything is computed, an
output path that is one of the command's inputs or that holds an SQLite store.
"""
import contextlib
import os
import re
import shutil
import tempfile
import time
from pathlib import Path

SQLITE_MAGIC = b"SQLite format 3\x00"
_UMASK = os.umask(0o022)                # read once: os.umask can only be read by setting it
os.umask(_UMASK)

#: Staging folders of published_together: ``.crw-stage-<pid>-<random>``.
STAGE_PREFIX = ".crw-stage-"
#: The file that seals a staging folder: its content is complete and may be moved in.
SEAL = ".sealed"
#: Temporary files of atomic_output: ``.<stem>.<pid>.<random>.tmp<suffix>``.
_TEMPORARY = re.compile(r"^\..*\.(\d+)\.[A-Za-z0-9_]+\.tmp(\.[^.]*)?$")
_STAGE = re.compile(rf"^{re.escape(STAGE_PREFIX)}(\d+)-[A-Za-z0-9_]+$")
#: Where a process's liveness cannot be asked (os.kill(pid, 0) would end it on Windows),
#: its leftovers are taken for dead after this many seconds.
_STALE_AFTER = 24 * 3600.0


class OutputError(ValueError):
    """An output path that would destroy data, or that cannot be written."""


def is_sqlite(path):
    """True when ``path`` is a file that begins with SQLite's header (whatever its name)."""
    try:
        with open(path, "rb") as f:
            return f.read(len(SQLITE_MAGIC)) == SQLITE_MAGIC
    except OSError:
        return False


def _same_file(a, b):
    try:
        return os.path.samefile(a, b)
    except OSError:
        return Path(a).resolve() == Path(b).resolve()


def check_output(path, inputs=(), *, name="output", replaces_sqlite=False):
    """Refuse ``path`` if writing it could destroy data.

    Parameters
    ----------
    path : path-like
        The file about to be written.
    inputs : iterable of path-like
        The files the command reads.
    name : str
        The option that gave ``path``, for the message.
    replaces_sqlite : bool
        The SQLite file at ``path`` is the writer's own earlier result, which it replaces.

    Raises
    ------
    OutputError
        ``path`` is one of ``inputs``, is an SQLite store, is a folder, or its folder
        does not exist or cannot be written.
    """
    path = Path(path)
    for source in inputs:
        if _same_file(path, source):
            raise OutputError(f"{name} = {str(path)!r} is the input {str(source)!r}: "
                              "refusing to write over it")
    if path.is_dir():
        raise OutputError(f"{name} = {str(path)!r} is a folder, not a file")
    if not replaces_sqlite and is_sqlite(path):
        raise OutputError(f"{name} = {str(path)!r} holds an SQLite store: refusing to "
                          "write over it")
    if not path.parent.is_dir():
        raise OutputError(f"{name} = {str(path)!r}: its folder {str(path.parent)!r} "
                          "does not exist")
    if not os.access(path.parent, os.W_OK):
        raise OutputError(f"{name} = {str(path)!r}: its folder {str(path.parent)!r} "
                          "cannot be written")


def check_writable(folder, name="output") -> None:
    """Refuse, before any work, a folder in which no file can be made (a read-only mount,
    /proc, a folder of another user): one is made there and removed.

    Raises
    ------
    OutputError
        Naming ``folder`` and why.
    """
    try:
        fd, probe = tempfile.mkstemp(prefix=f".probe.{os.getpid()}.", suffix=".tmp",
                                     dir=folder)
    except OSError as e:
        raise OutputError(f"{name} = {str(folder)!r}: cannot be written "
                          f"({e.strerror or e})") from None
    os.close(fd)
    os.unlink(probe)


def check_makeable(folder, name="output") -> None:
    """Refuse, before any work, a folder yet to be made that cannot be: its nearest
    existing ancestor is a file, or a folder in which no folder can be made (a read-only
    mount). A folder is made there and removed; ``folder`` itself is not made.

    Raises
    ------
    OutputError
        Naming ``folder`` and why.
    """
    ancestor = Path(folder).absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    try:
        os.rmdir(tempfile.mkdtemp(prefix=f".probe.{os.getpid()}.", dir=ancestor))
    except OSError as e:
        raise OutputError(f"{name} = {str(folder)!r}: cannot be made "
                          f"({e.strerror or e})") from None


def unwritable(name, path, error):
    """The OutputError of a write to ``path`` that failed with the OSError ``error`` (a
    full disk's ENOSPC names no file: this names it)."""
    return OutputError(f"{name} = {str(path)!r}: cannot be written "
                       f"({error.strerror or error})")


@contextlib.contextmanager
def atomic_output(path, inputs=(), *, name="output", replaces_sqlite=False):
    """Yield a temporary path beside ``path`` (same suffix, so writers that go by the
    suffix pick the right format); on success it is renamed onto ``path``, on any
    error removed. ``check_output`` is applied first, and ``clean`` to the folder.

    Raises
    ------
    OutputError
        As check_output; or the file cannot be written (a full disk), naming ``path``.
    """
    path = Path(path)
    check_output(path, inputs, name=name, replaces_sqlite=replaces_sqlite)
    clean(path.parent)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.{os.getpid()}.",
                               suffix=f".tmp{path.suffix}", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_UMASK)     # as open() would have made it
        os.replace(tmp, path)
    except OSError as e:
        if e.filename is not None and Path(e.filename) != tmp:
            raise
        raise unwritable(name, path, e) from None
    finally:
        tmp.unlink(missing_ok=True)


@contextlib.contextmanager
def published_together(folder, *, name="--out", replaces_sqlite=lambda path: False):
    """Yield a staging folder inside ``folder``: every file written into it is moved into
    ``folder`` under the same name, as one unit, when the block ends without error (and
    removed with the staging folder when it does not).

    Before the seal, each file's destination is held to ``check_output`` (``name`` the
    option that gave ``folder``; ``replaces_sqlite(destination)`` true where the SQLite
    file there is the writer's own earlier result): a store, or a folder, of the same name
    refuses the whole unit. The staging folder is sealed before the first file moves; a
    run killed between the moves leaves it sealed, and the next output into ``folder``
    finishes them (``clean``), so the files are never a mixture of two runs for longer
    than one run's gap.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        clean(folder)
        stage = Path(tempfile.mkdtemp(prefix=f"{STAGE_PREFIX}{os.getpid()}-", dir=folder))
    except OSError as e:
        raise unwritable(name, folder, e) from None
    try:
        yield stage
        for item in stage.iterdir():
            destination = folder / item.name
            check_output(destination, name=name,
                         replaces_sqlite=replaces_sqlite(destination))
        (stage / SEAL).touch()
        _move_in(stage)
    except OutputError as e:          # name the file where it was going, not the stage
        raise OutputError(str(e).replace(str(stage), str(folder))) from None
    except OSError as e:
        raise unwritable(name, folder, e) from None
    finally:
        if (stage / SEAL).exists():     # sealed: an interruption must not leave half moved
            _move_in(stage)
        shutil.rmtree(stage, ignore_errors=True)


def _move_in(stage):
    for item in sorted(stage.iterdir()):
        if item.name != SEAL:
            os.chmod(item, 0o666 & ~_UMASK)
            os.replace(item, stage.parent / item.name)


def _dead(pid, path):
    if os.name != "posix":
        return time.time() - path.stat().st_mtime > _STALE_AFTER
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False            # alive, another user's
    return False


def clean(folder) -> None:
    """Remove from ``folder`` the temporary files and unsealed staging folders of processes
    that died, and finish the moves of sealed ones; a live process's are left alone."""
    try:
        entries = list(Path(folder).iterdir())
    except OSError:
        return
    for entry in entries:
        match = _TEMPORARY.match(entry.name) or _STAGE.match(entry.name)
        try:
            if not match or not _dead(int(match.group(1)), entry):
                continue
            if entry.is_dir():
                if (entry / SEAL).exists():
                    _move_in(entry)
                shutil.rmtree(entry, ignore_errors=True)
            else:
                entry.unlink(missing_ok=True)
        except OSError:
            continue            # gone meanwhile, or not ours to remove: leave it
