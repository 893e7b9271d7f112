"""Independent reference simulator for the CRW with an active wobbling mass.

This module is deliberately plain: it shares no code with the compiled hybrid
stepper (``src/crw_sym/_c``) and none with the derivation (``derive/``). Its
equations are the paper's as printed, typed by hand in ``paper_printed.py``
(Eqs. 10, 16, 20-26 and lambda2 of Sec. 2.1; only ``derive.symbols`` is shared,
for the names of the symbols). So a wrong derived expression, a wrong code
generator and a wrong kernel would each be seen against it. Where the print
is wrong (generated/DERIVATION.md: Eq. 35's h[7] and the middle line of Eq. 23)
the reference does not use the printed form: Eq. (10) and the controller of
Eqs. (23)-(25) are printed correctly, and those are what it integrates.
Everything numerical is done here with ``sympy.lambdify`` (numpy back end) and
``scipy.integrate.solve_ivp`` (``method='DOP853'``).

The hybrid system is that of Sections 2-3 of the paper:

* Flow: the reduced 2-DOF dynamics of Eq. (10) in closed loop with the
  input-output linearising controller of Eqs. (23)-(25), u = (v - B) / A,
  v = L_d_dd + K_D (L_d_d - L_c_d) + K_P (L_d - L_c), driven by the desired
  trajectory of Eq. (26), L_d(t) = A_m sin(2 pi f_c t), evaluated in absolute
  time t (it is *not* reset at impacts).
* Impact (stance-leg exchange): when theta1 reaches phi + alpha moving
  forward, Eq. (21) theta1+ = phi - alpha, L_c+ = L_c-, Eq. (16)
  theta1_d+ = R theta1_d-, Eq. (20) for L_c_d+. Integration restarts at the
  event time.
* Failure modes: falling backward (theta1 returns to phi - alpha moving
  backward) and lift-off (the vertical ground reaction lambda2 of Sec. 2.1,
  with u of Eqs. (24)-(25), becomes negative: the unilateral constraint is
  violated).

The initial condition defaults to Eq. (27):
theta1(0) = phi - alpha, L_c(0) = 0, theta1_d(0) = 4.0, L_c_d(0) = 2 pi f_c A_m.
"""
from functools import lru_cache

import numpy as np
import paper_printed as P
import sympy as sp
from scipy.integrate import solve_ivp

from derive import symbols as S

#: Parameter names accepted in ``params`` (Table 1 plus the control settings).
PARAM_NAMES = ("m_w", "m_c", "L", "L3", "g", "phi", "alpha", "A_m", "f_c", "K_P", "K_D")

#: Reduced state of Eq. (10).
STATE = (S.theta1, S.L_c, S.theta1_d, S.L_c_d)


#: How a run ends at each terminal event but the impact (events[1], events[2]).
ENDINGS = {1: "fell_backward", 2: "lift_off"}


class StepLimitExceeded(RuntimeError):
    """The integration needed more accepted steps than ``max_steps``."""


@lru_cache(maxsize=1)
def _compiled():
    """Lambdify the printed equations once.

    Every function takes ``(t, theta1, L_c, theta1_d, L_c_d, *params)`` with
    ``params`` in :data:`PARAM_NAMES` order (unused arguments are ignored), so
    the desired trajectory of Eq. (26) is substituted symbolically and L_d
    runs in absolute time.
    """
    par = tuple(S.BY_NAME[n] for n in PARAM_NAMES)
    args = (S.t, *STATE, *par)

    # Eq. (26) and its derivatives, substituted into the controller of Eqs. (24)-(25).
    L_d = P.L_d_of_t
    desired = {S.L_d: L_d, S.L_d_d: sp.diff(L_d, S.t), S.L_d_dd: sp.diff(L_d, S.t, 2)}
    u_ctrl = P.u_control.subs(desired)
    closed = {S.u: u_ctrl}
    field = [S.theta1_d, S.L_c_d, P.theta1_dd.subs(closed), P.L_c_dd.subs(closed)]  # Eq. (10)
    lam2 = P.lambda2.subs(closed)                                                    # Sec. 2.1
    jump = [P.theta1_plus_at_impact, P.L_c_plus, P.theta1_d_plus, P.L_c_d_plus]     # (16)-(21)

    def lam(expr):
        return sp.lambdify(args, expr, modules="numpy", cse=True)

    return {
        "field": lam(field),
        "u": lam(u_ctrl),
        "lambda2": lam(lam2),
        "impact": lam(jump),
        "R": sp.lambdify((S.alpha, S.beta), P.R, modules="numpy"),
    }


def _param_tuple(params):
    missing = [n for n in PARAM_NAMES if n not in params]
    if missing:
        raise KeyError(f"missing parameters: {missing}")
    return tuple(float(params[n]) for n in PARAM_NAMES)


def initial_state(params):
    """Eq. (27): start in the impact posture with theta1_d = 4 rad/s and the
    wobbling mass moving at the desired speed L_d_d(0) = 2 pi f_c A_m."""
    return np.array([params["phi"] - params["alpha"], 0.0, 4.0,
                     2.0 * np.pi * params["f_c"] * params["A_m"]])


def restitution(params):
    """R(alpha, beta) of Eq. (22), beta = m_c / m_w."""
    return float(_compiled()["R"](params["alpha"], params["m_c"] / params["m_w"]))


def _events(fn, p, phi, alpha):
    """The terminal events: impact, falling backward, lift-off; solve_ivp locates their
    zeros on the dense output."""
    def ev_impact(t, x):          # fore leg touches down: theta1 = phi + alpha
        return x[0] - (phi + alpha)
    ev_impact.terminal, ev_impact.direction = True, 1.0

    def ev_fall(t, x):            # rolled back to the previous impact posture
        return x[0] - (phi - alpha)
    ev_fall.terminal, ev_fall.direction = True, -1.0

    def ev_liftoff(t, x):         # unilateral constraint lambda2 >= 0 violated
        return float(fn["lambda2"](t, *x, *p))
    ev_liftoff.terminal, ev_liftoff.direction = True, -1.0
    return [ev_impact, ev_fall, ev_liftoff]


def simulate_reference(params, t_end, rtol=1e-12, atol=1e-12, max_steps=10**6, x0=None):
    """Simulate the hybrid closed-loop walker from t = 0 to ``t_end``.

    Parameters
    ----------
    params : dict
        Floats for every name in :data:`PARAM_NAMES`.
    t_end : float
        Final time [s].
    rtol, atol : float
        Tolerances passed to ``solve_ivp(method='DOP853')``.
    max_steps : int
        Bound on the total number of accepted integrator steps over all
        segments; exceeding it raises :class:`StepLimitExceeded`.
    x0 : array_like, optional
        Initial [theta1, L_c, theta1_d, L_c_d]; Eq. (27) when omitted.

    Returns
    -------
    dict with
        ``status``: ``'t_end'``, ``'fell_backward'`` or ``'lift_off'``;
        ``t_fail``: time of the failure event (None if ``'t_end'``);
        ``x_final``: state at the end (at ``t_end`` or at the failure);
        ``impact_times``: array of impact instants;
        ``theta1_d_minus``, ``theta1_d_plus``, ``L_c_d_minus``, ``L_c_d_plus``:
        arrays of the velocities just before and just after each impact;
        ``nfev``: total number of RHS evaluations (closed-loop field);
        ``n_steps``: total number of accepted steps;
        ``segments``: list of ``(t0, t1, OdeSolution)``, one per stance phase
        (dense output, absolute time).
    """
    fn = _compiled()
    p = _param_tuple(params)

    def rhs(t, x):
        return np.array(fn["field"](t, *x, *p), dtype=float)

    events = _events(fn, p, params["phi"], params["alpha"])
    ev_liftoff = events[2]

    t = 0.0
    x = initial_state(params) if x0 is None else np.asarray(x0, dtype=float).copy()
    impacts, th_m, th_p, lc_m, lc_p = [], [], [], [], []
    segments = []
    nfev = n_steps = 0
    status, t_fail = "t_end", None

    while True:
        # A stance phase that already starts with lambda2 < 0 (e.g. after the
        # jump of L_c_d at impact changed u) has no downward crossing to
        # detect; flag it here.
        if ev_liftoff(t, x) < 0.0:
            status, t_fail = "lift_off", t
            break
        if t >= t_end:
            break

        sol = solve_ivp(rhs, (t, t_end), x, method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True, events=events)
        if sol.status == -1:
            raise RuntimeError(f"solve_ivp failed at t = {sol.t[-1]}: {sol.message}")
        nfev += sol.nfev
        n_steps += len(sol.t) - 1
        if n_steps > max_steps:
            raise StepLimitExceeded(f"{n_steps} steps > max_steps = {max_steps}")
        segments.append((t, float(sol.t[-1]), sol.sol))

        if sol.status == 0:                     # reached t_end
            t, x = float(sol.t[-1]), sol.y[:, -1]
            break

        # A terminal event fired; find which (the earliest one stops solve_ivp).
        fired = [k for k in range(3) if sol.t_events[k].size]
        k = min(fired, key=lambda j: sol.t_events[j][0])
        t, x = float(sol.t_events[k][0]), sol.y_events[k][0].copy()
        if k != 0:
            status, t_fail = ENDINGS[k], t
            break

        # k == 0: impact, Eqs. (16), (20), (21).
        x_plus = np.array(fn["impact"](t, *x, *p), dtype=float)
        impacts.append(t)
        for record, value in zip((th_m, th_p, lc_m, lc_p), (x[2], x_plus[2], x[3], x_plus[3])):
            record.append(value)
        x = x_plus

    return {
        "status": status,
        "t_fail": t_fail,
        "x_final": np.asarray(x, dtype=float),
        "impact_times": np.array(impacts),
        "theta1_d_minus": np.array(th_m),
        "theta1_d_plus": np.array(th_p),
        "L_c_d_minus": np.array(lc_m),
        "L_c_d_plus": np.array(lc_p),
        "nfev": nfev,
        "n_steps": n_steps,
        "segments": segments,
    }


#: Table 1 of the paper (m_w = 2 m1 + m3 with m1 = m3 = 1 kg) with the
#: control settings of Section 3; f_c is chosen per run.
TABLE1 = dict(m_w=3.0, m_c=1.0, L=0.15, L3=0.2, g=9.81, phi=0.07, alpha=np.pi / 8,
              A_m=0.03, K_P=2500.0, K_D=100.0)
