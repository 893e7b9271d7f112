"""
A basin of attraction
=====================

A small basin of attraction at f_c = 1.9 Hz (Table 1): where runs from a grid of
theta1_d(0) and forcing phases end, walking 1:1 or falling backward.

::

    python examples/basin.py
"""
import numpy as np

from crw_sym import Params
from crw_sym.gait.basins import basin

b = basin(Params(f_c=1.9), np.linspace(2.0, 6.0, 8), np.linspace(0, 2 * np.pi, 8,
                                                                  endpoint=False),
          t_transient=30.0, n_steps=10, progress=False)
print({kind: round(share, 3) for kind, share in b.fractions().items()})
