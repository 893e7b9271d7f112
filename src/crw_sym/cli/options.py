"""The ranges of the command line's numeric options, checked before any work or output,
and the options that do not go together.

argparse reads each option as a number; ``check`` then holds every option a command has
against its range here, naming the option as it is typed, its value and the range
(``--transient = -1.0: must lie in [0, inf) s``), so that a refusal comes before a
progress bar, a thread or a file. A refusal is a ValueError (exit status 1). The sizes
of the grids the options ask for are held against checks.limit("points"), a transient
against checks.limit("seconds").
"""
import math

from ..core.simulate import unrecorded_walk
from ..design.problem import unit
from ..util import checks, files

#: Seconds `crw simulate` runs by default: procedure A's transient and about 20 steps,
#: enough for a gait to settle (at f_c = 3.5 Hz, m_c = 0.1 kg, 20 s are still unlocked).
T_END = 120.0

#: Real options (argparse dest): (low, high, unit, low end excluded). Any real option
#: not named here must be finite. A limit of the design's constraints has the unit of
#: the quantity it bounds (design.problem.unit).
REAL = {
    "transient": (0.0, math.inf, "s", False),
    "t_end": (0.0, math.inf, "s", True),
    "step": (0.0, math.inf, "", True),
    "connect_timeout": (0.0, math.inf, "s", True),
    **{limit: (0.0, math.inf, unit(limit), low_open)
       for limit, low_open in (("rho", True), ("u_max", True), ("rail", True),
                               ("speed_min", False), ("cost_max", True))},
    "shown": (0.0, math.inf, "s", True),
    "speed": (0.0, math.inf, "", True),
}

#: Options given as LO HI (argparse dest): (low, high, unit, low end excluded); HI must
#: exceed LO. --f-c-range spans f_c, in its unit.
RANGES = {
    "range": (-math.inf, math.inf, "", False),
    "f_c_range": (0.0, 100.0, unit("f_c"), False),
    "theta1_d": (0.0, math.inf, "rad/s", True),
}

#: Integer options (argparse dest): their least and largest values (a film's frame of
#: 1,200 dpi is already 16k pixels wide; a strip of 60 panels 3 m long).
INTEGERS = {"switch": (0, math.inf), "dpi": (10, 1200), "snapshots": (1, 60),
            "fps": (1, 240)}

#: Real options read as tolerances (checks.tolerance).
TOLERANCES = ("rtol",)

#: Options whose value is a count of points (or the sizes of a grid, multiplied), of
#: impacts or of forcing periods (a gait's).
POINTS = {"grid": "the grid", "max_points": "the branch", "n": "impacts",
          "m": "forcing periods"}

#: Real options that are seconds walked before the first record (simulate.unrecorded_walk).
SECONDS = ("transient",)


def option(dest: str) -> str:
    """The option as typed on the command line (``t_end`` -> ``--t-end``)."""
    return "--" + dest.replace("_", "-")


def _real(dest, value):
    low, high, unit, low_open = REAL.get(dest, (-math.inf, math.inf, "", False))
    return checks.real(option(dest), value, low, high, unit=unit, low_open=low_open)


def _pair(dest, values):
    low, high, unit, low_open = RANGES[dest]
    lo, hi = (checks.real(option(dest), v, low, high, unit=unit, low_open=low_open)
              for v in values)
    if not hi > lo:
        raise ValueError(f"{option(dest)} = {lo!r} {hi!r}: HI must be > LO")


def check(args) -> None:
    """Refuse any option of the parsed ``args`` outside its range.

    Raises
    ------
    ValueError
        Naming the option, its value and its range; or an --out that is a file, or a
        folder that cannot be written (files.OutputError).
    """
    for dest, value in vars(args).items():
        if value is None or isinstance(value, bool):
            continue
        if dest == "out":
            _out(args.command, value)
        elif dest in RANGES:
            _pair(dest, value)
        elif dest in TOLERANCES:
            checks.tolerance(option(dest), value)
        elif dest in INTEGERS:
            checks.integer(option(dest), value, *INTEGERS[dest])
        elif dest in POINTS:
            sizes = value if isinstance(value, list) else [value]
            checks.within_limit(f"{option(dest)} = {' '.join(map(str, sizes))}",
                                math.prod(sizes), "points", POINTS[dest])
        elif isinstance(value, float):
            _real(dest, value)
            if dest in SECONDS:
                unrecorded_walk(f"{option(dest)} = {value!r}", value)


def _out(command, folder) -> None:
    """--out: a folder, not a file; one the command can write into, or make (`crw
    report` only reads it: its stores are its input)."""
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"--out = {str(folder)!r}: is a file, not a folder")
    if command == "report":
        return
    if folder.exists():
        files.check_writable(folder, "--out")
    else:
        files.check_makeable(folder, "--out")


def combination(args) -> str | None:
    """The usage error of options that do not go together, or None: --start, --stop and
    --step of `crw sweep` grid one procedure's varied parameter."""
    if (args.command == "sweep" and len(args.procedures) != 1
            and any(v is not None for v in (args.start, args.stop, args.step))):
        return ("--start/--stop/--step need exactly one procedure "
                f"(got --procedures {' '.join(args.procedures)})")
    return None
