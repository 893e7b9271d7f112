"""The machine-readable record of every derived expression.

``generated/expressions.json`` maps a name (``"theta1_dd"``, ``"R"``, ...) to
the equation of the paper it answers and the expression in ``sympy.srepr``
form, which keeps every symbol's assumptions, so that an expression read back
is the very object the derivation built.  Tests and the report read this file;
nobody re-types a derived expression.
"""
import hashlib
import json
from pathlib import Path

import sympy as sp

PATH = Path(__file__).resolve().parent.parent / "generated" / "expressions.json"
#: Level ground's record (derive/level_ground.py), apart from the kernel's code version.
LEVEL_PATH = PATH.parent / "level_ground.json"
#: What generated/ was emitted from: the sha256 of every derive/ source and of every file
#: `python -m derive` writes beside it, and sympy's version (provenance()).
PROVENANCE_PATH = PATH.parent / "provenance.json"
#: The files `python -m derive` writes (derive/__main__.py), provenance.json aside.
EMITTED = ("expressions.json", "crw_model.h", "crw_model.c", "crw_sensitivity.h",
           "crw_sensitivity.c", "level_ground.json", "DERIVATION.md")


def dumps(entries):
    """Serialise ``{name: (equation, expr)}`` deterministically (sorted keys)."""
    body = {name: {"equation": eq, "srepr": sp.srepr(expr)}
            for name, (eq, expr) in sorted(entries.items())}
    return json.dumps(body, indent=1, sort_keys=True) + "\n"


def load(path=PATH):
    """Read the record back: ``{name: (equation, sympy expression or Matrix)}``."""
    raw = json.loads(Path(path).read_text())
    ns = {name: getattr(sp, name) for name in dir(sp) if not name.startswith("_")}
    ns["ExprCondPair"] = sp.functions.elementary.piecewise.ExprCondPair   # Piecewise's parts
    return {name: (item["equation"], eval(item["srepr"], ns))  # noqa: S307 (own file)
            for name, item in raw.items()}


def _sha256(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def provenance(outdir):
    """The provenance record of the files EMITTED in ``outdir``: the sha256 of each derive/
    source (every byte: a comment counts too), of each emitted file, and sympy's version,
    as JSON. `python -m derive` writes it last; a fast test compares it with generated/ and
    derive/ as they are, the slow test regenerates everything byte for byte."""
    sources = sorted(Path(__file__).resolve().parent.glob("*.py"))
    body = {"sympy": sp.__version__,
            "derive": {f"derive/{s.name}": _sha256(s) for s in sources},
            "generated": {name: _sha256(Path(outdir) / name) for name in EMITTED}}
    return json.dumps(body, indent=1, sort_keys=True) + "\n"
