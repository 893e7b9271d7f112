"""
The design method
=================

The design method: a gait's efficiency and its exact sensitivities, then the fastest 1:1
gait whose actuator never pushes harder than 56 N, with what binds and what one more newton
of force would buy; last, a passive spring-damper wobbling mass's gait for comparison.

::

    python examples/design.py
"""
from crw_sym import Params, design, find_gait, gait_efficiency, gait_sensitivity

gait = find_gait(Params(f_c=2.5))                       # Table 1's 1:1 gait
e = gait_efficiency(gait)
print(f"speed {e.speed:.4f} m/s, cost of transport {e.cost_of_transport:.4f}, "
      f"peak |u| {e.u_peak:.2f} N, lambda2_min {e.lambda2_min:.2f} N")
s = gait_sensitivity(gait, ("f_c", "A_m"))
print("d(peak |u|)/dp [N per unit of p]:", s.gradient("u_peak"))

best = design.optimize("speed", {"f_c": (2.0, 3.2)}, constraints={"u_max": 56.0}, grid=4)
print(f"fastest under 56 N: {best.value:.4f} m/s at f_c = {best.x['f_c']:.4f} Hz; binds: "
      + ", ".join(f"{n} ({best.multipliers[n]:.3g} {best.multiplier_units[n]})"
                  for n in best.active))

spring = find_gait(Params(drive="spring", k=300.0, c=3.0))   # autonomous: free period
print(f"spring-damper (k = 300 N/m, c = 3 N s/m): period {spring.period:.4f} s, speed "
      f"{spring.speed:.4f} m/s, cost of transport "
      f"{gait_efficiency(spring).cost_of_transport:.4f}")
