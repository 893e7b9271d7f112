"""Gait descriptors of Section 4.1, per recorded step, and the entrainment of a run.

A step runs from one impact to the next. Its period is T, its frequency
f_w = 1/T (the cadence); t_w is the instant at which the body CoM is farthest
from the floor (theta1 = phi, derived in derive/analysis.py); every minimum t_c
of L_c in the step gives a phase difference psi = 2 pi (t_c - t_w) / T, in time
order (the paper's circle and cross of Fig 7 in 1:2 entrainment).
"""
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .params import Params
    from .simulate import Run

#: Phase differences kept per step (psi_1 .. psi_4; 1:1 has one, 1:2 two).
N_PSI = 4

#: One recorded step's descriptors, in the order of the store and the CSV.
STEP_FIELDS = ("t_start", "t_impact", "T", "f_w", "t_w", "n_tc",
               *(f"psi_{i + 1}" for i in range(N_PSI)), "speed", "lambda2_min")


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
        Keyed by STEP_FIELDS: t_start, t_impact, t_w [s]; T [s]; f_w [Hz]; n_tc, the
        minima of L_c in the step; psi_1..psi_4 [rad] (NaN where the step has fewer
        than i minima); speed [m/s]; lambda2_min [N].
    """
    s = run.steps
    T = s["t_impact"] - s["t_start"]
    out = {"t_start": s["t_start"], "t_impact": s["t_impact"], "T": T, "f_w": 1.0 / T,
           "t_w": s["t_w"], "n_tc": s["n_tc"].astype(np.int64)}
    for i in range(N_PSI):
        has = s["n_tc"] > i
        psi = np.full(len(s), np.nan)
        psi[has] = 2 * np.pi * (s["t_c"][has, i] - s["t_w"][has]) / T[has]
        out[f"psi_{i + 1}"] = psi
    out["speed"] = step_length(run.params) / T
    out["lambda2_min"] = s["lambda2_min"]
    return out


@dataclass(frozen=True)
class Entrainment:
    """How the recorded steps relate to the forcing.

    ``kind`` is "n:m" (n steps in exactly m forcing periods, f_w = (n/m) f_c on
    average; n > 1 with n, m not coprime, such as "2:2", is a period-n gait whose
    steps differ but which is locked at the ratio n/m), "unlocked" (forced, but no
    n:m with n, m <= max_order fits: quasi-periodic or chaotic; 20 steps do not tell
    the two apart), "natural" (f_c = 0: the walker's own gait; n is then its period
    in steps, 0 if it has none), or "none" (fewer than two recorded steps).
    """

    kind: str
    n: int = 0
    m: int = 0


def classify(t_impact: ArrayLike, f_c: float, *, max_order: int = 4,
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
        Largest n and m tried; default 4.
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
