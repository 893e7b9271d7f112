"""The first derivative by differences of a function whose argument has a range: the
central difference where both sides lie inside it, the one-sided one where one side
leaves it (a branch or a gait at a range's end: k = 0 of the tracking drive, say)."""
from collections.abc import Callable
from typing import Any


def derivative(f: Callable[[float], Any], h: float, inside: Callable[[float], bool],
               f0: Any, name: str, value: float) -> Any:
    """df/dt at t = 0: (f(h) - f(-h)) / 2h where ``inside`` admits both t = +h and
    t = -h, else +-(f(+-h) - ``f0``) / h on the side it admits, ``f0`` being f(0).

    Raises
    ------
    ValueError
        Naming the parameter ``name`` at ``value`` when neither side is inside."""
    sides = [sign for sign in (1.0, -1.0) if inside(sign * h)]
    if len(sides) == 2:
        return (f(h) - f(-h)) / (2 * h)
    if not sides:
        raise ValueError(f"{name} = {value!r}: no step of {h:g} either side of it lies "
                         "in its range, so it has no difference quotient")
    sign = sides[0]
    return sign * (f(sign * h) - f0) / h
