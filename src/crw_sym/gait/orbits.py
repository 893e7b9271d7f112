"""Periodic gaits as fixed points of the impact-to-impact return map, and their stability.

The return map P takes z = (L_c, theta1_d, L_c_d, t) just after an impact
(theta1 = phi - alpha, Eq 21) to the same quantities just after the next
impact; the compiled kernel integrates it with its Jacobian from the variational
equations and the saltation at each impact (src/crw_sym/_c/hybrid.c): on the fast
path by default (theta1 and its sensitivities by the Taylor series of the zero
dynamics, the tracking error in closed form), or on the general path (Eq 10 closed
by Eqs 24-26, integrated whole), kept as the oracle. An n:m entrained gait, n steps in m
forcing periods, is a zero of F(z) = P^n(z) - z - (0, 0, 0, m / f_c); its
Floquet multipliers are the eigenvalues of dP^n/dz, and their product, det dP^n, is
R^(2n) exp(-K_D m / f_c) in closed form (volume_contraction, derive/volume.py).
"""
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, overload

import numpy as np
from numpy.typing import ArrayLike

from ..core import kernel, quantities
from ..core.descriptors import N_PSI, PSI_READING, psi_field, step_length
from ..core.params import Params
from ..core.simulate import drive_mode, simulate
from ..util import checks
from ..util.reprs import brief_repr

#: Longest step, impact to impact, that the return map integrates before it gives up [s]
#: (not sweep.MAX_STEP_TIME, the time budget per recorded step of a sweep run).
LONGEST_STEP = 10.0


#: The return map's coordinates, for messages.
Z = "L_c, theta1_d, L_c_d, t"


class GaitError(RuntimeError):
    """The return map could not be evaluated, or Newton's method did not converge."""


@overload
def return_map(params: Params, z: ArrayLike, n: int = 1, *, jacobian: Literal[True] = True,
               rtol: float = 1e-12, atol: float = 1e-12,
               exact_tracking: bool = True) -> tuple[np.ndarray, np.ndarray]: ...
@overload
def return_map(params: Params, z: ArrayLike, n: int = 1, *, jacobian: Literal[False],
               rtol: float = 1e-12, atol: float = 1e-12,
               exact_tracking: bool = True) -> np.ndarray: ...
def return_map(params: Params, z: ArrayLike, n: int = 1, *, jacobian: bool = True,
               rtol: float = 1e-12, atol: float = 1e-12,
               exact_tracking: bool = True) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """P^n(z), the state n impacts later, and its Jacobian.

    Parameters
    ----------
    params : Params
        The walker and its control.
    z : array_like of 4 floats
        (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s]) just after an impact.
    n : int, optional
        Impacts, >= 1; default 1.
    jacobian : bool, optional
        Also return dP^n/dz (4 x 4), from the variational equations and the saltation
        at each impact; default True.
    rtol, atol : float, optional
        Tolerances of the integrator; default 1e-12.
    exact_tracking : bool, optional
        For ``params.drive`` "tracking": the fast path (as in simulate: theta1 and its
        sensitivities by the Taylor series of the zero dynamics, the tracking error in
        closed form); False: the general path, Eq (10) whole with its 4 x 4 variational
        system, the oracle. Default True. The other drives run on the general path.

    Returns
    -------
    ndarray (4,), or (ndarray (4,), ndarray (4, 4)) with ``jacobian``
        P^n(z), and dP^n/dz.

    Raises
    ------
    TypeError
        If ``params`` is not a Params, n is not an integer, or exact_tracking is not a
        bool.
    ValueError
        If z is not 4 finite numbers, n < 1 or n above checks.limit("points").
    GaitError
        If the walker falls backward, lifts off or fails before the n-th impact, or a
        step lasts longer than LONGEST_STEP.
    """
    checks.instance("params", params, Params, "a crw_sym.Params")
    n = impacts("n", n)
    rtol, atol = checks.tolerance("rtol", rtol), checks.tolerance("atol", atol)
    mapped = return_map_of(params, checks.flag("exact_tracking", exact_tracking), rtol, atol)
    zn, J = mapped(z, n, checks.flag("jacobian", jacobian))
    return (zn, J) if jacobian else zn


def return_map_of(params: Params, exact_tracking: bool = True, rtol: float = 1e-12,
                  atol: float = 1e-12) -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """P^n as return_map computes it, its other arguments already checked: a function of
    z (checked), n and ``jacobian`` giving P^n(z) and dP^n/dz (the identity without
    ``jacobian``), the kernel's parameter array and path fixed once (Newton maps at every
    iterate). Raises ValueError and GaitError as return_map()."""
    p, mode = params.kernel_array(), drive_mode(params, True, exact_tracking)

    def mapped(z: ArrayLike, n: int, jacobian: bool = True) -> tuple[np.ndarray, np.ndarray]:
        start = checks.state("z", z, Z)
        out = kernel.return_map(p, mode, start, n, rtol, atol, LONGEST_STEP, jacobian)
        if out.status != "walking":
            reason = (f"a step longer than {LONGEST_STEP} s" if out.status == "step_too_long"
                      else out.status)
            raise GaitError(f"return map from z = ({', '.join(f'{v:.6g}' for v in start)}): "
                            f"{reason} after {out.n_done} of {n} impacts")
        return out.z, out.jacobian
    return mapped


def impacts(name: str, value: int, what: str = "impacts") -> int:
    """A count of a gait's impacts (or forcing periods): an integer >= 1, held to
    checks.limit("points") before the return map integrates them."""
    count = checks.integer(name, value, 1)
    checks.within_limit(f"{name} = {count}", count, "points", what)
    return count


def volume_contraction(params: Params, n: int, m: int) -> float:
    """|det dP^n| of an n:m gait in closed form (derive/volume.py): R^(2n) exp(-K_D m / f_c).

    The flow under tracking has divergence -K_D, the impact's Jacobian in z determinant
    R of Eq (22), and the section's measure theta1_d dt dtheta1_d makes each flow scale
    volume by exp(-K_D T) theta1_d+ / theta1_d-, which telescope over a period. R here
    is theta1_d+ / theta1_d- as the compiled impact map (Eq 16) applies it.

    Parameters
    ----------
    params : Params
        The walker and its control, with f_c > 0 [Hz].
    n, m : int
        Steps and forcing periods of the gait.

    Returns
    -------
    float
        |det dP^n|, the product of the moduli of the four Floquet multipliers.
    """
    x_minus = np.array([params.phi + params.alpha, 0.0, 1.0, 0.0])
    R = kernel.impact(params.kernel_array(), x_minus)[2]
    return R ** (2 * n) * math.exp(-params.K_D * m / params.f_c)


#: The drives whose gaits are autonomous: the flow does not depend on the time (the spring)
#: or only on the time since the last impact (the phase reset), so the period is free.
AUTONOMOUS = ("spring", "phase_reset", "fourier")


@dataclass(frozen=True)
class Gait:
    """An n:m periodic gait, or an autonomous n-step gait, as find_gait() returns it.

    Attributes
    ----------
    params : Params
        The walker and its control.
    n, m : int
        n steps in m forcing periods (m is not used by an autonomous gait).
    z : ndarray (4,)
        (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s]) just after one of its impacts
        (t = 0 for an autonomous gait).
    multipliers : ndarray (4,) or (3,) of complex
        Floquet multipliers, the eigenvalues of dP^n/dz, largest modulus first; of its
        (L_c, theta1_d, L_c_d) block for an autonomous gait (find_gait).
    residual : float
        |F(z)| at the end of Newton's method.
    iterations : int
        Newton iterations made.
    residuals : tuple of float
        |F| at every iteration.
    exact_tracking : bool
        The path it was found on: the fast one (True) or the general one.
    duration : float or None
        An autonomous gait's period, its n steps' duration as measured [s]; None for an
        n:m gait, whose period is m / f_c.
    """

    __repr__ = brief_repr

    params: Params
    n: int
    m: int
    z: np.ndarray
    multipliers: np.ndarray
    residual: float
    iterations: int
    residuals: tuple[float, ...]
    exact_tracking: bool = True
    duration: float | None = None

    @property
    def period(self) -> float:
        """Duration of the n steps [s]: m / f_c, or an autonomous gait's measured duration."""
        return self.m / self.params.f_c if self.duration is None else self.duration

    @property
    def f_w(self) -> float:
        """Mean step frequency, (n/m) f_c [Hz]."""
        return self.n / self.period

    @property
    def speed(self) -> float:
        """Mean walking speed, n step lengths per period [m/s] (core.quantities' speed)."""
        bases = {"distance": self.n * step_length(self.params), "period": self.period}
        return quantities.formed(bases)[0]["speed"]

    @property
    def stable(self) -> bool:
        """Every Floquet multiplier inside the unit circle."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    def psi(self, reading: str = PSI_READING) -> list[float]:
        """The phase differences of Section 4.1 over the gait's n steps [rad], in
        [-pi, pi), under the mid-stance ``reading`` (descriptors.MID_STANCE; default
        "vertical", the figures'): phases()."""
        return phases(self.params, self.z, self.n, self.m, reading)


def phases(params: Params, z: ArrayLike, n: int, m: int,
           reading: str = PSI_READING) -> list[float]:
    """psi of Section 4.1 [rad], in [-pi, pi), under the mid-stance ``reading``
    (descriptors.MID_STANCE) for every minimum of L_c in the n steps of the n:m gait
    through z, step by step, by simulating one period m / f_c from z (general path); its n
    steps for an autonomous gait (AUTONOMOUS), whose m is not used."""
    x0, t0 = params.state_after_impact(np.asarray(z, dtype=float))
    span = n * LONGEST_STEP if params.drive in AUTONOMOUS else m / params.f_c
    run = simulate(params, t0 + span * (1 + 1e-9), x0=x0, t0=t0, rtol=1e-12,
                   atol=1e-12, max_steps=n, exact_tracking=False)
    d = run.describe()
    return [float(d[psi_field(i + 1, reading)][k]) for k in range(len(run.steps))
            for i in range(min(d["n_tc"][k], N_PSI))]


@overload
def gait_residual(params: Params, z: ArrayLike, n: int, m: int, *,
                  jacobian: Literal[True] = True, rtol: float = 1e-12,
                  exact_tracking: bool = True) -> tuple[np.ndarray, np.ndarray]: ...
@overload
def gait_residual(params: Params, z: ArrayLike, n: int, m: int, *, jacobian: Literal[False],
                  rtol: float = 1e-12, exact_tracking: bool = True) -> np.ndarray: ...
def gait_residual(params: Params, z: ArrayLike, n: int, m: int, *, jacobian: bool = True,
                  rtol: float = 1e-12,
                  exact_tracking: bool = True) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """F(z) = P^n(z) - z - (0, 0, 0, m / f_c) [m, rad/s, m/s, s], zero at an n:m gait;
    with ``jacobian``, also dP^n/dz (dF/dz = dP^n/dz - I); on the path exact_tracking
    chooses. Raises as return_map()."""
    if jacobian:
        zn, J = return_map(params, z, n, rtol=rtol, atol=rtol, exact_tracking=exact_tracking)
    else:
        zn = return_map(params, z, n, jacobian=False, rtol=rtol, atol=rtol,
                        exact_tracking=exact_tracking)
    r = zn - np.asarray(z, dtype=float)
    r[3] -= m / params.f_c
    return (r, J) if jacobian else r


def reduce_time(params: Params, z: ArrayLike) -> np.ndarray:
    """z with its time taken modulo the forcing period 1/f_c [s] (Eq 26 depends on t only
    through sin(2 pi f_c t)), so that continuation does not drag a large t along; 0 for an
    autonomous drive (AUTONOMOUS), whose flow does not depend on it."""
    z = np.array(z, dtype=float)
    forced = params.f_c > 0 and params.drive not in AUTONOMOUS
    z[3] = z[3] % (1.0 / params.f_c) if forced else 0.0
    return z


def seed_from_simulation(params: Params, t_transient: float = 100.0) -> np.ndarray:
    """A seed z for Newton: z just after the last impact of a simulation from Eq (27)
    over ``t_transient`` seconds. Raises GaitError if it makes no impact."""
    run = simulate(params, t_transient)
    if len(run.steps) == 0:
        raise GaitError(f"no impact within {t_transient} s from Eq (27): {run.status}")
    return run.z_after_impact()


def autonomous_residual(params: Params, y: ArrayLike, n: int, *, rtol: float = 1e-12,
                        exact_tracking: bool = True) -> tuple[np.ndarray, np.ndarray, float]:
    """G(y) = Q^n(y) - y [m, rad/s, m/s], zero at an autonomous n-step gait (AUTONOMOUS
    drives), with dQ^n/dy (3 x 3) and the n steps' duration [s]: Q^n is P^n in y = (L_c,
    theta1_d, L_c_d) from t = 0, at the integrator tolerance rtol = atol. Raises as
    return_map()."""
    zn, J = return_map(params, np.append(np.asarray(y, dtype=float), 0.0), n, rtol=rtol,
                       atol=rtol, exact_tracking=exact_tracking)
    return zn[:3] - np.asarray(y, dtype=float), J[:3, :3], float(zn[3])


def find_gait(params: Params, n: int = 1, m: int = 1, seed: ArrayLike | None = None, *,
              tol: float = 1e-11, max_iter: int = 30, exact_tracking: bool = True) -> Gait:
    """The n:m gait, n steps in m forcing periods, by Newton's method on
    F(z) = P^n(z) - z - (0, 0, 0, m / f_c), with step halving when a full step does not
    reduce |F|; for an autonomous drive (AUTONOMOUS: the spring, the phase reset) the
    n-step gait of free period, by Newton on G(y) = Q^n(y) - y (autonomous_residual).

    An autonomous drive's flow depends on the time only through the time since the
    step's start, so P^n(y, t) = (Q^n(y), t + T(y)): dP^n/dz is block triangular, its
    t column (0, 0, 0, 1) and its t row (dT/dy, 1). Its eigenvalues are those of the
    3 x 3 block dQ^n/dy and a 1, the neutral shift along the orbit in time: the gait's
    3 Floquet multipliers are those of dQ^n/dy, and the fixed point lies in y alone, its
    period T(y) measured (Gait.duration).

    Parameters
    ----------
    params : Params
        The walker and its drive; a tracking drive needs f_c > 0 [Hz].
    n, m : int, optional
        Steps and forcing periods, >= 1; default 1:1 (m is not used by an autonomous
        drive).
    seed : array_like of 4 floats, optional
        z = (L_c [m], theta1_d [rad/s], L_c_d [m/s], t [s]) to start Newton from (t is
        not used by an autonomous drive); default seed_from_simulation(params).
    tol : float, optional
        |F| at which Newton stops; default 1e-11.
    max_iter : int, optional
        Newton iterations allowed; default 30.
    exact_tracking : bool, optional
        The return map on the fast path; False: on the general path. Default True. The
        other drives run on the general path.

    Returns
    -------
    Gait
        With 3 multipliers and its measured ``duration`` for an autonomous drive.

    Raises
    ------
    TypeError
        If params is not a Params, n, m or max_iter is not an integer, tol not a real
        number or exact_tracking not a bool.
    ValueError
        If f_c <= 0 for the tracking drive, n, m or max_iter < 1 (max_iter < 0) or above
        checks.limit("points"), tol not finite and > 0, or seed not 4 finite numbers.
    GaitError
        If the return map fails or Newton does not converge, with the |F| history.
    """
    checks.instance("params", params, Params, "a crw_sym.Params")
    autonomous = params.drive in AUTONOMOUS
    if not autonomous and not params.f_c > 0:
        raise ValueError(f"f_c = {params.f_c!r}: must be > 0 for an entrained gait")
    n, m = impacts("n", n), impacts("m", m, "forcing periods")
    tol = checks.real("tol", tol, 0.0, low_open=True)
    max_iter = checks.integer("max_iter", max_iter, 0)
    checks.within_limit(f"max_iter = {max_iter}", max_iter, "points", "Newton's iterations")
    exact_tracking = checks.flag("exact_tracking", exact_tracking)
    z = reduce_time(params, seed_from_simulation(params) if seed is None
                    else checks.state("seed", seed, Z))

    mapped = return_map_of(params, exact_tracking)      # at gait_residual's tolerance

    def F(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """F of gait_residual, or G of autonomous_residual, at the iterate u."""
        zn, J = mapped(np.append(u, 0.0) if autonomous else u, n)
        if autonomous:
            durations[0] = float(zn[3])
            return zn[:3] - u, J[:3, :3]
        r = zn - u
        r[3] -= m / params.f_c
        return r, J

    u = z[:3] if autonomous else z
    history: list[float] = []
    durations = [0.0]           # an autonomous gait's period at the last F evaluated
    try:
        r, J = F(u)
        for it in range(max_iter + 1):
            history.append(float(np.linalg.norm(r)))
            if history[-1] < tol:
                multipliers = np.linalg.eigvals(J)
                duration = durations[0] if autonomous else None
                return Gait(params, n, m, np.append(u, 0.0) if autonomous else u,
                            multipliers[np.argsort(-np.abs(multipliers))], history[-1], it,
                            tuple(history), exact_tracking, duration)
            du = np.linalg.solve(J - np.eye(len(u)), -r)
            for _ in range(20):
                try:
                    r_new, J_new = F(u + du)
                except GaitError:
                    r_new = None
                if r_new is not None and np.linalg.norm(r_new) < history[-1]:
                    break
                du = du / 2
            else:
                raise GaitError("no step along the Newton direction reduces |F|")
            u, r, J = u + du, r_new, J_new
    except (GaitError, np.linalg.LinAlgError) as e:
        kind = f"autonomous {n}-step" if autonomous else f"{n}:{m}"
        raise GaitError(f"Newton for the {kind} gait at f_c = {params.f_c:g} Hz, m_c = "
                        f"{params.m_c:g} kg failed after {len(history)} evaluations "
                        f"(|F| {_norms(history)}): {e}") from None
    raise GaitError(f"Newton for the {n}:{m} gait did not converge in {max_iter} iterations "
                    f"(|F| {_norms(history)})")


def _norms(history: list) -> str:
    """The last residual norms of a Newton history, briefly ("none" before the first)."""
    return ", ".join(f"{float(r):.1e}" for r in history[-3:]) or "none"
