"""The machine-readable record of every derived expression.

``generated/expressions.json`` maps a name (``"theta1_dd"``, ``"R"``, ...) to
the equation of the paper it answers and the expression in ``sympy.srepr``
form, which keeps every symbol's assumptions, so that an expression read back
is the very object the derivation built.  Tests and the report read this file;
nobody re-types a derived expression.
"""
import json
from pathlib import Path

import sympy as sp

PATH = Path(__file__).resolve().parent.parent / "generated" / "expressions.json"
#: Level ground's record (derive/level_ground.py), apart from the kernel's code version.
LEVEL_PATH = PATH.parent / "level_ground.json"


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
