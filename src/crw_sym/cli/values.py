"""The values of the options as typed: NAME=VALUE, NAME=LOW:HIGH, N:M, counts. Each
converter gives argparse the value or a one-line refusal (a usage error, status 2) that
names what was typed and, for a misspelled name, the closest one."""
import argparse
import difflib
from dataclasses import fields

from ..core.params import RANGES, Params

PARAM_NAMES = tuple(f.name for f in fields(Params))


def known(text, name, names):
    """Refuse a NAME that is none of ``names``, offering the closest one."""
    if name not in names:
        close = difflib.get_close_matches(name, names, n=1)
        hint = f"did you mean {close[0]}?" if close else "--help lists them"
        raise argparse.ArgumentTypeError(f"{text!r}: no parameter {name!r}; {hint}")


def assignment(text):
    """NAME=VALUE of --set: a parameter of Params and its value (drive: a name; legs: an
    integer; any other: a number)."""
    name, sep, value = text.partition("=")
    if not sep:
        raise argparse.ArgumentTypeError(f"{text!r}: expected NAME=VALUE")
    known(text, name, PARAM_NAMES)
    if name == "drive":
        return name, value
    try:
        return name, int(value) if name == "legs" else float(value)
    except ValueError:
        what = "an integer (a count of legs)" if name == "legs" else "a number"
        raise argparse.ArgumentTypeError(f"{text!r}: {name} must be {what}, not {value!r}") \
            from None


def _integer(text, low, high, what):
    """``text`` as an integer in [low, high], or the refusal saying ``what`` it must be
    (a word such as 'nan' or '2.5' too, which argparse would name by the converter)."""
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or not low <= value <= high:
        raise argparse.ArgumentTypeError(f"{text!r}: must be {what}")
    return value


def positive_int(text):
    """A count, an integer >= 1."""
    return _integer(text, 1, float("inf"), "an integer >= 1")


def question(text):
    """The number of a design question, 1 to 5."""
    return _integer(text, 1, 5, "a design question, 1 to 5")


def interval(text):
    """NAME=LOW:HIGH of --vary, NAME a parameter with a range (Params.RANGES)."""
    name, sep, span = text.partition("=")
    low, colon, high = span.partition(":")
    if not sep or not colon:
        raise argparse.ArgumentTypeError(f"{text!r}: expected NAME=LOW:HIGH")
    known(text, name, tuple(RANGES))
    try:
        return name, (float(low), float(high))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {span!r} is not LOW:HIGH") from None


def gait_spec(text):
    """N:M (the tracking drive's n:m gait) or N (an autonomous n-step gait)."""
    try:
        spec = tuple(int(v) for v in text.split(":"))
    except ValueError:
        spec = ()
    if len(spec) not in (1, 2) or min(spec) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected N:M or N, integers >= 1")
    return spec if len(spec) == 2 else spec[0]
