"""crw-sym: the combined rimless wheel with an active wobbling mass.

The reference implementation of the paper "Indirectly-controlled limit cycle walking of
combined rimless wheel based on entrainment to active wobbling motion". The equations are
derived in derive/ and emitted as C into generated/; the compiled hybrid stepper integrates
whole runs of them, reached through crw_sym.core.kernel. simulate() makes one run;
find_gait() finds a periodic gait as a fixed point of the return map; continue_gait()
follows it in a parameter; gait_efficiency() and gait_sensitivity() give its efficiency and
exact gradients; optimize() and pareto() design the wobbling mass; read_sweep() reads a
sweep's store as a table. The subpackages are the layers: util, core, io, gait, sweep and
design, plot, report, cli (docs/architecture.md). To cite the software and the paper: CITATION.cff.
"""
from .core.params import Params
from .core.simulate import Run, simulate, simulate_many
from .design import optimize, pareto
from .gait.continuation import continue_gait
from .gait.efficiency import gait_efficiency
from .gait.orbits import Gait, GaitError, find_gait, return_map
from .gait.sensitivity import gait_sensitivity
from .io.tables import read_sweep
from .util.version import VERSION as __version__  # noqa: F401 (the package version)

__all__ = ["Gait", "GaitError", "Params", "Run", "continue_gait", "find_gait",
           "gait_efficiency", "gait_sensitivity", "optimize", "pareto", "read_sweep",
           "return_map", "simulate", "simulate_many"]
