"""The first derivative by differences of a function whose argument has a range: the
central difference where both sides lie inside it, the one-sided one where one side
leaves it (a branch or a gait at a range's end: k = 0 of the tracking drive, say)."""
from collections.abc import Callable
from typing import Any


def derivative(f: Callable[[float], Any], h: float, inside: Callable[[float], bool],
               f0: Any, name: str, value: float, scale: float = 1.0) -> Any:
    """df/dx at x = ``value``, t = (x - value) / ``scale``: (f(h) - f(-h)) / (2 h scale)
    where ``inside`` admits both t = +h and t = -h, else +-(f(+-h) - ``f0``) / (h scale)
    on the side it admits, ``f0`` being f(0).

    Raises
    ------
    ValueError
        Naming the parameter ``name`` at ``value`` when neither side is inside."""
    sides = [sign for sign in (1.0, -1.0) if inside(sign * h)]
    if len(sides) == 2:
        return (f(h) - f(-h)) / (2 * h * scale)
    if not sides:
        raise ValueError(f"{name} = {value!r}: no step of {h * scale:g} either side of it lies "
                         "in its range, so it has no difference quotient")
    sign = sides[0]
    return sign * (f(sign * h) - f0) / (h * scale)
