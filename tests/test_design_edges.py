"""The gait's existence as a constraint of the design method: the fastest 1:1
gait of Table 1's walker over (f_c, A_m) ends on the gait's fold, where a Floquet
multiplier reaches +1; the optimum found there is a KKT point with the fold active, it
lies on the fold that tongues.follow_fold's extended system locates, and its multipliers
are the envelope theorem's (central differences of the optimal value in the limit)."""
import numpy as np
import pytest

from crw_sym import design
from crw_sym.gait.continuation import correct
from crw_sym.gait.orbits import reduce_time
from crw_sym.gait.tongues import _Fold

VARY = {"f_c": (1.5, 6.0), "A_m": (0.005, 0.05)}


@pytest.fixture(scope="module")
def at_58():
    """The fastest gait under peak |u| <= 58 N."""
    return design.optimize("speed", VARY, constraints={"u_max": 58.0}, workers=2)


def again(optimum, **constraints):
    """The same problem under other limits, started from ``optimum`` over its grid."""
    return design.optimize("speed", VARY, constraints=constraints, grid=optimum.grid,
                           starts=1, warm=optimum, workers=2)


def test_the_force_limited_optimum_is_a_kkt_point_on_the_fold(at_58):
    """The fold and the force limit both bind, and together they explain the objective's
    gradient (KKT residual below 1e-6); the fold's distance is below 1e-10 of the ranges.
    The force varies as the square root of that distance, so it meets 58 N only to about
    1e-4 N."""
    assert set(at_58.active) == {"fold", "force"}
    assert at_58.kkt_residual < 1e-6
    assert abs(at_58.constraints["fold"]) < 1e-10
    assert abs(at_58.constraints["force"]) < 1e-3
    assert abs(at_58.gait.multipliers[0] - 1.0) < 1e-3


def test_the_optimum_lies_on_follow_fold_s_fold(at_58):
    """follow_fold's extended system (the gait condition and det(dP/dz - I) = 0, in
    (z, f_c, A_m)), corrected from the optimum with A_m held, puts the fold at the
    optimum's f_c to 1e-8 Hz."""
    params = at_58.params
    system = _Fold(params, "A_m", 1, 1, 1e-12, 1.0)
    u0 = np.r_[reduce_time(params, at_58.gait.z), params.f_c, params.A_m]
    u, _, _ = correct(system.G, u0, np.eye(6)[5], 1e-12)
    assert u[5] == pytest.approx(params.A_m, abs=1e-14)
    assert u[4] == pytest.approx(params.f_c, abs=1e-8)


def test_the_force_multiplier_is_the_envelope_theorem_s(at_58):
    """d(speed)/d(u_max) at 58 N: the force multiplier against the central difference
    of the optimal speed at 57.9 and 58.1 N, to 5% (about 0.021 m/s per N; the fold's
    own multiplier is unbounded, as the force's contour touches the fold)."""
    low, high = again(at_58, u_max=57.9), again(at_58, u_max=58.1)
    envelope = (high.value - low.value) / 0.2
    assert at_58.multipliers["force"] == pytest.approx(envelope, rel=0.05)
    assert at_58.multipliers["fold"] == np.inf


def envelope(objective, vary, name, limit, step, grid=4):
    """The multiplier of the constraint on ``name`` at ``limit`` and the central difference
    of the optimal value over limit +- step (each started from the optimum at ``limit``),
    as the objective improves per unit the limit is relaxed."""
    at = design.optimize(objective, vary, constraints={name: limit}, grid=grid, workers=2)
    low, high = (design.optimize(objective, vary, constraints={name: limit + d},
                                 grid=at.grid, starts=1, warm=at, workers=2)
                 for d in (-step, step))
    sense = 1.0 if objective == "speed" else -1.0
    relaxed = {"fold_margin": -1, "lambda2_margin": -1, "speed_min": -1}.get(name, 1)
    return at, sense * relaxed * (high.value - low.value) / (2 * step)


@pytest.mark.parametrize("objective, vary, name, limit, step, constraint", [
    ("speed", {"f_c": (3.0, 6.0), "A_m": (0.015, 0.026)}, "fold_margin", 1e-4, 1e-4, "fold"),
    ("speed", {"f_c": (3.0, 6.0), "A_m": (0.015, 0.035)}, "lambda2_margin", 0.1, 0.05,
     "lambda2"),
    ("cost_of_transport", {"f_c": (3.0, 6.0), "A_m": (0.015, 0.035)}, "speed_min", 0.5, 0.01,
     "speed"),
    ("speed", {"f_c": (3.0, 6.0), "A_m": (0.015, 0.035)}, "cost_max", 0.1, 0.002, "cost")])
def test_each_multiplier_is_the_envelope_theorem_s(objective, vary, name, limit, step,
                                                    constraint):
    """The multiplier of the fold's margin (with the A_m bound: m/s per share of the
    ranges), of lambda2's margin (on the fold), of the least speed (cost per m/s) and of
    the largest cost (m/s per unit) against the central difference of the optimal value
    in that limit, to 5%; each optimum a KKT point (residual below 1e-6)."""
    at, difference = envelope(objective, vary, name, limit, step)
    assert constraint in at.active
    assert at.kkt_residual < 1e-6
    assert at.multipliers[constraint] == pytest.approx(difference, rel=0.05)


def test_a_looser_limit_that_does_not_bind_keeps_the_optimum_it_loosens():
    """Under 70 N the fastest gait over VARY's upper corner is bound by the fold and
    lambda2 alone; under 80 N, started from it, optimize keeps it (optimizer.kept: the
    search of 70 N not made again, its force 10 N further from its limit), and the
    whole search made again under 80 N finds no faster gait (to 1e-8) at the same point."""
    vary = {"f_c": (3.0, 6.0), "A_m": (0.015, 0.035)}
    at = design.optimize("speed", vary, constraints={"u_max": 70.0}, grid=4, workers=2)
    assert set(at.active) == {"fold", "lambda2"} and not at.at_edge
    kept = design.optimize("speed", vary, constraints={"u_max": 80.0}, grid=at.grid,
                           warm=at, workers=2)
    assert kept.locals is at.locals and kept.problem.constraints.u_max == 80.0
    assert kept.constraints["force"] == pytest.approx(at.constraints["force"] + 10.0)
    searched = design.optimize("speed", vary, constraints={"u_max": 80.0}, grid=at.grid,
                               workers=2)
    assert kept.value >= searched.value * (1 - 1e-8)
    assert [kept.x[n] for n in vary] == pytest.approx([searched.x[n] for n in vary], rel=1e-6)


def test_a_limit_that_binds_is_searched_again_when_loosened(at_58):
    """The force binds at 58 N: under 60 N the search is made again, and goes faster."""
    looser = again(at_58, u_max=60.0)
    assert looser.locals is not at_58.locals and looser.value > at_58.value + 1e-3
