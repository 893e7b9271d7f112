"""Gait descriptors of Section 4.1, per recorded step, and the entrainment of a run.

A step runs from one impact to the next. Its period is T, its frequency
f_w = 1/T (the cadence). Mid-stance t_w has two readings (derive/mid_stance.py), each
named by where the body CoM is then: ``vertical``, highest in the vertical (theta1 = 0,
``t_w_vertical``), the reading that reproduces the paper's Figs 7 and 11 and the default
everywhere (PSI_READING: the API, the command line, the figures); and ``floor``, farthest
from the floor (theta1 = phi, ``t_w_floor``), the text's literal wording. Every minimum
t_c of L_c in the step gives a phase difference psi = 2 pi (t_c - t_w) / T under each, in
time order (the paper's circle and cross of Fig 7 in 1:2 entrainment), wrapped to
PSI_WINDOW, [-pi, pi): ``psi_vertical_i`` and ``psi_floor_i``. No psi goes without the
name of its reading.
"""
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .params import Params
    from .simulate import Run

#: Phase differences kept per step and reading (psi_vertical_1 .. psi_vertical_4; 1:1
#: has one, 1:2 two).
N_PSI = 4

#: The two readings of mid-stance (derive/mid_stance.py) and the kernel step record's
#: field of each: vertical, theta1 = 0; floor, theta1 = phi.
MID_STANCE = {"vertical": "t_w_vertical", "floor": "t_w"}

#: Each reading in words, for whatever prints a psi.
MID_STANCE_MEANING = {"vertical": "theta1 = 0, the body CoM highest",
                      "floor": "theta1 = phi, the body CoM farthest from the floor"}

#: The reading of mid-stance every psi is given in unless one is asked for: the one that
#: reproduces the paper's Figs 7 and 11.
PSI_READING = "vertical"

#: The window every psi is wrapped to [rad].
PSI_WINDOW = (-math.pi, math.pi)


def psi_field(i: int, reading: str = PSI_READING) -> str:
    """The name of the phase difference of the ``i``-th minimum of L_c (1-based) under
    the mid-stance ``reading`` (MID_STANCE): ``psi_vertical_1``, ``psi_floor_2``..."""
    if reading not in MID_STANCE:
        raise ValueError(f"reading = {reading!r}: must be one of {', '.join(MID_STANCE)}")
    return f"psi_{reading}_{i}"


def wrap_psi(psi: ArrayLike) -> np.ndarray:
    """``psi`` [rad] wrapped to PSI_WINDOW, [-pi, pi)."""
    return (np.asarray(psi, dtype=float) + math.pi) % (2 * math.pi) - math.pi


#: One recorded step's descriptors, in the order of the store and the CSV.
STEP_FIELDS = ("t_start", "t_impact", "T", "f_w", "n_tc",
               *(f"t_w_{reading}" for reading in MID_STANCE),
               *(psi_field(i + 1, reading) for reading in MID_STANCE for i in range(N_PSI)),
               "speed", "lambda2_min")

#: Largest n and m of an n:m entrainment that classify tries.
MAX_ORDER = 12


def step_length(params: "Params") -> float:
    """Distance walked per step [m]: the chord 2 L sin(alpha) between the contact
    points of two adjacent legs."""
    return 2.0 * params.L * math.sin(params.alpha)


def describe(run: "Run") -> dict[str, np.ndarray]:
    """The descriptors of Section 4.1 for every recorded step of a run.

    Parameters
    ----------
    run : Run
        A result of simulate().

    Returns
    -------
    dict of str to ndarray
        Keyed by STEP_FIELDS: t_start, t_impact, t_w_vertical, t_w_floor [s]; T [s];
        f_w [Hz]; n_tc, the minima of L_c in the step; psi_vertical_1..psi_vertical_4
        and psi_floor_1..psi_floor_4 [rad] in [-pi, pi), from t_w_vertical and
        t_w_floor (NaN where the step has fewer than i minima); speed [m/s], the step's
        length over T; lambda2_min [N].
    """
    s = run.steps
    T = s["t_impact"] - s["t_start"]
    out = {"t_start": s["t_start"], "t_impact": s["t_impact"], "T": T, "f_w": 1.0 / T,
           "n_tc": s["n_tc"].astype(np.int64)}
    for reading, t_w in MID_STANCE.items():
        out[f"t_w_{reading}"] = s[t_w]
        for i in range(N_PSI):
            has = s["n_tc"] > i
            psi = np.full(len(s), np.nan)
            psi[has] = wrap_psi(2 * np.pi * (s["t_c"][has, i] - s[t_w][has]) / T[has])
            out[psi_field(i + 1, reading)] = psi
    out["speed"] = step_length(run.params) / T
    out["lambda2_min"] = s["lambda2_min"]
    return out


def walking_speed(d: dict[str, np.ndarray], params: "Params") -> float:
    """Walking speed over the recorded steps [m/s]: the distance walked, one step length
    per step, over the time the steps took (not the mean of per-step speeds, which
    weighs short steps more); NaN without a recorded step.

    Parameters
    ----------
    d : dict of str to ndarray
        describe()'s descriptors.
    params : Params
        The run's parameters (the step length).
    """
    if len(d["T"]) == 0:
        return math.nan
    return step_length(params) * len(d["T"]) / float(d["t_impact"][-1] - d["t_start"][0])


def rotation_number(t_impact: ArrayLike, f_c: float) -> float:
    """Mean steps per forcing period, (steps between the first and last impacts) / (their
    span f_c): n/m under n:m entrainment, irrational for a quasi-periodic gait; NaN
    unforced or with fewer than two impacts.

    Parameters
    ----------
    t_impact, f_c
        As for classify: impact times [s], the forcing frequency [Hz].
    """
    t = np.asarray(t_impact, dtype=float)
    if f_c == 0 or len(t) < 2:
        return math.nan
    return (len(t) - 1) / (float(t[-1] - t[0]) * f_c)


@dataclass(frozen=True)
class Entrainment:
    """How the recorded steps relate to the forcing.

    ``kind`` is "n:m" (n steps in exactly m forcing periods, f_w = (n/m) f_c on
    average; n > 1 with n, m not coprime, such as "2:2", is a period-n gait whose
    steps differ but which is locked at the ratio n/m), "unlocked" (forced, but no
    n:m with n, m <= max_order fits: quasi-periodic or chaotic, which the largest
    Lyapunov exponent tells apart, lyapunov.py), "natural" (f_c = 0: the walker's own
    gait; n is then its period in steps, 0 if it has none), or "none" (fewer than two
    recorded steps).
    """

    kind: str
    n: int = 0
    m: int = 0


def classify(t_impact: ArrayLike, f_c: float, *, max_order: int = MAX_ORDER,
             tol: float = 1e-6) -> Entrainment:
    """Entrainment of a sequence of impact times (Section 4.2).

    n:m entrainment: every n consecutive steps span m forcing periods,
    |t_{k+n} - t_k - m / f_c| <= tol [s] for every k, with n, m <= max_order;
    the smallest such n is reported. For f_c = 0 the same test with
    the walker's own period (t_{k+n} - t_k constant) gives its natural period.

    Parameters
    ----------
    t_impact : array_like of float
        Impact times [s], increasing.
    f_c : float
        Forcing frequency [Hz], >= 0.
    max_order : int, optional
        Largest n and m tried; default MAX_ORDER, 12 (an n:m with n steps needs at least
        n + 1 impacts to be seen, and a few more to be told from chance).
    tol : float, optional
        Tolerance on each span [s]; default 1e-6.

    Returns
    -------
    Entrainment
    """
    t = np.asarray(t_impact, dtype=float)
    if len(t) < 2:
        return Entrainment("none")
    for n in range(1, min(max_order, len(t) - 1) + 1):
        span = t[n:] - t[:-n]
        if f_c == 0:
            if np.ptp(span) <= tol:
                return Entrainment("natural", n, 0)
            continue
        m = round(float(np.mean(span)) * f_c)
        if 1 <= m <= max_order and np.max(np.abs(span - m / f_c)) <= tol:
            return Entrainment(f"{n}:{m}", n, m)
    return Entrainment("natural" if f_c == 0 else "unlocked")
