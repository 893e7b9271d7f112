"""Output files that are never half-written and never written over an input or a store.

Every file the package writes (CSV, JSON, figures, arrays) goes through
``atomic_output``: it is written under a temporary name in the destination's
folder and renamed into place, so a reader sees the old file or the new one,
never part of one. ``check_output`` refuses, before anything is computed, an
output path that is one of the command's inputs or that holds an SQLite store.
"""
import contextlib
import os
import tempfile
from pathlib import Path

SQLITE_MAGIC = b"SQLite format 3\x00"
_UMASK = os.umask(0o022)                # read once: os.umask can only be read by setting it
os.umask(_UMASK)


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


def check_output(path, inputs=(), *, name="output"):
    """Refuse ``path`` if writing it could destroy data.

    Parameters
    ----------
    path : path-like
        The file about to be written.
    inputs : iterable of path-like
        The files the command reads.
    name : str
        The option that gave ``path``, for the message.

    Raises
    ------
    OutputError
        ``path`` is one of ``inputs``, is an SQLite store, is a folder, or its folder
        does not exist.
    """
    path = Path(path)
    for source in inputs:
        if _same_file(path, source):
            raise OutputError(f"{name} = {str(path)!r} is the input {str(source)!r}: "
                              "refusing to write over it")
    if path.is_dir():
        raise OutputError(f"{name} = {str(path)!r} is a folder, not a file")
    if is_sqlite(path):
        raise OutputError(f"{name} = {str(path)!r} holds an SQLite store: refusing to "
                          "write over it")
    if not path.parent.is_dir():
        raise OutputError(f"{name} = {str(path)!r}: its folder {str(path.parent)!r} "
                          "does not exist")


@contextlib.contextmanager
def atomic_output(path, inputs=(), *, name="output"):
    """Yield a temporary path beside ``path`` (same suffix, so writers that go by the
    suffix pick the right format); on success it is renamed onto ``path``, on any
    error removed. ``check_output`` is applied first."""
    path = Path(path)
    check_output(path, inputs, name=name)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}",
                               dir=path.parent)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_UMASK)     # as open() would have made it
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
