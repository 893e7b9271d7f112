"""Periodic gaits as fixed points of the impact-to-impact return map, and their stability.

The return map P takes z = (L_c, theta1_d, L_c_d, t) just after an impact
(theta1 = phi - alpha, Eq 21) to the same quantities just after the next
impact; the compiled kernel integrates it on the general path (Eq 10 closed by
Eqs 24-26) with its Jacobian from the variational equations and the saltation
at each impact (src/crw_sym/_c/orbit.c). An n:m entrained gait, n steps in m
forcing periods, is a zero of F(z) = P^n(z) - z - (0, 0, 0, m / f_c); its
Floquet multipliers are the eigenvalues of dP^n/dz.
"""
from dataclasses import dataclass

import numpy as np

from ._kernel import ffi, lib
from .descriptors import N_PSI, describe, step_length
from .params import Params
from .simulate import STATUS, simulate

#: Longest step, impact to impact, that the return map integrates before it gives up [s]
#: (not sweep.MAX_STEP_TIME, the time budget per recorded step of a sweep run).
LONGEST_STEP = 10.0


class GaitError(RuntimeError):
    """The return map could not be evaluated, or Newton's method did not converge."""


def return_map(params, z, n=1, *, jacobian=True, rtol=1e-12, atol=1e-12):
    """P^n(z) and, with ``jacobian``, dP^n/dz (4 x 4). Raises GaitError if the walker
    falls backward, lifts off or fails before the n-th impact."""
    if not isinstance(params, Params):
        raise TypeError(f"params must be a crw_sym.Params, got {type(params).__name__}")
    z = np.asarray(z, dtype=float)
    if z.shape != (4,) or not np.all(np.isfinite(z)):
        raise ValueError(f"z = {z!r}: must be 4 finite numbers (L_c, theta1_d, L_c_d, t)")
    if int(n) < 1:
        raise ValueError(f"n = {n!r}: must be >= 1")
    out = ffi.new("crw_map_t *")
    lib.crw_return_map(params.kernel_array(), ffi.new("double[4]", list(z)), int(n), rtol, atol,
                       LONGEST_STEP, int(bool(jacobian)), out)
    if out.status != lib.CRW_T_END:
        reason = STATUS[out.status]
        if out.status == lib.CRW_STEP_TIME:
            reason = f"a step longer than {LONGEST_STEP} s"
        raise GaitError(f"return map from z = {list(z)}: {reason} after {out.n_done} of {n} "
                        "impacts")
    z_n = np.array(list(out.z))
    return (z_n, np.array(list(out.jac)).reshape(4, 4)) if jacobian else z_n


@dataclass(frozen=True)
class Gait:
    """An n:m periodic gait: ``z`` the state just after one of its impacts."""

    params: Params
    n: int
    m: int
    z: np.ndarray
    multipliers: np.ndarray
    residual: float
    iterations: int
    residuals: tuple

    @property
    def period(self):
        """Duration of the n steps, m / f_c [s]."""
        return self.m / self.params.f_c

    @property
    def f_w(self):
        """Mean step frequency, (n/m) f_c [Hz]."""
        return self.n / self.period

    @property
    def speed(self):
        """Mean walking speed, n step lengths per period [m/s]."""
        return self.n * step_length(self.params) / self.period

    @property
    def stable(self):
        """Every Floquet multiplier inside the unit circle."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    def psi(self):
        """The phase differences of Section 4.1 over the gait's n steps."""
        return phases(self.params, self.z, self.n, self.m)


def phases(params, z, n, m):
    """psi of Section 4.1 for every minimum of L_c in the n steps of the n:m gait
    through z, step by step, by simulating one period m / f_c from z (general path)."""
    x0 = [params.phi - params.alpha, *z[:3]]
    run = simulate(params, z[3] + m / params.f_c * (1 + 1e-9), x0=x0, t0=z[3], rtol=1e-12,
                   atol=1e-12, max_steps=n, exact_tracking=False)
    d = describe(run)
    return [float(d[f"psi_{i + 1}"][k]) for k in range(len(run.steps))
            for i in range(min(d["n_tc"][k], N_PSI))]


def gait_residual(params, z, n, m, *, jacobian=True, rtol=1e-12):
    """F(z) = P^n(z) - z - (0, 0, 0, m / f_c), zero at an n:m gait; with ``jacobian``,
    also dP^n/dz (dF/dz = dP^n/dz - I)."""
    out = return_map(params, z, n, jacobian=jacobian, rtol=rtol, atol=rtol)
    zn, J = out if jacobian else (out, None)
    r = zn - np.asarray(z, dtype=float)
    r[3] -= m / params.f_c
    return (r, J) if jacobian else r


def reduce_time(params, z):
    """z with its time taken modulo the forcing period 1/f_c (Eq 26 depends on t only
    through sin(2 pi f_c t)), so that continuation does not drag a large t along."""
    z = np.array(z, dtype=float)
    z[3] = z[3] % (1.0 / params.f_c) if params.f_c > 0 else 0.0
    return z


def seed_from_simulation(params, t_transient=100.0):
    """A seed z for Newton: the state just after the last impact of a simulation
    from Eq (27) over ``t_transient`` seconds."""
    run = simulate(params, t_transient)
    if len(run.steps) == 0:
        raise GaitError(f"no impact within {t_transient} s from Eq (27): {run.status}")
    s = run.steps[-1]
    return np.array([s["L_c_impact"], s["theta1_d_plus"], s["L_c_d_plus"], s["t_impact"]])


def find_gait(params, n=1, m=1, seed=None, *, tol=1e-11, max_iter=30):
    """The n:m gait near ``seed`` (default: seed_from_simulation) by Newton's method
    on F(z) = P^n(z) - z - (0, 0, 0, m / f_c), with step halving when a full step
    does not reduce |F|. Raises GaitError with the residual history if it fails."""
    if not params.f_c > 0:
        raise ValueError(f"f_c = {params.f_c!r}: must be > 0 for an entrained gait")
    for name, v in (("n", n), ("m", m)):
        if int(v) < 1:
            raise ValueError(f"{name} = {v!r}: must be >= 1")
    z = reduce_time(params, seed_from_simulation(params) if seed is None else seed)

    def F(z):
        return gait_residual(params, z, n, m)

    history = []
    try:
        r, J = F(z)
        for it in range(max_iter + 1):
            history.append(float(np.linalg.norm(r)))
            if history[-1] < tol:
                multipliers = np.linalg.eigvals(J)
                return Gait(params, n, m, z, multipliers[np.argsort(-np.abs(multipliers))],
                            history[-1], it, tuple(history))
            dz = np.linalg.solve(J - np.eye(4), -r)
            for _ in range(20):
                try:
                    r_new, J_new = F(z + dz)
                except GaitError:
                    r_new = None
                if r_new is not None and np.linalg.norm(r_new) < history[-1]:
                    break
                dz = dz / 2
            else:
                raise GaitError("no step along the Newton direction reduces |F|")
            z, r, J = z + dz, r_new, J_new
    except (GaitError, np.linalg.LinAlgError) as e:
        raise GaitError(f"Newton for the {n}:{m} gait at {params} failed after "
                        f"{len(history)} evaluations: {e}; |F| history {history}") from None
    raise GaitError(f"Newton for the {n}:{m} gait did not converge in {max_iter} iterations; "
                    f"|F| history {history}")
