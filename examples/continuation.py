"""
A gait followed in f_c
======================

The 1:1 gait of m_c = 0.1 kg followed in f_c by pseudo-arclength continuation: the
window of Fig 7 (a) is bounded by two folds (saddle-node bifurcations).

::

    python examples/continuation.py
"""
from crw_sym import Params, find_gait
from crw_sym.gait.continuation import continue_gait

gait = find_gait(Params(f_c=1.6, m_c=0.1))
branch = continue_gait(gait, "f_c", stop=2.2, max_points=120)
print(f"{len(branch.points)} points from f_c = {branch.points[0].value:.4f} Hz")
for point in branch.points:
    if point.kind != "regular":
        print(f"  {point.kind} at f_c = {point.value:.6f} Hz")
