"""Short reprs for result objects: what the object is at a glance, under MAX_REPR
characters, with the full content in its attributes (dataclasses.asdict for all of it).

numpy prints a long array in full; a result that holds a gait, its grid and its history
would print tens of kilobytes at the prompt. brief_repr shows a scalar as it is, an array
by its shape, a float to 6 digits, a short mapping or sequence of scalars in full and a
longer one by its length (and a mapping's first keys), a nested dataclass by its own
short repr, and Params by what differs from Table 1.
"""
import dataclasses
import reprlib

import numpy as np

#: The longest repr brief_repr gives [characters].
MAX_REPR = 1000

_SCALAR = (bool, int, float, complex, str, type(None))


def _params_repr(p) -> str:
    """Params by the fields that differ from their defaults (Table 1)."""
    changed = [f"{f.name}={_value_repr(getattr(p, f.name))}" for f in dataclasses.fields(p)
               if getattr(p, f.name) != f.default]
    return f"Params({', '.join(changed)})"


def _value_repr(value) -> str:
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return format(value, ".6g")
    if type(value).__name__ == "Params" and dataclasses.is_dataclass(value):
        return _params_repr(value)
    if isinstance(value, _SCALAR):
        return reprlib.repr(value)
    if isinstance(value, np.ndarray):
        return f"<array {value.shape} {value.dtype}>"
    if isinstance(value, dict):
        if len(value) <= 4 and all(isinstance(v, _SCALAR) for v in value.values()):
            return "{" + ", ".join(f"{k!r}: {_value_repr(v)}" for k, v in value.items()) + "}"
        keys = ", ".join(reprlib.repr(k) for k in list(value)[:4])
        return "{" + keys + (", ..." if len(value) > 4 else "") + f"}} ({len(value)} keys)"
    if isinstance(value, (list, tuple)):
        if len(value) <= 4 and all(isinstance(v, _SCALAR) for v in value):
            inner = ", ".join(_value_repr(v) for v in value)
            return f"({inner},)" if len(value) == 1 else f"({inner})"
        return f"<{type(value).__name__} of {len(value)}>"
    if dataclasses.is_dataclass(value):
        return brief_repr(value, limit=160)
    return reprlib.repr(value)


def brief_repr(obj, limit: int = MAX_REPR) -> str:
    """A dataclass instance's repr, at most ``limit`` characters: every field by
    _value_repr, fields left off at the end once the limit is reached.

    Parameters
    ----------
    obj : dataclass instance
    limit : int, optional
        The longest repr [characters]; default MAX_REPR.
    """
    name = type(obj).__name__
    parts = [f"{f.name}={_value_repr(getattr(obj, f.name))}"
             for f in dataclasses.fields(obj) if f.repr]
    text = f"{name}({', '.join(parts)})"
    while len(text) > limit and parts:
        parts.pop()
        text = f"{name}({', '.join(parts)}, ...)"
    return text[:limit]


class BriefRepr:
    """A mixin giving a dataclass brief_repr as its repr (declare the dataclass with
    ``repr=False`` so that the generated one does not replace it)."""

    def __repr__(self) -> str:
        return brief_repr(self)
