"""Reaching a robust optimum from rest: the fastest 1:1 gait under
58 N kept 5% of each range from the gait's fold is not reached from Eq (27) itself, but
the start-up schedule (Eq 27 at a grid point of the search, then the parameters ramped
along the branch) brings the walker onto it."""
import pytest

from crw_sym import design
from crw_sym.design.startup import STAGES, startup


@pytest.fixture(scope="module")
def robust():
    return design.optimize("speed", {"f_c": (1.5, 6.0), "A_m": (0.005, 0.05)},
                           constraints={"u_max": 58.0, "fold_margin": 0.05, "rho": 0.9},
                           workers=2)


def test_the_robust_optimum_keeps_its_margin_to_the_fold(robust):
    """The fold's margin binds (5% of the ranges) with the force, a KKT point."""
    assert {"fold", "force"} <= set(robust.active)
    assert robust.constraints["fold"] == pytest.approx(0.0, abs=1e-6)
    assert robust.kkt_residual < 1e-6


def test_the_start_up_schedule_brings_the_walker_onto_the_optimal_gait(robust):
    """Each stage walks; the last impact of the last stage lies within 1e-6 of the gait's
    impact state (relative, the phase modulo the forcing period)."""
    schedule = startup(robust)
    assert len(schedule.params) == STAGES + 1
    assert schedule.params[-1] == robust.params
    runs = schedule.simulate()
    assert len(runs) == len(schedule.params)
    assert all(run.status == "walking" for run in runs)
    assert schedule.settled(runs) < 1e-6
