"""crw-sym: the combined rimless wheel with an active wobbling mass.

The equations are derived in derive/ and emitted as C into generated/; the
compiled hybrid stepper (crw_sym._kernel) integrates whole runs of them.
"""
from .params import Params
from .simulate import Run, simulate, simulate_many

__version__ = "0.1.0"
__all__ = ["Params", "Run", "simulate", "simulate_many"]
