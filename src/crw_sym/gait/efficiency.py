"""The efficiency of a gait over its period: core.efficiency's Efficiency of its n steps,
run from its z on the path it was found on."""
from ..core.efficiency import Efficiency, steps_efficiency
from ..core.simulate import simulate
from ..util import checks
from .orbits import Gait


def gait_efficiency(gait: Gait) -> Efficiency:
    """The Efficiency of a gait (orbits.Gait) over its period: its n steps run from its z
    on the path it was found on, at rtol = atol = 1e-12.

    Parameters
    ----------
    gait : orbits.Gait
        A gait of find_gait().

    Returns
    -------
    Efficiency
        Over its n steps; ``period`` is their duration (Gait.period to the tolerance).

    Raises
    ------
    ValueError
        If the gait's n steps are not all made within 1.5 periods.
    """
    checks.instance("gait", gait, Gait, "a crw_sym.Gait (find_gait's)")
    x0, t0 = gait.params.state_after_impact(gait.z)
    run = simulate(gait.params, t0 + 1.5 * gait.period, x0=x0, t0=t0, rtol=1e-12, atol=1e-12,
                   max_steps=gait.n, exact_tracking=gait.exact_tracking, efficiency=True)
    if len(run.steps) != gait.n:
        raise ValueError(f"the gait's {gait.n} steps from z = {gait.z} were not made: "
                         f"{run.status} after {len(run.steps)}")
    return steps_efficiency(run)
