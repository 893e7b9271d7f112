"""Parameter sensitivities of a gait: dz*/dp and the gradients of its efficiency and
constraint quantities.

The kernel (crw_sensitivity, src/crw_sym/_c/sensitivity.c) integrates n steps of the
general path from the gait's z* with the forward variational equations in z0 and in
every continuous kernel parameter, the saltation at every impact (the guard and the
post-impact posture of Eq 21 depend on phi) and the works' quadratures; the derivatives
of the flow, the impact and the actuator's power are derived in derive/sensitivity.py.
From there:

- dz*/dp by the implicit function theorem on F(z, p) = P^n(z, p) - z - (0, 0, 0, T) = 0,
  T = m / f_c the gait's period (the t component's gauge is the impact phase, so
  dF/df_c carries m / f_c^2);
- the works W = int P, W+ = int max(P, 0), W_abs = int |P| of P = u L_c_d over the
  period, and every per-gait quantity of the shared definitions built from them;
- the extrema (u_peak, lambda2_min, L_c_min, L_c_max) by the envelope theorem at their
  located time t*: dY/dp = dy/dx(t*) dx/dp(t*) + dy/dp, with dx/dp(t*) = dx/dz0 dz*/dp
  + dx/dp|z0; at an impact (the step's first instant, or its last) the time's own
  derivative dt_i/dp enters as well.

Parameters are Params fields; a kernel parameter derived from several fields (m_w =
2 m1 + m3, Section 2.1) is differentiated through its fields (DERIVED).
"""
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from . import kernel
from .descriptors import step_length
from .orbits import LONGEST_STEP, Gait, find_gait
from .params import DRIVE_DEFAULTS, Params
from .simulate import simulate

#: Kernel parameters that are functions of several Params fields: their derivative in
#: each (m_w = 2 m1 + m3, Section 2.1).
DERIVED = {"m_w": {"m1": 2.0, "m3": 1.0}}
#: Every continuous Params field the tracking drive's dynamics use, in Params' order (the
#: other drives' parameters, DRIVE_DEFAULTS, do not enter it).
PARAMETERS: tuple[str, ...] = tuple(
    f.name for f in fields(Params)
    if (f.name in kernel.SENSITIVITY_PARAMETERS and f.name not in DRIVE_DEFAULTS)
    or any(f.name in parts for parts in DERIVED.values()))
#: The per-gait quantities with gradients (the shared definitions of issue 14).
QUANTITIES = ("speed", "period", "work", "work_positive", "work_absolute", "mean_power",
              "cost_of_transport", "specific_resistance", "u_peak", "lambda2_min",
              "L_c_min", "L_c_max")
#: The extrema: (sample column of simulate(), +1 for a maximum or -1 for a minimum, the
#: kernel's quantity (kernel.drive_derivatives) or None for L_c itself, |y| if True).
EXTREMA = {"u_peak": ("u", +1, "force", True), "lambda2_min": ("lambda2", -1, "lambda2", False),
           "L_c_min": ("L_c", -1, None, False), "L_c_max": ("L_c", +1, None, False)}
#: Samples per gait to find each extremum, and per window to refine it.
GRID, WINDOW = 600, 17
#: Tolerances of the sensitivity run and of the locating runs.
TOL = 1e-12
#: The drive whose generated sensitivities are integrated (kernel.SENSITIVITY_DRIVE): the
#: tracking of Eqs (24)-(26), which both kernel modes ("tracking", "tracking_exact") run.
DRIVE = "tracking"


@dataclass(frozen=True)
class Extremum:
    """Where an extremum of the gait lies: the step (0 .. n-1), "interior" (located at
    t by a bounded minimisation), "start" (just after the step's first impact) or "end"
    (just before its last), and its time t [s]."""

    step: int
    where: str
    t: float


def _chain(names: tuple[str, ...]) -> np.ndarray:
    """d(kernel parameter)/d(field), (CRW_NS x k): the kernel's sensitivity parameters
    in the order of its columns, the fields ``names``."""
    C = np.zeros((len(kernel.SENSITIVITY_PARAMETERS), len(names)))
    for i, p in enumerate(kernel.SENSITIVITY_PARAMETERS):
        for j, name in enumerate(names):
            C[i, j] = DERIVED.get(p, {}).get(name, 1.0 if p == name else 0.0)
    return C


def _best(values: np.ndarray, sense: int) -> int:
    return int(np.argmax(sense * values))


def _refine(t: np.ndarray, y: np.ndarray, sense: int) -> float | None:
    """The extremum of y (sense +1: maximum, -1: minimum) inside the window (t[0], t[-1])
    of samples: a bounded minimisation of -sense y over the interpolating polynomial, at
    the roots of its derivative inside the window; None if the window's ends beat them
    (y is monotone there: the extremum is an impact's)."""
    poly = np.polynomial.Polynomial.fit(t, y, len(t) - 5)
    roots = poly.deriv().roots()
    inside = roots[(np.abs(roots.imag) < 1e-12 * (t[-1] - t[0])) & (roots.real > t[0])
                   & (roots.real < t[-1])].real
    if inside.size == 0:
        return None
    best = inside[_best(poly(inside), sense)]
    return float(best) if sense * poly(best) > np.max(sense * poly(t[[0, -1]])) else None


def locate_extrema(gait: Gait, exact_tracking: bool = True) -> dict[str, Extremum]:
    """Where each extremum of EXTREMA lies in the gait.

    From a dense simulate() of one period (GRID samples), the best interior sample of
    each quantity is refined on WINDOW samples of a second run (_refine) and compared
    with the values just after and just before every impact. A locator of its own, so
    that the kernel's located times (t_u_peak, ...) can take its place.

    Parameters
    ----------
    gait : Gait
        A gait of find_gait().
    exact_tracking : bool, optional
        The path of the runs (simulate's); default True, the fast one.

    Returns
    -------
    dict of str to Extremum
        For each name of EXTREMA.
    """
    x0, t0 = gait.params.state_after_impact(gait.z)
    T = gait.period
    grid = np.linspace(t0, t0 + T, GRID)
    run = simulate(gait.params, t0 + T * (1 + 1e-9), x0=x0, t0=t0, rtol=TOL, atol=TOL,
                   max_steps=gait.n, exact_tracking=exact_tracking, t_samples=grid)
    edges = np.concatenate([[t0], run.steps["t_impact"][:gait.n]])
    step_of = np.searchsorted(edges, grid, side="right") - 1
    windows = {}
    for name, (column, sense, _, absolute) in EXTREMA.items():
        y = run.sample(column)
        y = np.abs(y) if absolute else y
        # interior samples: their neighbours in the same step, away from the impacts
        inside = np.zeros(GRID, dtype=bool)
        inside[1:-1] = (step_of[:-2] == step_of[1:-1]) & (step_of[2:] == step_of[1:-1])
        i = int(np.flatnonzero(inside)[_best(y[inside], sense)])
        windows[name] = (step_of[i], np.linspace(grid[i - 1], grid[i + 1], WINDOW))
    fine = np.sort(np.concatenate([w for _, w in windows.values()]))
    run2 = simulate(gait.params, t0 + T * (1 + 1e-9), x0=x0, t0=t0, rtol=TOL, atol=TOL,
                    max_steps=gait.n, exact_tracking=exact_tracking, t_samples=fine)
    p = gait.params.kernel_array()
    impacts = [(k, where, x, t) for k in range(gait.n)
               for where, x, t in (("start", *_after(gait, run, k)),
                                   ("end", _before(run, k), float(run.steps[k]["t_impact"])))]
    located = {}
    for name, (step, window) in windows.items():
        column, sense, _, absolute = EXTREMA[name]
        y = run2.sample(column)[np.searchsorted(fine, window)]
        t_star = _refine(window, np.abs(y) if absolute else y, sense)
        candidates = [] if t_star is None else [
            (_value(p, name, *_at(run2, t_star)), Extremum(int(step), "interior", t_star))]
        candidates += [(_value(p, name, x, t), Extremum(k, where, t))
                       for k, where, x, t in impacts]
        located[name] = max(candidates, key=lambda c: sense * c[0])[1]
    return located


def _at(run: Any, t: float) -> tuple[np.ndarray, float]:
    """The state of the run nearest in its samples to t (for the candidate's value)."""
    i = int(np.argmin(np.abs(run.sample("t") - t)))
    return np.array([run.sample(c)[i] for c in ("theta1", "L_c", "theta1_d", "L_c_d")]), \
        float(run.sample("t")[i])


def _after(gait: Gait, run: Any, k: int) -> tuple[np.ndarray, float]:
    """The state just after the impact that starts step k, and its time."""
    if k == 0:
        return gait.params.state_after_impact(gait.z)
    s = run.steps[k - 1]
    x_minus = np.array([gait.params.phi + gait.params.alpha, s["L_c_impact"],
                        s["theta1_d_minus"], s["L_c_d_minus"]])
    return kernel.impact(gait.params.kernel_array(), x_minus), float(s["t_impact"])


def _before(run: Any, k: int) -> np.ndarray:
    """The state just before the impact that ends step k."""
    s = run.steps[k]
    return np.array([run.params.phi + run.params.alpha, s["L_c_impact"],
                     s["theta1_d_minus"], s["L_c_d_minus"]])


def _derivatives(p: Any, name: str, x: np.ndarray, t: float) -> tuple[float, np.ndarray,
                                                                       float, np.ndarray]:
    """y, dy/dx, dy/dt (explicit), dy/dp (kernel parameters) of the extremum's quantity."""
    _, _, quantity, absolute = EXTREMA[name]
    if quantity is None:                      # L_c itself
        return float(x[1]), np.eye(4)[1], 0.0, np.zeros(len(kernel.SENSITIVITY_PARAMETERS))
    d = kernel.drive_derivatives(p, DRIVE, quantity, x, t)
    sign = np.sign(d[0]) if absolute else 1.0
    return float(sign * d[0]), sign * d[1:5], float(sign * d[5]), sign * d[6:]


def _value(p: Any, name: str, x: np.ndarray, t: float) -> float:
    return _derivatives(p, name, x, t)[0]


@dataclass(frozen=True)
class Sensitivity:
    """A gait's sensitivities to its parameters, as gait_sensitivity() returns them.

    Attributes
    ----------
    gait : Gait
    parameters : tuple of str
        The Params fields differentiated by (k of them), the columns of every array.
    dz_dp : ndarray (4, k)
        dz*/dp of the gait's z* = (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s]).
    values : dict of str to float
        Each quantity of QUANTITIES at the gait (SI units).
    gradients : dict of str to ndarray (k,)
        d(quantity)/d(parameter) for each of QUANTITIES.
    extrema : dict of str to Extremum
        Where each extremum lies.
    exact_tracking : bool
        The path the gait is re-solved on by multiplier_gradient().
    """

    gait: Gait
    parameters: tuple[str, ...]
    dz_dp: np.ndarray
    values: dict[str, float]
    gradients: dict[str, np.ndarray]
    extrema: dict[str, Extremum]
    exact_tracking: bool

    def gradient(self, name: str) -> np.ndarray:
        """d(name)/d(parameters), (k,), for a name of QUANTITIES.

        Raises
        ------
        KeyError
            If ``name`` is not one of QUANTITIES.
        """
        if name not in self.gradients:
            raise KeyError(f"{name!r}: not a gait quantity; one of {', '.join(QUANTITIES)}")
        return self.gradients[name]

    def multiplier_gradient(self, relative_step: float = 1e-3) -> np.ndarray:
        """d|mu_max|/d(parameters), (k,): the largest Floquet multiplier modulus's
        gradient. It needs second derivatives of the return map, so it is taken by
        central differences of the exact Jacobian (the variational equations) at gaits
        re-solved by Newton at p +- h, h = relative_step max(|p|, 1e-2), each seeded
        from z* +- dz*/dp h."""
        out = np.zeros(len(self.parameters))
        for j, name in enumerate(self.parameters):
            value = getattr(self.gait.params, name)
            h = relative_step * max(abs(value), 1e-2)
            moduli = []
            for sign in (1, -1):
                params = replace(self.gait.params, **{name: value + sign * h})
                seed = self.gait.z + sign * h * self.dz_dp[:, j]
                gait = find_gait(params, self.gait.n, self.gait.m, seed,
                                 exact_tracking=self.exact_tracking)
                moduli.append(np.abs(gait.multipliers[0]))
            out[j] = (moduli[0] - moduli[1]) / (2 * h)
        return out


def _quotient(values: dict[str, float], grads: dict[str, np.ndarray], top: str,
              bottom: tuple[str, ...]) -> tuple[float, np.ndarray]:
    """top / prod(bottom) and its gradient (logarithmic derivative)."""
    value = values[top] / np.prod([values[b] for b in bottom])
    grad = value * (grads[top] / values[top] - sum(grads[b] / values[b] for b in bottom))
    return float(value), grad


def gait_sensitivity(gait: Gait, parameters: tuple[str, ...] | list[str] | None = None, *,
                     exact_tracking: bool = True) -> Sensitivity:
    """The sensitivities of an n:m gait to its parameters.

    Parameters
    ----------
    gait : Gait
        A gait of find_gait() under the tracking control (Eqs 24-26).
    parameters : sequence of str, optional
        Params fields (of PARAMETERS); default every one of PARAMETERS.
    exact_tracking : bool, optional
        The path the gait was found on, for locating its extrema and re-solving it
        (the sensitivities themselves are integrated on the general path). Default True.

    Returns
    -------
    Sensitivity

    Raises
    ------
    ValueError
        If a name of ``parameters`` is not one of PARAMETERS.
    RuntimeError
        If the sensitivity run does not complete the gait's n steps.
    """
    names = PARAMETERS if parameters is None else tuple(parameters)
    unknown = [n for n in names if n not in PARAMETERS]
    if unknown:
        raise ValueError(f"parameters {unknown}: not continuous parameters of the dynamics; "
                         f"choose from {', '.join(PARAMETERS)}")
    params, n, m = gait.params, gait.n, gait.m
    p = params.kernel_array()
    C = _chain(names)
    extrema = locate_extrema(gait, exact_tracking)
    interior = sorted({e.t for e in extrema.values() if e.where == "interior"})
    s = kernel.sensitivity(p, DRIVE, gait.z, n, TOL, TOL, LONGEST_STEP,
                           np.array(interior, dtype=float))
    if s.status != "walking":
        raise RuntimeError(f"sensitivity run from z = {list(gait.z)}: {s.status} after "
                           f"{s.n_done} of {n} impacts")

    # dz*/dp: F(z, p) = P^n(z, p) - z - (0, 0, 0, m / f_c) = 0.
    dF_dp = s.dz[:, 4:] @ C
    dT = np.array([-m / params.f_c ** 2 if name == "f_c" else 0.0 for name in names])
    dF_dp[3] -= dT
    dz_dp = -np.linalg.solve(s.dz[:, :4] - np.eye(4), dF_dp)
    total = np.vstack([dz_dp, C])           # d(z0, kernel p)/d(fields), (NC x k)

    values: dict[str, float] = {"period": gait.period}
    grads: dict[str, np.ndarray] = {"period": dT}
    for i, name in enumerate(("work", "work_positive", "work_absolute")):
        values[name] = float(s.works[i])
        grads[name] = s.dworks[i] @ total
    kp = kernel.SENSITIVITY_PARAMETERS
    values["distance"] = n * step_length(params)      # linear in L (alpha fixed)
    grads["distance"] = np.array([values["distance"] / params.L if name == "L" else 0.0
                                  for name in names])
    values["weight"] = (params.m_w + params.m_c) * params.g
    grads["weight"] = params.g * (C[kp.index("m_w")] + C[kp.index("m_c")]) \
        + (params.m_w + params.m_c) * C[kp.index("g")]
    values["speed"] = values["distance"] / values["period"]
    grads["speed"] = values["speed"] * (grads["distance"] / values["distance"]
                                        - grads["period"] / values["period"])
    values["mean_power"], grads["mean_power"] = _quotient(values, grads, "work_absolute",
                                                          ("period",))
    for name, top in (("cost_of_transport", "work_positive"),
                      ("specific_resistance", "work_absolute")):
        values[name], grads[name] = _quotient(values, grads, top, ("weight", "distance"))

    x_plus0, t0 = params.state_after_impact(gait.z)
    posture = kernel.guard_derivatives(p)[4 + len(kp):]
    start0 = np.zeros((4, 4 + len(kp)))     # the gait's first state, d/d(z0, p)
    start0[1:, :3] = np.eye(3)
    start0[0, 4:] = posture
    for name, e in extrema.items():
        if e.where == "interior":
            j = interior.index(e.t)
            x, t, dx, dt = s.x_samples[j], e.t, s.dx_samples[j], None
        elif e.where == "start" and e.step == 0:
            x, t, dx, dt = x_plus0, t0, start0, np.eye(4 + len(kp))[3]
        elif e.where == "start":
            k = e.step - 1
            x, t, dx, dt = s.x_plus[k], s.t_impact[k], s.dx_plus[k], s.dt_impact[k]
        else:
            k = e.step
            x, t, dx, dt = s.x_minus[k], s.t_impact[k], s.dx_minus[k], s.dt_impact[k]
        y, y_x, y_t, y_p = _derivatives(p, name, x, t)
        moved = y_x @ dx + (0.0 if dt is None else y_t * dt)   # envelope: y_t drops inside
        values[name] = y
        grads[name] = moved @ total + y_p @ C
    gradients = {q: np.asarray(grads[q], dtype=float) for q in QUANTITIES}
    return Sensitivity(gait, names, dz_dp, {q: values[q] for q in QUANTITIES}, gradients,
                       extrema, exact_tracking)
