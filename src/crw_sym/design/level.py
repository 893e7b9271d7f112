"""Level ground (phi = 0): the bound on whether the wobbling mass alone can keep the walker
going, as numbers, without sympy (beyond the paper).

derive/level_ground.py derives the bound and proves its pieces; generated/DERIVATION.md
("Level ground") states it with its assumptions (a period-one gait walking forward with
lambda2 >= 0, the mass within a stroke s, |u| <= u_max, no run of the mass along its rail
spanning two impacts). It is a chain of closed forms in theta1_d-, the angular speed just
before a step's impact: the largest energy the mass can return in that step (``returned``:
the push-off at the impact, the pumping against the rail's effective gravity, a parametric
term) against the step's impact loss (``loss``), over the steps that can vault mid-stance
(``vault`` >= 0). :func:`chain` below is that chain as recorded in
generated/level_ground.json (``bound.*``), term for term; tests/test_level_ground.py holds
the two equal. A bound that is not met rules level walking out; one that is met does not
rule it in (derive/level_ground.py's witness is a push-off gait that walks).
"""
import math
from typing import Any

import numpy as np

from ..core.params import Params

#: The angular speeds theta1_d- scanned for a step that vaults and returns its loss
#: [rad/s] (derive/level_ground.py's THETA1_D_MAX, N_SCAN).
THETA1_D_MAX, N_SCAN = 40.0, 20001
#: The bisection for the least stroke [m]: from S_LOW to S_HIGH, in log s.
S_LOW, S_HIGH, BISECTIONS = 1e-6, 10.0, 30


def chain(m_w: float, m_c: float, L: float, g: float, alpha: float, stroke: float,
          u_max: float, theta1_d: Any, push_off: bool = True) -> dict[str, np.ndarray]:
    """The bound's chain of closed forms at the angular speeds ``theta1_d`` [rad/s] just
    before the impact (generated/level_ground.json, ``bound.*``; ``push_off=False``:
    ``bound_without_push_off.*``, the mass at rest on its rail at every impact).

    Parameters
    ----------
    m_w, m_c : float
        The walker's mass without the wobbling mass, and the wobbling mass [kg].
    L, g, alpha : float
        Leg length [m], gravity [m/s^2], half the angle between legs [rad].
    stroke : float
        The rail's length s [m] (the mass within it), >= 0.
    u_max : float
        The actuator's force limit [N]; inf for none.
    theta1_d : array_like
        theta1_d- [rad/s], > 0.
    push_off : bool, optional
        False holds the mass at rest on its rail at the impact (V_hat = 0).

    Returns
    -------
    dict
        Every quantity of the chain by its name, an array over ``theta1_d``: among them
        ``vault`` [J] (>= 0 for a step that can vault), ``returned`` [J] (the most the
        mass can return in the step; ``push_off``, ``pumping``, ``P2_bar`` its parts),
        ``loss`` [J] (the impact loss) and ``margin`` = returned - loss [J].
    """
    th = np.asarray(theta1_d, dtype=float)
    s = float(stroke)
    M = m_w + m_c
    ca, sa, c2, s2 = math.cos(alpha), math.sin(alpha), math.cos(2 * alpha), math.sin(2 * alpha)
    out: dict[str, np.ndarray] = {}
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out["R"] = np.full_like(th, (m_w * c2 + m_c * ca ** 2) / (m_w + m_c * ca ** 2))
        j = M * L * s2 * ca / (m_w + m_c * ca ** 2)
        out["j"] = np.full_like(th, j)
        mu = m_c * (m_w + m_c * ca ** 2) / M
        out["mu_impact"] = np.full_like(th, mu)
        out["loss"] = M * m_w * L ** 2 * s2 ** 2 * th ** 2 / (2 * (m_w + m_c * ca ** 2))
        a_dn = min(M * g / m_c, g + M * u_max / (m_c * (m_w + m_c * ca ** 2)))
        out["a_down"] = np.full_like(th, a_dn)
        a_up = M * (u_max / m_c + np.maximum(0.0, L * th ** 2 - g * ca ** 2)) / (
            m_w + m_c * ca ** 2)
        out["a_up"] = a_up
        rho = a_dn / a_up
        out["rho"] = rho
        J = j * th
        out["J"] = J
        if push_off:
            V = np.where(rho * J ** 2 <= 2 * s * a_dn,
                         (J + np.sqrt(2 * s * a_dn * (1 + rho) - rho * J ** 2)) / (1 + rho),
                         np.sqrt(2 * s * a_up))
        else:
            V = np.zeros_like(th)
        out["V_hat"] = V
        p_minus = L * th - m_c / M * sa * V
        p_plus = L * c2 * th + m_c / M * sa * V
        out["p_minus"], out["p_plus"] = p_minus, p_plus
        H_plus = g * sa ** 2 + L * (out["R"] * th) ** 2 * ca
        H_minus = g * sa ** 2 + L * th ** 2 * ca
        out["H_plus"], out["H_minus"] = H_plus, H_minus
        out["vault"] = M * p_plus ** 2 / 2 + m_c * s * H_plus - M * g * L * (1 - ca)
        # fmin: at s = 0 with no force limit sqrt(2 s a_up) is 0 * inf, taken as its limit.
        V_bar = np.maximum(V, np.fmin(np.sqrt(2 * s * a_up), J + np.sqrt(2 * s * a_dn)))
        out["V_bar"] = V_bar
        P2 = m_c ** 2 * sa ** 2 * V_bar ** 2 / (2 * M)
        out["P2_bar"] = P2
        th0 = np.maximum(0.0, (p_minus ** 2 - 2 * g * L * (1 - ca) - 2 * m_c / M * s * H_minus
                               - 2 * P2 / M) / L ** 2)
        out["theta1_d0_sq"] = th0
        out["pumping"] = m_c * s * (g * sa ** 2 + L * th ** 2 * ca - L * th0)
        out["push_off"] = mu * J * (V - J / 2)
        out["returned"] = out["push_off"] + out["pumping"] + P2
        out["margin"] = out["returned"] - out["loss"]
    return out


#: (m_w, m_c, L, g, alpha) of a walker.
Walker = tuple[float, float, float, float, float]


def _walker(params: Params) -> Walker:
    return params.m_w, params.m_c, params.L, params.g, params.alpha


def _verdict(walker: Walker, stroke: float, u_max: float,
             push_off: bool = True) -> dict[str, Any]:
    th = np.linspace(THETA1_D_MAX / (N_SCAN - 1), THETA1_D_MAX, N_SCAN)
    out = chain(*walker, stroke, u_max, th, push_off=push_off)
    vaults = out["vault"] >= 0
    if not vaults.any():
        return {"vaults": False, "walks": False}
    i = int(np.argmax(vaults))
    margin = np.where(vaults, out["margin"], -np.inf)
    k = int(np.argmax(margin))
    return {"vaults": True, "walks": bool(margin[k] >= 0), "theta1_d_min": float(th[i]),
            "least_loss": float(out["loss"][i]), "returned": float(out["returned"][i]),
            "push_off": float(out["push_off"][i]), "pumping": float(out["pumping"][i]),
            "P2_bar": float(out["P2_bar"][i]), "best_margin": float(margin[k]),
            "theta1_d_best": float(th[k])}


def _least_stroke(walker: Walker, u_max: float, push_off: bool = True) -> float:
    def walks(s: float) -> bool:
        return bool(_verdict(walker, s, u_max, push_off)["walks"])
    if not walks(S_HIGH):
        return math.inf
    if walks(S_LOW):
        return 0.0
    lo, hi = S_LOW, S_HIGH
    for _ in range(BISECTIONS):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if walks(mid) else (mid, hi)
    return hi


def _limits(params: Params, stroke: float | None, u_max: float | None) -> tuple[float, float]:
    s = params.L_rail if stroke is None else float(stroke)
    f = params.u_max if u_max is None else float(u_max)
    if not s >= 0:
        raise ValueError(f"stroke = {s!r} m: must be >= 0")
    if not f > 0:
        raise ValueError(f"u_max = {f!r} N: must be > 0 (inf for no limit)")
    return s, f


def level_ground_bound(params: Params, stroke: float | None = None,
                       u_max: float | None = None, *, push_off: bool = True) -> dict[str, Any]:
    """Whether the bound of derive/level_ground.py rules level walking out for a walker.

    Parameters
    ----------
    params : Params
        The walker (m1, m3, m_c, L, g, legs are read; phi, the drive and the gains are not:
        the bound is for level ground and any drive).
    stroke : float, optional
        The rail's length the mass moves within [m]; default ``params.L_rail`` (inf: no end
        stops, and walking is never ruled out).
    u_max : float, optional
        The actuator's force limit [N]; default ``params.u_max`` (inf: none).
    push_off : bool, optional
        False bounds only the gaits whose mass is at rest on its rail at every impact.

    Returns
    -------
    dict
        ``walks`` (False: ruled out; True: not ruled out), ``vaults`` (some step can vault
        mid-stance), ``theta1_d_min`` [rad/s] the least theta1_d- that vaults,
        ``least_loss`` [J] its impact loss, ``returned`` [J] the most the mass can return
        there (with its parts ``push_off``, ``pumping``, ``P2_bar`` [J]), ``best_margin``
        [J] the largest returned - loss over the steps that vault (at ``theta1_d_best``
        [rad/s]), ``least_stroke`` [m] the least stroke at which walking is not ruled out
        under this force limit (inf if none up to 10 m), and the ``stroke`` [m] and
        ``u_max`` [N] used.

    Raises
    ------
    TypeError
        If ``params`` is not a Params.
    ValueError
        If the stroke is negative or NaN, or u_max is not positive.
    """
    if not isinstance(params, Params):
        raise TypeError(f"params must be a Params, got {type(params).__name__}")
    s, f = _limits(params, stroke, u_max)
    walker = _walker(params)
    least = _least_stroke(walker, f, push_off)
    if math.isinf(s):
        out: dict[str, Any] = {"vaults": True, "walks": True}
    else:
        out = _verdict(walker, s, f, push_off)
    out.update({"least_stroke": least, "stroke": s, "u_max": f})
    return out


def level_ground_region(m_c_over_M: Any, stroke_over_L: Any, base: Params | None = None,
                        u_max: float | None = None, *,
                        push_off: bool = True) -> dict[str, np.ndarray]:
    """The region of (m_c / M, stroke / L) where the bound does not rule level walking out,
    with the rest of the walker held (m_w and L of ``base``; m_c = m_w f / (1 - f)).

    Parameters
    ----------
    m_c_over_M : array_like
        Fractions f = m_c / M of the wobbling mass, in (0, 1).
    stroke_over_L : array_like
        Strokes over the leg length, >= 0.
    base : Params, optional
        The rest of the walker; default Params() (Table 1).
    u_max : float, optional
        The actuator's force limit [N]; default ``base.u_max``.
    push_off : bool, optional
        False bounds only the gaits without a push-off.

    Returns
    -------
    dict
        ``m_c_over_M`` and ``stroke_over_L`` (2-D, indexed [fraction, stroke]), ``walks``
        (bool: not ruled out), ``margin`` [J] (the largest returned - loss over the steps
        that vault; -inf where none vaults) and ``least_stroke_over_L`` (1-D, per
        fraction: the region's boundary).

    Raises
    ------
    ValueError
        If a fraction is outside (0, 1), a stroke negative, or u_max not positive.
    """
    base = Params() if base is None else base
    if not isinstance(base, Params):
        raise TypeError(f"base must be a Params, got {type(base).__name__}")
    fractions = np.atleast_1d(np.asarray(m_c_over_M, dtype=float))
    strokes = np.atleast_1d(np.asarray(stroke_over_L, dtype=float))
    if not np.all((fractions > 0) & (fractions < 1)):
        raise ValueError("m_c_over_M must lie in (0, 1)")
    if not np.all(strokes >= 0):
        raise ValueError("stroke_over_L must be >= 0")
    _, f = _limits(base, 0.0, u_max)
    walks = np.zeros((fractions.size, strokes.size), dtype=bool)
    margin = np.full(walks.shape, -np.inf)
    least = np.empty(fractions.size)
    for i, frac in enumerate(fractions):
        walker: Walker = (base.m_w, base.m_w * frac / (1 - frac), base.L, base.g, base.alpha)
        least[i] = _least_stroke(walker, f, push_off) / base.L
        for k, s in enumerate(strokes):
            v = _verdict(walker, s * base.L, f, push_off)
            walks[i, k] = v["walks"]
            margin[i, k] = v.get("best_margin", -np.inf)
    F, S = np.meshgrid(fractions, strokes, indexing="ij")
    return {"m_c_over_M": F, "stroke_over_L": S, "walks": walks, "margin": margin,
            "least_stroke_over_L": least}
