"""A gait of Table 1's walker on level ground (phi = 0) under the Fourier drive.

derive/level_ground.py bounds the energy the wobbling mass can return in a step against the
least impact loss of a step that vaults mid-stance; for Table 1's walker with a 0.06 m rail
and a 65 N actuator the bound does not rule level walking out (design.level.
level_ground_bound), and tests/support/push_off.py walks it with a piecewise push-off on the
printed equations. This module holds a gait of the compiled kernel itself: the Fourier drive
(Params.drive = "fourier": L_d = L_0 + sum_k a_k cos(2 pi k f_c tau) + b_k sin(2 pi k f_c
tau), k = 1..3, tau the time since the last impact, tracked by Eqs 24-25) with the
coefficients of LEVEL_WALKER, found by a search over the coefficients and f_c for the run
that walks the longest from a start on L_d (an evolutionary search, seed 1; the search is
not part of the package), then by Newton on the autonomous return map (find_gait).

The gait is a 2-step one (its two steps alternate, 0.341 s and 0.348 s): the 1-step gait
of the same walker exists beside it but is unstable (a multiplier near -1.11, past a flip
from which the 2-step gait branches).

LEVEL_FASTEST is that gait optimised for speed over the drive's eight numbers (f_c, L_0 and
the six coefficients) under the margins of LEVEL_MARGINS (|multiplier| <= 0.9, lambda2 >=
0.25 N, |u| <= 60 N, |L_c| <= 0.029 m): Nelder-Mead on the speed with those margins as
penalties, each point's gait by Newton from its neighbour's, four restarts, the last of
which gained 0.8% (0.3547, 0.3688, 0.3894, 0.3924 m/s); the multiplier and lambda2 margins
bind at its end. It is a local optimum of a penalised search, not a KKT point: the
optimiser of design.optimize seeds every point from Eq (27), from which this walker does
not reach its gait.

:func:`level_ground_answer` re-solves a gait, checks its machine limits over a period
(lambda2 > 0, |u| <= u_max, the mass within its rail), and reports it with its
multipliers, basin share (design.reach) and the bound's numbers.
"""
from typing import Any

import numpy as np

from ..core import kernel
from ..core.params import Params
from ..core.simulate import simulate
from ..gait.orbits import Gait, find_gait
from .level import level_ground_bound
from .reach import impact_states, reach, settles

#: Table 1's walker on level ground with a 0.06 m rail (|L_c| <= 0.03 m, the stroke Table
#: 1's A_m = 0.03 m drives over) and a 65 N actuator, under the Fourier drive.
LEVEL_WALKER = Params(
    phi=0.0, drive="fourier", L_rail=0.06, u_max=65.0, f_c=1.7764548316483628,
    L_0=-0.009197938422773526, a1=-0.0042339427508248295, a2=0.007019275112408647,
    a3=-0.014894441304054614, b1=0.018679191895725557, b2=0.0005626394828824921,
    b3=-0.014717808980146692)
#: Its 2-step gait: the steps per period, and z = (L_c [m], theta1_d [rad/s], L_c_d [m/s],
#: t [s]) just after an impact, Newton's seed (to 1e-12 already).
LEVEL_STEPS = 2
LEVEL_SEED = (-0.007641424492977034, 3.1316930254718995, -0.5850911586726698, 0.0)

#: A start that reaches LEVEL_WALKER's gait: the impact posture at t = 0 with the mass on
#: L_d and L_d-dot at tau = 0 and theta1_d [rad/s] just after the impact (the search's run).
START_THETA1_D = 4.386737564358368
#: Seconds a start walks before it is compared with the gait.
T_START = 100.0

#: The fastest level-ground gait found from it under LEVEL_MARGINS (see the module's
#: docstring), its walker and seed (2 steps).
LEVEL_FASTEST = Params(
    phi=0.0, drive="fourier", L_rail=0.06, u_max=65.0, f_c=2.0418740572944816,
    L_0=-0.009871396019650166, a1=-0.00673064272149125, a2=0.0072093176694033425,
    a3=-0.01539144179568016, b1=0.015948546945313308, b2=-0.002228785600101676,
    b3=-0.01146990522155373)
FASTEST_SEED = (-0.0040442291207319, 3.372470477452133, -0.6320288266753149, 0.0)
#: The margins of the speed optimisation: the largest |multiplier|, the least lambda2 [N],
#: the peak |u| [N], the largest |L_c| [m].
LEVEL_MARGINS = {"rho": 0.9, "lambda2_min": 0.25, "u_peak": 60.0, "L_c": 0.029}


def level_gait(params: Params = LEVEL_WALKER, seed=LEVEL_SEED, n: int = LEVEL_STEPS,
               tol: float = 1e-12) -> Gait:
    """The level-ground gait of ``params`` (default LEVEL_WALKER's), by find_gait from
    ``seed`` (autonomous: free period)."""
    return find_gait(params, n=n, seed=np.asarray(seed, dtype=float), tol=tol)


def on_L_d(params: Params, theta1_d: float) -> np.ndarray:
    """The state just after an impact at t = 0 with the wobbling mass on the Fourier drive's
    L_d and L_d-dot at tau = 0 and ``theta1_d`` [rad/s]: (theta1, L_c, theta1_d, L_c_d)."""
    out = kernel.ffi.new("double[4]")
    kernel.lib.crw_desired_fourier(0.0, params.kernel_array(), out)
    return np.array([params.theta1_plus, out[0], theta1_d, out[1]])


def start_up(gait: Gait, theta1_d: float = START_THETA1_D) -> dict[str, Any]:
    """Whether a run from on_L_d(theta1_d) settles on ``gait`` within T_START seconds
    (design.reach's test: within SETTLED of one of its impact states)."""
    x0 = on_L_d(gait.params, theta1_d)
    orbit = impact_states(gait, gait.period, fast=False)
    return {"x0": [float(v) for v in x0], "t0": 0.0, "walked [s]": T_START,
            "settles": settles(gait, orbit, None, T_START, x0, 0.0)}


def limits_over_period(gait: Gait) -> dict[str, float]:
    """One period of the gait simulated from its z: the least lambda2 [N], the peak |u|
    [N], the range of L_c [m] and the least theta1_d [rad/s, at the impacts] over its
    steps (the step records' extrema, located by the kernel)."""
    x0, t0 = gait.params.state_after_impact(gait.z)
    run = simulate(gait.params, t0 + gait.period * (1 + 1e-9), x0=x0, t0=t0, rtol=1e-12,
                   atol=1e-12, max_steps=gait.n, efficiency=True)
    s = run.steps
    if len(s) != gait.n:
        raise RuntimeError(f"one period of the gait ended after {len(s)} steps: {run.status}")
    return {"lambda2_min": float(s["lambda2_min"].min()), "u_peak": float(s["u_peak"].max()),
            "L_c_min": float(s["L_c_min"].min()), "L_c_max": float(s["L_c_max"].max()),
            "work": float(s["work"].sum()), "impact_loss": float(s["impact_loss"].sum())}


def level_ground_answer(params: Params = LEVEL_FASTEST, seed=FASTEST_SEED,
                        basin: bool = True, found: bool = True) -> dict[str, Any]:
    """The level-ground answer of question 5: the gait's walker (Params.record(); default
    the fastest, LEVEL_FASTEST), its start (x0, t0, just after an impact), steps, period
    [s], speed [m/s], multipliers (modulus and complex parts), its limits over a period
    (limits_over_period), whether Eq (27) reaches it and its basin share (design.reach;
    with ``basin``), the bound of derive/level_ground.py for the same walker
    (level_ground_bound: not ruled out), the margins it was optimised under, and with
    ``found`` the same answer for the gait first found (LEVEL_WALKER) under "found", with
    a start that reaches it (start_up)."""
    gait = level_gait(params, seed)
    x0, t0 = params.state_after_impact(gait.z)
    limits = limits_over_period(gait)
    bound = level_ground_bound(params)
    out: dict[str, Any] = {
        "drive": params.drive, "params": params.record(),
        "x0": [float(v) for v in x0], "t0": float(t0), "steps": gait.n,
        "period": float(gait.period), "speed": float(gait.speed),
        "multipliers": [[float(m.real), float(m.imag)] for m in gait.multipliers],
        "multiplier_moduli": [float(abs(m)) for m in gait.multipliers],
        "stable": bool(np.max(np.abs(gait.multipliers)) < 1.0),
        **limits,
        "bound": {k: bound[k] for k in ("walks", "vaults", "theta1_d_min", "least_loss",
                                        "returned", "best_margin", "least_stroke", "stroke",
                                        "u_max") if k in bound},
    }
    if basin:
        r = reach(gait, gait.period, autonomous=True)
        out["from_eq27"] = r.from_eq27
        out["basin_fraction"] = r.basin_fraction
    if found:
        out["margins"] = dict(LEVEL_MARGINS)
        out["found"] = level_ground_answer(LEVEL_WALKER, LEVEL_SEED, basin, found=False)
        out["found"]["start_up"] = start_up(level_gait())
    return out
