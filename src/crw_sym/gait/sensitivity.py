"""Parameter sensitivities of a gait: dz*/dp and the gradients of its efficiency and
constraint quantities.

The kernel (crw_sensitivity, src/crw_sym/_c/sensitivity.h: crw_run's loop, its events and its
tally, on an augmented plant) integrates n steps of the general path from the gait's z* with
the forward variational equations in z0 and in every continuous kernel parameter, the
saltation at every impact (the guard and the post-impact posture of Eq 21 depend on phi)
and the works' quadratures; the derivatives of the flow, the impact and the actuator's
power are derived in derive/sensitivity.py.
From there:

- dz*/dp by the implicit function theorem on F(z, p) = P^n(z, p) - z - (0, 0, 0, T) = 0,
  T = m / f_c the gait's period (the t component's gauge is the impact phase, so
  dF/df_c carries m / f_c^2); for an autonomous gait (the spring-damper, the phase reset)
  on G(y, p) = Q^n(y, p) - y = 0 in y = (L_c, theta1_d, L_c_d) with t = 0, and its free
  period T = t_n with dT/dp from the time row;
- the works W = int P, W+ = int max(P, 0), W_abs = int |P| of P = u L_c_d over the
  period, the period, the distance, the masses, g and sin(phi), and from these bases
  every other per-gait quantity and its gradient by core.quantities' formulas, gravity's
  work over a period being M g d sin(phi) and the impacts' loss W_g + W
  (quantities.PERIODIC);
- the extrema (u_peak, lambda2_min, L_c_min, L_c_max) by the envelope theorem at the
  kernel's located time t* (the step records' t_u_peak, ...): dY/dp = dy/dx(t*)
  dx/dp(t*) + dy/dp, with dx/dp(t*) = dx/dz0 dz*/dp + dx/dp|z0; at an impact (the step's
  first instant, or its last) the time's own derivative dt_i/dp enters as well, and for
  the phase reset, whose drive's time is t - t_r, so does -dt_r/dp of the step's start.

Parameters are Params fields; a kernel parameter derived from several fields (m_w =
2 m1 + m3, Section 2.1) is differentiated through its fields (DERIVED).
"""
from dataclasses import dataclass, fields
from functools import cached_property
from typing import Any

import numpy as np

from ..core import kernel, quantities
from ..core.descriptors import step_length
from ..core.params import Params
from ..core.simulate import simulate
from ..util import checks
from ..util.differences import derivative
from ..util.reprs import brief_repr
from .orbits import LONGEST_STEP, Gait, GaitError, return_map_of

#: Kernel parameters that are functions of several Params fields: their derivative in
#: each (m_w = 2 m1 + m3, Section 2.1).
DERIVED = {"m_w": {"m1": 2.0, "m3": 1.0}}


def _fields_of(kernel_names: tuple[str, ...]) -> tuple[str, ...]:
    """The Params fields, in Params' order, that are the kernel parameters ``kernel_names``
    or enter one of them (DERIVED)."""
    return tuple(f.name for f in fields(Params)
                 if f.name in kernel_names
                 or any(f.name in DERIVED.get(q, {}) for q in kernel_names))


#: Every continuous Params field of the dynamics: the parameters gait_sensitivity accepts.
PARAMETERS: tuple[str, ...] = _fields_of(kernel.SENSITIVITY_PARAMETERS)
#: Per drive, the continuous Params fields its dynamics read (kernel.SENSITIVITY_READS,
#: derived): gait_sensitivity's default parameters. A parameter of PARAMETERS that the
#: drive does not read has zero gradients.
DRIVE_PARAMETERS: dict[str, tuple[str, ...]] = {
    drive: _fields_of(names) for drive, names in kernel.SENSITIVITY_READS.items()}
#: The per-gait quantities with gradients (core.quantities.GAIT).
QUANTITIES = quantities.GAIT
#: The extrema: (the step record's field of its located time, +1 for a maximum or -1 for
#: a minimum, the kernel's quantity (kernel.drive_derivatives) or None for L_c itself,
#: |y| if True).
EXTREMA = {"u_peak": ("t_u_peak", +1, "force", True),
           "lambda2_min": ("t_lambda2_min", -1, "lambda2", False),
           "L_c_min": ("t_L_c_min", -1, None, False), "L_c_max": ("t_L_c_max", +1, None, False)}
#: Tolerances of the sensitivity run and of the locating run.
TOL = 1e-12
#: The relative step of the Jacobian's differences along the branch, by path
#: (exact_tracking): the fast path's Jacobians are closed forms, exact to about 1e-13; the
#: general path's carry the integrator's error, about 1e-10, and need a longer step.
JACOBIAN_STEP = {True: 1e-6, False: 1e-4}


@dataclass(frozen=True)
class Extremum:
    """Where an extremum of the gait lies: the step (0 .. n-1), "interior" (at the
    kernel's located time t), "start" (just after the step's first impact) or "end"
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


def locate_extrema(gait: Gait, exact_tracking: bool = True) -> dict[str, Extremum]:
    """Where each extremum of EXTREMA lies in the gait: the kernel's located times of the
    step records (t_u_peak, t_lambda2_min, t_L_c_min, t_L_c_max) of one simulate() run
    over the gait's n steps, in the step of the best value; "start" when the time is the
    step's first instant (just after its impact), "end" when it is the impact ending it.

    Parameters
    ----------
    gait : Gait
        A gait of find_gait().
    exact_tracking : bool, optional
        The path of the run (simulate's); default True, the fast one.

    Returns
    -------
    dict of str to Extremum
        For each name of EXTREMA.
    """
    x0, t0 = gait.params.state_after_impact(gait.z)
    span = gait.n * LONGEST_STEP if gait.duration is not None else gait.period
    run = simulate(gait.params, t0 + span * (1 + 1e-9), x0=x0, t0=t0, rtol=TOL, atol=TOL,
                   max_steps=gait.n, exact_tracking=exact_tracking, efficiency=True)
    steps = run.steps[:gait.n]
    located = {}
    for name, (field, sense, _, _) in EXTREMA.items():
        k = int(np.argmax(sense * steps[name]))
        t, first, last = (float(steps[k][f]) for f in (field, "t_start", "t_impact"))
        where = "start" if t == first else "end" if t >= last - 1e-12 else "interior"
        located[name] = Extremum(k, where, t)
    return located


def _derivatives(p: Any, drive: str, name: str, x: np.ndarray,
                 tau: float) -> tuple[float, np.ndarray, float, np.ndarray]:
    """y, dy/dx, dy/dt (explicit), dy/dp (kernel parameters) of the extremum's quantity at
    the drive's time tau."""
    _, _, quantity, absolute = EXTREMA[name]
    if quantity is None:                      # L_c itself
        return float(x[1]), np.eye(4)[1], 0.0, np.zeros(len(kernel.SENSITIVITY_PARAMETERS))
    d = kernel.drive_derivatives(p, drive, quantity, x, tau)
    sign = np.sign(d[0]) if absolute else 1.0
    return float(sign * d[0]), sign * d[1:5], float(sign * d[5]), sign * d[6:]


@dataclass(frozen=True)
class Sensitivity:
    """A gait's sensitivities to its parameters, as gait_sensitivity() returns them.

    Attributes
    ----------
    gait : Gait
    parameters : tuple of str
        The Params fields differentiated by (k of them), the columns of every array.
    dz_dp : ndarray (4, k)
        dz*/dp of the gait's z* = (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s]); for an
        autonomous gait (orbits.AUTONOMOUS) the t row is 0, the gauge t = 0 of its z*.
    values : dict of str to float
        Each quantity of QUANTITIES at the gait (SI units).
    gradients : dict of str to ndarray (k,)
        d(quantity)/d(parameter) for each of QUANTITIES.
    extrema : dict of str to Extremum
        Where each extremum lies.
    exact_tracking : bool
        The path of the exact Jacobians of jacobian_derivatives().
    """

    __repr__ = brief_repr

    gait: Gait
    parameters: tuple[str, ...]
    dz_dp: np.ndarray
    values: dict[str, float]
    gradients: dict[str, np.ndarray]
    extrema: dict[str, Extremum]
    exact_tracking: bool

    def gradient(self, name: str) -> dict[str, float]:
        """d(name)/d(p) for a name of QUANTITIES, keyed by parameter (``parameters``), in
        the quantity's unit per the parameter's (Params.RANGES); ``gradients[name]`` is
        the same as an array in the order of ``parameters``.

        Raises
        ------
        KeyError
            If ``name`` is not one of QUANTITIES.
        """
        if name not in self.gradients:
            raise KeyError(f"{name!r}: not a gait quantity; one of {', '.join(QUANTITIES)}")
        return dict(zip(self.parameters, map(float, self.gradients[name])))

    @cached_property
    def jacobians(self) -> tuple[np.ndarray, np.ndarray]:
        """jacobian_derivatives() at the step of its path (JACOBIAN_STEP), computed once."""
        return self.jacobian_derivatives(JACOBIAN_STEP[self.exact_tracking])

    def jacobian_derivatives(self, relative_step: float) -> tuple[np.ndarray, np.ndarray]:
        """The gait's return-map Jacobian A = dP^n/dz (4 x 4; dQ^n/dy, 3 x 3, for an
        autonomous gait) and its total derivative along the branch in each parameter,
        dA/dp_j = A_z dz*/dp_j + A_p_j, (k, d, d).

        The variational equations give A exactly at any (z, p); its derivative along
        the branch direction (dz*/dp_j, e_j) is the central difference of exact
        Jacobians over a step scaled so that the state moves by about ``relative_step``
        of max(|p_j|, 1e-2) times the direction's length (dz*/dp grows as 1/(1 - mu)
        towards a fold, so a fixed step would cross it). A step that would leave
        Params.RANGES is taken one-sided, on the side that stays inside."""
        gait = self.gait
        autonomous = gait.duration is not None
        d = 3 if autonomous else 4

        def A(z, params):
            """dP^n/dz at (z, params), of gait_residual; dQ^n/dy of autonomous_residual."""
            J = return_map_of(params, self.exact_tracking)(
                np.append(z[:3], 0.0) if autonomous else z, gait.n)[1]
            return J[:3, :3] if autonomous else J

        def dA(j, name):
            """dA/dp_j along the branch direction (dz*/dp_j, e_j), scaled by size."""
            value = getattr(gait.params, name)
            size = max(abs(value), 1e-2)
            dz = self.dz_dp[:, j] * size
            h = relative_step / max(1.0, float(np.linalg.norm(dz[:d])))
            return derivative(
                lambda t: A(gait.z + t * dz, gait.params.with_value(name, value + t * size)),
                h, lambda t: gait.params.admits(name, value + t * size), A0, name, value,
                scale=size)

        A0 = A(gait.z, gait.params)
        out = np.zeros((len(self.parameters), d, d))
        for j, name in enumerate(self.parameters):
            out[j] = dA(j, name)
        return A0, out

    def multiplier_gradients(self) -> tuple[np.ndarray, np.ndarray]:
        """The Floquet multipliers mu_i (the gait's, largest modulus first) and
        dmu_i/dp (complex, (d, k)) by first-order eigenvalue perturbation,
        dmu_i = w_i^H dA v_i / (w_i^H v_i), with v_i, w_i the right and left eigenvectors
        of A and dA of jacobian_derivatives."""
        A, dA = self.jacobians
        mu, V = np.linalg.eig(A)
        order = np.argsort(-np.abs(mu))
        mu, V = mu[order], V[:, order]
        W = np.linalg.inv(V).conj().T             # rows of V^-1: the left eigenvectors
        out = np.array([[W[:, i].conj() @ dA[j] @ V[:, i] / (W[:, i].conj() @ V[:, i])
                         for j in range(len(self.parameters))] for i in range(len(mu))])
        return mu, out

    def multiplier_gradient(self) -> np.ndarray:
        """d|mu_max|/d(parameters), (k,): the largest Floquet multiplier modulus's
        gradient, d|mu| = Re(conj(mu) dmu) / |mu| (multiplier_gradients)."""
        mu, dmu = self.multiplier_gradients()
        return np.real(np.conj(mu[0]) * dmu[0]) / abs(mu[0])

    def fold_test(self) -> tuple[float, np.ndarray]:
        """The fold's test function D = (-1)^d det(A - I) = prod_i (1 - mu_i) and its
        gradient dD/dp = D tr((A - I)^-1 dA/dp), (k,). D > 0 on a stable gait and
        vanishes where a multiplier reaches +1, the fold (saddle-node) at which the
        gait ceases to exist; D changes sign across it, onto the unstable branch. Near
        the fold D ~ sqrt(distance), so D / (2 |grad D|) is the distance to it to first
        order (design.problem)."""
        A, dA = self.jacobians
        M = np.eye(len(A)) - A
        D = float(np.linalg.det(M))
        # D tr(M^-1 dM) = tr(adj(M) dM): finite at the fold, where M^-1 is not
        adj = D * np.linalg.inv(M)
        return D, np.array([-float(np.trace(adj @ dA[j])) for j in range(len(dA))])


def _fixed_point(s: Any, gait: Gait, names: tuple[str, ...],
                 C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """dz*/dp (4 x k) and dT/dp (k) by the implicit function theorem. An n:m gait:
    F(z, p) = P^n(z, p) - z - (0, 0, 0, T) = 0, T = m / f_c. An autonomous gait: G(y, p) =
    Q^n(y, p) - y = 0 in y = (L_c, theta1_d, L_c_d) from t = 0 (its 3 x 3 block), its t
    row 0, and T = t_n, so dT/dp = dt_n/dy dy*/dp + dt_n/dp."""
    dF_dp = s.dz[:, 4:] @ C
    if gait.duration is None:
        dT = np.array([-gait.m / gait.params.f_c ** 2 if name == "f_c" else 0.0
                       for name in names])
        dF_dp[3] -= dT
        return -np.linalg.solve(s.dz[:, :4] - np.eye(4), dF_dp), dT
    dy_dp = -np.linalg.solve(s.dz[:3, :3] - np.eye(3), dF_dp[:3])
    return np.vstack([dy_dp, np.zeros(len(names))]), s.dz[3, :3] @ dy_dp + dF_dp[3]


def gait_sensitivity(gait: Gait, parameters: tuple[str, ...] | list[str] | None = None, *,
                     exact_tracking: bool = True) -> Sensitivity:
    """The sensitivities of a gait to its parameters: an n:m gait of the tracking drive
    (Eqs 24-26), or an autonomous n-step gait (the spring-damper, the phase reset) of free
    period.

    Parameters
    ----------
    gait : Gait
        A gait of find_gait().
    parameters : sequence of str, optional
        Params fields (of PARAMETERS); default those the gait's drive reads,
        DRIVE_PARAMETERS[gait.params.drive]. A field the drive does not read has zero
        gradients.
    exact_tracking : bool, optional
        The path the gait was found on, for locating its extrema and re-solving it
        (the sensitivities themselves are integrated on the general path). Default True.

    Returns
    -------
    Sensitivity

    Raises
    ------
    TypeError
        If ``gait`` is not a Gait or ``parameters`` is one str.
    ValueError
        If a name of ``parameters`` is not one of PARAMETERS.
    GaitError
        If the sensitivity run (on the general path) does not complete the gait's n steps:
        a gait at its edge, where lambda2 grazes 0 or theta1 grazes phi - alpha, can end
        there on one path and not on the other.
    """
    checks.instance("gait", gait, Gait, "a crw_sym.Gait (find_gait's)")
    if isinstance(parameters, str):
        raise TypeError(f"parameters = {parameters!r}: must be a sequence of names, "
                        f"e.g. ({parameters!r},)")
    params, n = gait.params, gait.n
    drive = params.drive
    names = (DRIVE_PARAMETERS[drive] if parameters is None else
             tuple(checks.collected("parameters", parameters, "names")))
    unknown = [name for name in names if name not in PARAMETERS]
    if unknown:
        raise ValueError(f"parameters {unknown}: not continuous parameters of the dynamics; "
                         f"choose from {', '.join(PARAMETERS)}")
    p = params.kernel_array()
    C = _chain(names)
    extrema = locate_extrema(gait, exact_tracking)
    interior = sorted({e.t for e in extrema.values() if e.where == "interior"})
    s = kernel.sensitivity(p, drive, gait.z, n, TOL, TOL, LONGEST_STEP,
                           np.array(interior, dtype=float))
    if s.status != "walking":
        raise GaitError(f"sensitivity run from z = ({', '.join(f'{v:.6g}' for v in gait.z)}): "
                        f"{s.status} after {s.n_done} of {n} impacts")
    dz_dp, dT = _fixed_point(s, gait, names, C)
    total = np.vstack([dz_dp, C])           # d(z0, kernel p)/d(fields), (NC x k)

    # the bases of core.quantities, whose formulas make the rest (over a period:
    # gravity's work and the impacts' losses too, quantities.PERIODIC)
    kp = kernel.SENSITIVITY_PARAMETERS
    values: dict[str, float] = {"period": gait.period, "distance": n * step_length(params),
                                "m_w": params.m_w, "m_c": params.m_c, "g": params.g,
                                "sin_phi": np.sin(params.phi)}
    grads: dict[str, np.ndarray] = {
        "period": dT,
        "distance": np.array([values["distance"] / params.L if name == "L" else 0.0
                              for name in names]),      # linear in L (alpha fixed)
        **{name: C[kp.index(name)] for name in ("m_w", "m_c", "g")},
        "sin_phi": np.cos(params.phi) * C[kp.index("phi")]}
    for i, name in enumerate(("work", "work_positive", "work_absolute")):
        values[name] = float(s.works[i])
        grads[name] = s.dworks[i] @ total

    x_plus0, t0 = params.state_after_impact(gait.z)
    posture = kernel.guard_derivatives(p)[4 + len(kp):]
    nc = 4 + len(kp)
    start0 = np.zeros((4, nc))              # the gait's first state, d/d(z0, p)
    start0[1:, :3] = np.eye(3)
    start0[0, 4:] = posture
    resets = drive in kernel.SENSITIVITY_RESETS
    for name, e in extrema.items():
        # the step's start (its drive's time 0 if the drive resets) and its d/d(z0, p)
        t_r, dt_r = (t0, np.eye(nc)[3]) if e.step == 0 else \
            (s.t_impact[e.step - 1], s.dt_impact[e.step - 1])
        if not resets:
            t_r, dt_r = 0.0, np.zeros(nc)
        if e.where == "interior":
            j = interior.index(e.t)
            x, t, dx, dt = s.x_samples[j], e.t, s.dx_samples[j], np.zeros(nc)
        elif e.where == "start" and e.step == 0:
            x, t, dx, dt = x_plus0, t0, start0, np.eye(nc)[3]
        elif e.where == "start":
            k = e.step - 1
            x, t, dx, dt = s.x_plus[k], s.t_impact[k], s.dx_plus[k], s.dt_impact[k]
        else:
            k = e.step
            x, t, dx, dt = s.x_minus[k], s.t_impact[k], s.dx_minus[k], s.dt_impact[k]
        y, y_x, y_t, y_p = _derivatives(p, drive, name, x, t - t_r)
        # envelope: inside a step t* does not move, but the drive's time t* - t_r may
        moved = y_x @ dx + y_t * (dt - dt_r)
        values[name] = y
        grads[name] = moved @ total + y_p @ C
    values, formed = quantities.formed(values, grads, periodic=True)
    assert formed is not None           # given gradients, formed gives them back
    gradients = {q: np.asarray(formed[q], dtype=float) for q in QUANTITIES}
    return Sensitivity(gait, names, dz_dp, {q: float(values[q]) for q in QUANTITIES},
                       gradients, extrema, exact_tracking)
