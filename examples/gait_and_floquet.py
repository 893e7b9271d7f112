"""
A gait and its Floquet multipliers
==================================

The 1:2 gait of Fig 8 (m_c = 0.1 kg, f_c = 3.5 Hz) as a fixed point of the return map,
by Newton's method, and its Floquet multipliers: stable when all lie inside the unit circle.

::

    python examples/gait_and_floquet.py
"""
import numpy as np

from crw_sym import Params, find_gait

gait = find_gait(Params(f_c=3.5, m_c=0.1), n=1, m=2)
print("z = (L_c, theta1_d, L_c_d, t) just after an impact:", gait.z)
print("Floquet multipliers:", gait.multipliers)
print("stable:", bool(np.all(np.abs(gait.multipliers) < 1)))
