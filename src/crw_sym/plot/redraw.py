"""Redraw only what changed: each figure's inputs (the data it reads, its title and
formats, the drawing code and the code version) hashed into a small sidecar
``.STEM.drawn`` beside it; a figure whose files exist and whose hash is unchanged is
not drawn again."""
import functools
import hashlib
from importlib.metadata import version
from pathlib import Path

from ..util.files import atomic_output
from ..util.fingerprint import code_digest

#: The modules whose source decides what a figure looks like, by their import names.
DRAWING_MODULES = ("crw_sym.plot.paper", "crw_sym.plot.gaits", "crw_sym.plot.drawing",
                   "crw_sym.plot.schematic")


@functools.cache
def _code():
    """The drawing code's digest: once a process, its source does not change under it."""
    from ..io.store import STORE_VERSION
    return code_digest(DRAWING_MODULES, STORE_VERSION, "matplotlib", version("matplotlib"))


def digest(*inputs):
    """A hash of ``inputs`` (their repr) and of the drawing code."""
    return hashlib.sha256((_code() + repr(inputs)).encode()).hexdigest()[:32]


def _sidecar(path):
    path = Path(path)
    return path.with_name(f".{path.stem}.drawn")


def fresh(path, key, pdf):
    """True when ``path`` (and its PDF, with ``pdf``) exists and was drawn from ``key``."""
    path = Path(path)
    files = (path, path.with_suffix(".pdf")) if pdf else (path,)
    side = _sidecar(path)
    return all(f.is_file() for f in files) and side.is_file() and side.read_text() == key


def mark(path, key):
    """Record that ``path`` was drawn from ``key``."""
    with atomic_output(_sidecar(path), name="sidecar") as tmp:
        tmp.write_text(key)
