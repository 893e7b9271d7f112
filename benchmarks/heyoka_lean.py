"""W on heyoka as a performance-minded user writes it: the strongest peer row of
`make bench`, against which the ratios are taken.

The lean equations, by hand, on the state (theta1, L_c, theta1_d, L_c_d), with every
constant folded into one ``heyoka.par`` (the list ``PARS``; its values from
``crw_sym.Params``):

* Eq (26): L_d = A_m sin(w t), w = 2 pi f_c, so L_d'' = -w^2 L_d;
* Eq (25): the tracking makes L_c'' = v = L_d'' + K_D (L_d' - L_c') + K_P (L_d - L_c)
  = (K_P - w^2) A_m sin(w t) + K_D A_m w cos(w t) - K_D L_c' - K_P L_c;
* Eqs (10), (24)-(25), the zero dynamics: theta1'' = (g sin theta1 + k v sin(phi - theta1)) / L,
  k = m_c / (m_c + m_w);
* Section 2.1 in compact form, the lift-off event:
  lambda2 = (L3 (m_c + m_w) + m_c L_c tan(phi - theta1))
            (g cos theta1 - L theta1_d^2 - k v cos(phi - theta1)) cos(theta1) / (2 L3);
* Eqs (16), (20), (21), the reset in the impact callback: theta1+ = phi - alpha,
  theta1_d+ = R1 theta1_d, L_c_d+ = L_c_d + R2 theta1_d (constants of the run), with
  R1 = (m_c c^2 + 2 m_w c^2 - m_w) / (m_c c^2 + m_w) (R of Eq 22),
  R2 = 2 L sin(alpha) c^2 (m_c + m_w) / (m_c c^2 + m_w), c = cos(alpha).

``record_discrepancy`` evaluates these against the record's own expressions (the bench
refuses to time a formulation that disagrees). Explicit time (sin, cos of w t) is as
heyoka's docs treat non-autonomous systems; the bench times compact mode on and off;
the events as in heyoka_hybrid. No check of lambda2 right after the jump: the kernel does
none either.
"""
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
from heyoka_hybrid import Formulation, hy

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [p for p in (str(ROOT),) if p not in sys.path]
from crw_sym import Params  # noqa: E402

#: The folded constants, in heyoka.par order.
PARS = ("g/L", "k/L", "phi", "(K_P - w^2) A_m", "K_D A_m w", "w", "K_D", "K_P", "phi + alpha",
        "phi - alpha", "L3 (m_c + m_w)", "m_c", "g", "L", "k", "1/(2 L3)")
_I = {name: i for i, name in enumerate(PARS)}


def _inputs(fp, p=None):
    """Table 1 (``p``, by default) as numbers of precision fp (the inputs stay the
    doubles the kernel is given), with pi to that precision."""
    p = Params() if p is None else p
    x = {name: fp(getattr(p, name)) for name in ("m_w", "m_c", "L", "L3", "g", "phi",
                                                  "alpha", "A_m", "f_c", "K_P", "K_D")}
    return x, 4 * np.arctan(fp(1))


def pars(f_c, fp=float):
    """PARS at f_c, the rest from Table 1, computed in precision fp."""
    x, pi = _inputs(fp, Params(f_c=f_c))
    w, k = 2 * pi * x["f_c"], x["m_c"] / (x["m_c"] + x["m_w"])
    value = {"g/L": x["g"] / x["L"], "k/L": k / x["L"], "phi": x["phi"],
             "(K_P - w^2) A_m": (x["K_P"] - w * w) * x["A_m"], "K_D A_m w": x["K_D"] * x["A_m"] * w,
             "w": w, "K_D": x["K_D"], "K_P": x["K_P"], "phi + alpha": x["phi"] + x["alpha"],
             "phi - alpha": x["phi"] - x["alpha"],
             "L3 (m_c + m_w)": x["L3"] * (x["m_c"] + x["m_w"]),
             "m_c": x["m_c"], "g": x["g"], "L": x["L"], "k": k, "1/(2 L3)": 1 / (2 * x["L3"])}
    return [value[name] for name in PARS]


def reset_coefficients(fp=float):
    """(R1, R2) of the reset for Table 1, in precision fp; they do not depend on f_c."""
    x, _ = _inputs(fp)
    c2, m_c, m_w = np.cos(x["alpha"]) ** 2, x["m_c"], x["m_w"]
    return ((m_c * c2 + 2 * m_w * c2 - m_w) / (m_c * c2 + m_w),
            2 * x["L"] * np.sin(x["alpha"]) * c2 * (m_c + m_w) / (m_c * c2 + m_w))


def _par(name):
    return hy.par[_I[name]]


@lru_cache(maxsize=1)
def equations():
    """(state variables, [(variable, rhs)], lambda2, dlambda2/dt along the flow): the
    lean W."""
    theta1, L_c, theta1_d, L_c_d = xs = hy.make_vars("theta1", "L_c", "theta1_d", "L_c_d")
    wt = _par("w") * hy.time
    v = (_par("(K_P - w^2) A_m") * hy.sin(wt) + _par("K_D A_m w") * hy.cos(wt)     # Eqs (25)-(26)
         - _par("K_D") * L_c_d - _par("K_P") * L_c)
    s, c = hy.sin(_par("phi") - theta1), hy.cos(_par("phi") - theta1)
    theta1_dd = _par("g/L") * hy.sin(theta1) + _par("k/L") * v * s              # zero dynamics
    lambda2 = ((_par("L3 (m_c + m_w)") + _par("m_c") * L_c * s / c)             # Section 2.1
               * (_par("g") * hy.cos(theta1) - _par("L") * theta1_d ** 2 - _par("k") * v * c)
               * hy.cos(theta1) * _par("1/(2 L3)"))
    ode = [(theta1, theta1_d), (L_c, L_c_d), (theta1_d, theta1_dd), (L_c_d, v)]
    # heyoka differentiates by variables only: time stands in as one, tau, for the rate.
    tau = hy.make_vars("tau")
    at_tau = hy.subs(lambda2, {hy.time: tau})
    rate = sum((hy.diff(at_tau, x) * rhs for x, (_, rhs) in zip(xs, ode)), hy.diff(at_tau, tau))
    return xs, ode, lambda2, hy.subs(rate, {tau: hy.time})


def _reset(fp):
    """Eqs (16), (20), (21) in place, as a jump for ImpactLog; no lift-off check (the
    kernel makes none either)."""
    R1, R2 = reset_coefficients(fp)

    def jump(x, p, t):
        theta1_d = x[2]
        x[0] = p[_I["phi - alpha"]]
        x[2] = R1 * theta1_d
        x[3] += R2 * theta1_d
        return False

    return jump, None


@lru_cache(maxsize=1)
def formulation():
    """The lean W as a heyoka ``Formulation``; its markers are the kernel's: t_w
    (theta1 up through phi), t_c (L_c_d up through 0: a minimum of L_c) and the minima
    of lambda2 (its rate up through 0)."""
    xs, ode, lambda2, rate = equations()
    return Formulation(name="heyoka, lean (by hand)", ode=ode, lambda2=lambda2,
                       impact_up=xs[0] - _par("phi + alpha"),
                       fall_down=xs[0] - _par("phi - alpha"), pars=pars,
                       x0=lambda f_c: Params(f_c=f_c).initial_state(), reset=_reset,
                       markers={"t_w": xs[0] - _par("phi"), "t_c": xs[3],
                                "lambda2 minima": rate})


def record_discrepancy(n=50, seed=0):
    """Largest relative difference between the lean equations (field, lambda2, reset)
    and the record's (closed_loop under Eq 26, lambda2 with u_control, impact_map) at n
    random states, times and f_c: a few 1e-16 when they agree."""
    import sympy as sp

    from derive import symbols as S
    from derive.record import load
    xs, ode, lambda2, _ = equations()
    lean = hy.cfunc([rhs for _, rhs in ode] + [lambda2], vars=list(xs))
    rec = {name: expr for name, (_, expr) in load().items()}
    desired = {S.L_d: rec["L_d"], S.L_d_d: rec["L_d_d"], S.L_d_dd: rec["L_d_dd"]}
    names = ("m_w", "m_c", "L", "L3", "g", "phi", "alpha", "A_m", "f_c", "K_P", "K_D")
    args = (S.t, S.theta1, S.L_c, S.theta1_d, S.L_c_d, *(S.BY_NAME[n] for n in names))
    lam2 = rec["lambda2"].subs(S.u, rec["u_control"].subs(desired))
    ref = sp.lambdify(args, [*rec["closed_loop"].subs(desired), lam2, *rec["impact_map"]])
    rng, worst = np.random.default_rng(seed), 0.0
    for _ in range(n):
        f_c = rng.uniform(0.5, 5.0)
        p, q = Params(f_c=f_c), pars(f_c)
        t = rng.uniform(0.0, 100.0)
        x = np.array([p.phi + rng.uniform(-p.alpha, p.alpha), rng.uniform(-0.03, 0.03),
                      rng.uniform(-1.0, 4.0), rng.uniform(-1.0, 1.0)])
        want = np.array(ref(t, *x, *(getattr(p, name) for name in names)), dtype=float)
        jumped = x.copy()
        _reset(float)[0](jumped, q, t)
        got = np.concatenate([lean(x, pars=np.array(q), time=t), jumped])
        worst = max(worst, float(np.max(np.abs(got - want) / np.maximum(1.0, np.abs(want)))))
    return worst
