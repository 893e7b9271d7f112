"""crw-sym: the combined rimless wheel with an active wobbling mass.

The reference implementation of the paper "Indirectly-controlled limit cycle walking of
combined rimless wheel based on entrainment to active wobbling motion". The equations are
derived in derive/ and emitted as C into generated/; the compiled hybrid stepper integrates
whole runs of them, reached through crw_sym.kernel. simulate() makes one run; find_gait()
finds a periodic gait as a fixed point of the return map; read_sweep() reads a sweep's
store as a table. To cite the software and the paper: CITATION.cff.
"""
from importlib.metadata import version

from .orbits import Gait, GaitError, find_gait, return_map
from .params import Params
from .simulate import Run, simulate, simulate_many
from .tables import read_sweep

#: The installed distribution's version, written once, in pyproject.toml.
__version__ = version("crw-sym")
__all__ = ["Gait", "GaitError", "Params", "Run", "find_gait", "read_sweep", "return_map",
           "simulate", "simulate_many"]
