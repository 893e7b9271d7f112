"""The paper's procedures A1-A5 (Section 4.2) and B1-B5 (Section 4.3) as grids of runs.

Each run starts from Eq (27), walks t_transient = 100 s, then records
n_steps = 20 steps. A sweeps f_c over [0, 5] Hz by 0.05 at phi = 0.07 rad; B
sweeps phi over [0.06, 0.18] rad by 0.001 at f_c = 3.5 Hz; both for every
wobbling mass in ``masses``.
"""
import math
from dataclasses import dataclass, field, replace
from typing import Any

from ..core.params import PROTOTYPE, Params
from ..core.simulate import step_records, unrecorded_walk
from ..util import checks

#: The four wobbling masses of Figs 6, 7, 9-11, panels (a)-(d) [kg]; see README.
M_C = (0.1, 0.5, 1.0, 2.0)

#: Decimals a grid value is rounded to.
DECIMALS = 12

#: Params fields a procedure may sweep.
SWEEPABLE = ("f_c", "phi", "A_m", "m_c", "K_P", "K_D", "L")


class ProcedureError(ValueError):
    """A procedure or grid that cannot be run."""


@dataclass(frozen=True)
class Procedure:
    """One procedure: ``varied`` runs from ``start`` to ``stop`` (inclusive) by
    ``step`` with ``fixed`` parameters, each run recording ``n_steps`` steps
    after ``t_transient`` seconds."""

    name: str
    varied: str
    start: float
    stop: float
    step: float
    fixed: dict = field(default_factory=dict)
    t_transient: float = 100.0
    n_steps: int = 20

    def __post_init__(self):
        if self.varied not in SWEEPABLE:
            raise ProcedureError(f"varied = {self.varied!r}: must be one of {SWEEPABLE}")
        try:
            for name, low, low_open in (("start", -math.inf, False), ("stop", -math.inf, False),
                                        ("step", 0.0, True), ("t_transient", 0.0, False)):
                checks.real(name, getattr(self, name), low, low_open=low_open)
            checks.integer("n_steps", self.n_steps, 1)
        except (TypeError, ValueError) as e:
            raise ProcedureError(str(e)) from None
        if self.step < 10.0 ** -DECIMALS:
            raise ProcedureError(f"step = {self.step!r}: must be >= 1e-{DECIMALS} (grid "
                                 f"values are rounded to {DECIMALS} decimals)")
        if not self.stop >= self.start:
            raise ProcedureError(f"stop = {self.stop!r}: must be >= start = {self.start!r}")

    def within_limits(self) -> "Procedure":
        """This procedure, its grid held to checks.limit("points"), its transient to
        checks.limit("seconds") and its records to checks.limit("bytes") (the limits of
        the environment now, not at import: PROCEDURES are made then); each run would
        refuse them, so this comes before the first.

        Raises
        ------
        ProcedureError
            Naming the field, its value and the limit.
        """
        try:
            checks.within_limit(f"step = {self.step!r}",       # inf from -1e308 to 1e308
                                (self.stop - self.start) / self.step + 1, "points",
                                f"procedure {self.name}'s grid of {self.varied} from "
                                f"{self.start:g} to {self.stop:g}")
            unrecorded_walk(f"t_transient = {self.t_transient!r}", self.t_transient)
            step_records("n_steps", self.n_steps)
        except ValueError as e:
            raise ProcedureError(str(e)) from None
        return self

    def size(self) -> int:
        """The number of values of the grid of the varied parameter (checked against
        checks.limit("points") before a grid is built)."""
        return math.floor((self.stop - self.start) / self.step + 1e-9) + 1

    def values(self) -> list[float]:
        """The grid of the varied parameter. Each value is rounded to DECIMALS decimals,
        so that a finer or wider grid reproduces the coarse grid's values exactly."""
        return list(dict.fromkeys(round(self.start + i * self.step, DECIMALS)
                                  for i in range(self.size())))

    def points(self, masses=M_C, base: Params | None = None) -> list[Params]:
        """Params of every run, mass by mass (each mass once), in grid order (A2/B2 start
        each from Eq 27).

        Raises
        ------
        ProcedureError
            No mass, or a grid value the parameters refuse.
        """
        base = Params() if base is None else base
        if not masses:
            raise ProcedureError("masses: must name at least one wobbling mass m_c")
        try:
            return [replace(base, **{**self.fixed, "m_c": m_c, self.varied: v})
                    for m_c in distinct(masses) for v in self.values()]
        except ValueError as e:
            raise ProcedureError(f"procedure {self.name}: {e}") from None

    def identity(self, base=None):
        """What every run of this procedure shares, whatever the grid and the masses:
        two sweeps may share a store only if these agree."""
        base = Params() if base is None else base
        shared = {name: value for name, value in replace(base, **self.fixed).record().items()
                  if name not in ("m_c", self.varied)}
        return {"procedure": self.name, "varied": self.varied, "t_transient": self.t_transient,
                "n_steps": self.n_steps, "params": shared}


#: The paper's procedures, and P: the prototype of Section 5.2 (Table 2 on the
#: 3.9 deg treadmill, f_c from 0 to 3 Hz), the simulated counterpart of Fig 13.
PROCEDURES = {
    "A": Procedure("A", "f_c", 0.0, 5.0, 0.05, {"phi": 0.07}),
    "B": Procedure("B", "phi", 0.06, 0.18, 0.001, {"f_c": 3.5}),
    "P": Procedure("P", "f_c", 0.0, 3.0, 0.05, {"phi": PROTOTYPE.phi}),
}

#: Each procedure's default base parameters and wobbling masses.
DEFAULT_BASE = {"A": Params(), "B": Params(), "P": PROTOTYPE}
DEFAULT_MASSES = {"A": M_C, "B": M_C, "P": (PROTOTYPE.m_c,)}


def distinct(masses) -> tuple[float, ...]:
    """The wobbling masses [kg] as floats, each once, in their order."""
    return tuple(dict.fromkeys(float(m_c) for m_c in masses))


def procedure(name: str, **overrides) -> Procedure:
    """The procedure ``name`` ("A", "B" or "P") with any field overridden.

    Raises
    ------
    ProcedureError
        An unknown name, a field that cannot be run, or a grid, transient or record above
        its limit (Procedure.within_limits).
    """
    if name not in PROCEDURES:
        raise ProcedureError(f"procedure = {name!r}: must be one of {sorted(PROCEDURES)}")
    return replace(PROCEDURES[name], **overrides).within_limits()


def configure(name: str, settings=(), masses=None, **grid) -> tuple[Procedure, Params, tuple]:
    """A procedure as the command line asks for it.

    Parameters
    ----------
    name : str
        "A", "B" or "P".
    settings : iterable of (str, value)
        Parameter overrides: those the procedure fixes (phi in A, f_c in B) change its
        fixed values, the others its base parameters.
    masses : sequence of float, optional
        Wobbling masses m_c [kg] (default DEFAULT_MASSES[name]).
    **grid
        Procedure fields to override (start, stop, step, t_transient, n_steps); None
        values are ignored.

    Returns
    -------
    (Procedure, Params, tuple of float)
        The procedure, its base parameters and its masses (each once).

    Raises
    ------
    ProcedureError
        An unknown name, a setting of the swept parameter or of m_c, or a bad grid.
    """
    proc = procedure(name)
    fixed: dict[str, Any] = dict(proc.fixed)
    base: dict[str, Any] = {}
    for key, value in settings:
        if key in (proc.varied, "m_c"):
            raise ProcedureError(f"{key} is swept by procedure {name}"
                                 + (" (use --masses)" if key == "m_c" else
                                    " (use --start/--stop/--step)"))
        (fixed if key in fixed else base)[key] = value
    proc = procedure(name, fixed=fixed, **{k: v for k, v in grid.items() if v is not None})
    try:
        base_params = replace(DEFAULT_BASE[name], **base)
    except ValueError as e:
        raise ProcedureError(f"procedure {name}: {e}") from None
    return proc, base_params, distinct(masses or DEFAULT_MASSES[name])
