"""A push-off gait on level ground, from the paper as printed (paper_printed.py): the witness
that the wobbling mass alone can keep the CRW walking at phi = 0.

The drive prescribes the mass's acceleration along its rail, v = L_c-ddot, piece by piece,
and applies the force Eq (24) gives for it, u = (v - B) / A (Eq 23); Eq (10) is integrated
whole with that u (L_c included), so that L_c-ddot = v is the equations' doing, not an
assumption. One step, from the impact posture theta1 = -alpha:

1. stop: a mass still moving up its rail after the impact is stopped at v = +a_stop
   (which unloads the stance leg: a_stop is kept below lambda2's limit);
2. lower: it is brought back down to the rail's lower end L_low, bang-bang at +-a_low;
3. hold (v = 0) until theta1 = theta_kick;
4. kick: v = -a_kick until the impact, which throws the mass up the rail as the landing
   leg strikes (Eq 20 then slows it by j theta1_d-).

The gait is the fixed point of this step map, found by iterating it (it is stable).
Everything is plain numpy/scipy; only derive.symbols is shared, for the symbols' names.
"""
from dataclasses import dataclass, field

import numpy as np
import paper_printed as P
import sympy as sp
from scipy.integrate import solve_ivp

from derive import symbols as S

#: Table 1's walker on level ground (m_w = 2 m1 + m3, eight legs).
TABLE1 = {"m_w": 3.0, "m_c": 1.0, "L": 0.15, "L3": 0.2, "g": 9.81, "phi": 0.0,
          "alpha": np.pi / 8}
#: The witness's drive: accelerations [m/s^2], the kick's angle [rad], the rail's lower end
#: [m] (L_rail = 0.06 m centred on the frame, the stroke Table 1's A_m = 0.03 m drives over).
DRIVE = {"a_stop": 30.0, "a_low": 20.0, "a_kick": 55.0, "theta_kick": 0.34, "L_low": 0.03}

_NAMES = ("m_w", "m_c", "L", "L3", "g", "phi", "alpha")


@dataclass
class Step:
    """One step's outcome: the state just before its impact and just after, and what the
    step held (the extremes over dense samples of each piece)."""

    x_minus: np.ndarray
    x_plus: np.ndarray
    lambda2_min: float
    u_peak: float
    L_c_range: tuple
    theta1_d_min: float
    work: float
    loss: float
    pieces: list = field(default_factory=list)


class Fell(RuntimeError):
    """The step did not reach its impact: the walker rolled back, or the drive's plan
    cannot be carried out (the mass not lowered before the kick)."""


def _compiled():
    par = tuple(S.BY_NAME[n] for n in _NAMES)
    x = (S.theta1, S.L_c, S.theta1_d, S.L_c_d)
    u_of_v = P.u_of_v
    field_u = [S.theta1_d, S.L_c_d, P.theta1_dd, P.L_c_dd]
    # T on the stance manifold: 1/2 qdot^T M qdot with qdot of Eq (8) and M of Appendix A,
    # the wheels' inertias dropped (I -> 0), m_w = 2 m1 + m3 with m3 eliminated.
    qd = P.q_d_constrained
    mass = P.M.subs({S.I1: 0, S.I2: 0, S.m2: S.m1}).subs(S.m3, S.m_w - 2 * S.m1)
    T = sp.simplify(((qd.T * mass * qd)[0] / 2).subs({S.theta2: S.theta1, S.theta3: S.phi}))
    if S.m1 in T.free_symbols:
        raise AssertionError("T depends on the wheel mass beyond m_w")

    def lam(expr, extra=()):
        return sp.lambdify((*x, *extra, *par), expr, modules="numpy", cse=True)
    return {"field": lam(field_u, (S.u,)), "u": lam(u_of_v, (S.v,)),
            "lambda2": lam(P.lambda2, (S.u,)), "T": lam(T),
            "jump": lam([P.theta1_plus_at_impact, P.L_c_plus, P.theta1_d_plus, P.L_c_d_plus])}


_FN = None


def fn():
    global _FN
    if _FN is None:
        _FN = _compiled()
    return _FN


def _piece(x, v, par, *, until_theta=None, until_rest=False, duration=None):
    """Integrate Eq (10) with u = (v - B)/A from x until theta1 = until_theta (upward), until
    L_c_d = 0 (upward), or for ``duration``; raises Fell if theta1_d falls to zero."""
    f = fn()

    def rhs(t, y):
        return f["field"](*y, f["u"](*y, v, *par), *par)

    events = []
    if until_theta is not None:
        def reach(t, y):
            return y[0] - until_theta
        reach.terminal, reach.direction = True, 1.0
        events.append(reach)
    if until_rest:
        def rest(t, y):
            return y[3]
        rest.terminal, rest.direction = True, 1.0
        events.append(rest)

    def back(t, y):
        return y[2]
    back.terminal, back.direction = True, -1.0
    events.append(back)
    sol = solve_ivp(rhs, (0.0, duration if duration is not None else 10.0), x, method="DOP853",
                    rtol=1e-12, atol=1e-12, dense_output=True, events=events)
    if sol.t_events[-1].size:
        raise Fell("the walker rolled back before mid-stance")
    if duration is None and not any(e.size for e in sol.t_events[:-1]):
        raise Fell("the piece never ended")
    return sol


def step(x_plus, drive=DRIVE, walker=TABLE1):
    """One step of the witness drive from the state just after an impact (theta1 = -alpha):
    its Step."""
    f = fn()
    par = tuple(walker[n] for n in _NAMES)
    alpha = walker["alpha"]
    x = np.asarray(x_plus, dtype=float)
    pieces = []

    def run(v, **how):
        nonlocal x
        sol = _piece(x, v, par, **how)
        pieces.append((v, sol))
        x = sol.y[:, -1].copy()

    if x[3] < 0:
        run(drive["a_stop"], until_rest=True)
    distance = drive["L_low"] - x[1]
    if distance > 0:
        tau = np.sqrt(distance / drive["a_low"])
        run(drive["a_low"], duration=tau)
        run(-drive["a_low"], duration=tau)
    if x[0] >= drive["theta_kick"]:
        raise Fell("the mass is not lowered before the kick")
    run(0.0, until_theta=drive["theta_kick"])
    run(-drive["a_kick"], until_theta=alpha)
    x_minus = x.copy()
    x_minus[0] = alpha                    # on the guard
    x_after = np.array(f["jump"](*x_minus, *par), dtype=float)
    lam, u_pk, lo, hi, th_min, work = np.inf, 0.0, np.inf, -np.inf, np.inf, 0.0
    for v, sol in pieces:
        t = np.linspace(sol.t[0], sol.t[-1], 2001)
        y = sol.sol(t)
        u = f["u"](*y, v, *par) * np.ones_like(t)
        lam = min(lam, float(np.min(f["lambda2"](*y, u, *par))))
        u_pk = max(u_pk, float(np.max(np.abs(u))))
        lo, hi = min(lo, float(y[1].min())), max(hi, float(y[1].max()))
        th_min = min(th_min, float(y[2].min()))
        power = u * y[3]
        work += float(np.sum((power[1:] + power[:-1]) * np.diff(t)) / 2)
    loss = float(f["T"](*x_minus, *par) - f["T"](*x_after, *par))
    return Step(x_minus, x_after, lam, u_pk, (lo, hi), th_min, work, loss, pieces)


def gait(theta1_d=3.5, drive=DRIVE, walker=TABLE1, n=80):
    """Iterate the step map n times from the impact posture with theta1_d and the mass at
    rest at the rail's lower end; the last Step and the change of x+ over it."""
    x = np.array([-walker["alpha"], drive["L_low"], theta1_d, 0.0])
    for _ in range(n):
        s = step(x, drive, walker)
        x, previous = s.x_plus, x
    return s, float(np.max(np.abs(s.x_plus - previous)))
