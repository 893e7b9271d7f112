"""Argument checks shared by every entry point: one message shape for every refusal.

Each check raises ValueError (TypeError for a value of the wrong kind) naming the
argument, its value and what is allowed, e.g. ``A_m = 1000000.0: must lie in
[0, 1] m``. Requests whose size is known before anything is allocated (grids,
records, dense output, the seconds walked before anything is recorded) are refused
above a limit that the message states with the way to lift it.
"""
import itertools
import math
import numbers
import os
from collections.abc import Iterable, Sized

import numpy as np

#: The least tolerance a double can honour: about 45 machine epsilons. Below it an
#: error estimate is rounding noise, and an adaptive step shrinks without end.
MIN_TOL = 1e-14

#: Limits on what one request may allocate or walk, and the environment variables that
#: lift them: the bytes of one allocation, the points of one grid (or impacts of one
#: gait, items of one list), the seconds a run walks with nothing to show for them (a
#: transient before the first record, which only a limit of time can end).
LIMITS = {"bytes": ("CRW_MAX_BYTES", 2**31), "points": ("CRW_MAX_POINTS", 10**6),
          "seconds": ("CRW_MAX_SECONDS", 10**5)}


def limit(kind):
    """The limit on ``kind`` ("bytes", "points" or "seconds": LIMITS), from its
    environment variable where that is set to a whole number >= 1."""
    variable, default = LIMITS[kind]
    text = os.environ.get(variable)
    if text is None:
        return default
    try:
        value = float(text)                    # "1e6" too
    except ValueError:
        value = math.nan
    if not (value >= 1 and value.is_integer()):
        raise ValueError(f"{variable} = {text!r}: must be an integer in [1, inf)")
    return int(value)


def within_limit(name, size, kind, what):
    """Refuse a request of ``size`` (bytes or points) above ``limit(kind)``."""
    variable, _ = LIMITS[kind]
    if size > limit(kind):
        raise ValueError(f"{name}: {what} would need {size:.4g} {kind}, above the limit of "
                         f"{limit(kind):.4g} {kind} (set {variable} to lift it)")


def collected(name, values, what="items"):
    """``values`` (any iterable) as a list, its size held to limit("points") before it is
    read: a sized one by its length, one without (a generator) by reading no further
    than one item past the limit."""
    if (isinstance(values, (str, bytes)) or not isinstance(values, Iterable)
            or np.ndim(values) == 0 and isinstance(values, np.ndarray)):
        raise TypeError(f"{name} = {values!r}: must be an iterable of {what}")
    if isinstance(values, Sized):
        within_limit(name, len(values), "points", f"{len(values)} {what}")
        return list(values)
    most = limit("points")
    taken = list(itertools.islice(values, most + 1))
    if len(taken) > most:
        raise ValueError(f"{name}: more than {most:.4g} {what}, above the limit of "
                         f"{most:.4g} points (set {LIMITS['points'][0]} to lift it)")
    return taken


def sizes(name, value, count, low=1, what="the grid"):
    """``value`` as ``count`` integer sizes >= ``low`` (``name[k]`` naming each), their
    product held to limit("points")."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise TypeError(f"{name} = {value!r}: must be {count} sizes")
    taken = list(itertools.islice(value, count + 1))
    if len(taken) != count:
        raise ValueError(f"{name} = {value!r}: must be {count} sizes")
    checked = [integer(f"{name}[{k}]", v, low) for k, v in enumerate(taken)]
    within_limit(f"{name} = {tuple(checked)!r}", math.prod(checked), "points", what)
    return checked


def _range_text(low, high, low_open=False, high_open=False, unit=""):
    left = "(" if low_open or low == -math.inf else "["
    right = ")" if high_open else "]"
    return f"{left}{low:g}, {high:g}{right}" + (f" {unit}" if unit else "")


def real(name, value, low=-math.inf, high=math.inf, *, unit="", low_open=False,
         high_open=False, finite=True):
    """``value`` as a float: a real number (a numpy scalar is one, a bool is not), finite
    (or, with ``finite`` False, possibly infinite: inf as "no limit"), within [low, high]
    (an end excluded where ``low_open`` / ``high_open``)."""
    if type(value) is not float and (isinstance(value, bool)      # float: the common case
                                     or not isinstance(value, numbers.Real)):
        raise TypeError(f"{name} = {value!r}: must be a real number")
    v = float(value)
    if math.isnan(v) or (finite and math.isinf(v)):
        raise ValueError(f"{name} = {value!r}: must be {'finite' if finite else 'a number'}")
    below = v <= low if low_open else v < low
    above = v >= high if high_open else v > high
    if below or above:
        span = _range_text(low, high, low_open, high_open or (finite and high == math.inf),
                           unit)
        raise ValueError(f"{name} = {value!r}: must lie in {span}")
    return v


def integer(name, value, low, high=math.inf):
    """``value`` as an int (a numpy integer is one; a bool or a float is not) in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} = {value!r}: must be an integer")
    v = int(value)
    if not low <= v <= high:
        raise ValueError(f"{name} = {value!r}: must be an integer in "
                         f"{_range_text(low, high, high_open=high == math.inf)}")
    return v


def state(name, value, names):
    """``value`` as a state of 4 finite numbers (their ``names``, for the message), a
    float array; anything else (a generator, text, complex numbers, another shape)
    refused naming it."""
    array = None
    if not (isinstance(value, np.ndarray) and value.shape != (4,)):   # 1e9 ints: no copy
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            pass
    if array is None or array.shape != (4,) or not np.all(np.isfinite(array)):
        text = " ".join(repr(value).split())            # a numpy array's repr on one line
        text = text if len(text) <= 80 else text[:76] + " ..."
        raise ValueError(f"{name} = {text}: must be 4 finite numbers ({names})")
    return array


def instance(name, value, kind, what):
    """``value`` where it is a ``kind`` (a class or a tuple of them), else a TypeError
    saying ``what`` it must be: ``params must be a crw_sym.Params, got dict``."""
    if not isinstance(value, kind):
        raise TypeError(f"{name} must be {what}, got {type(value).__name__}")
    return value


def flag(name, value):
    """``value`` as a bool: True or False (numpy's bool too), nothing else."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} = {value!r}: must be True or False")
    return bool(value)


def tolerance(name, value):
    """A relative or absolute tolerance: a real number in [MIN_TOL, 1)."""
    return real(name, value, MIN_TOL, 1.0, high_open=True)
