"""Pseudo-arclength continuation of a periodic gait in one parameter, with its bifurcations.

The branch is the curve F(z, lam) = P^n(z; lam) - z - (0, 0, 0, m / f_c) = 0 in
(z, lam). dF/dz comes from the variational equations (orbits.return_map);
dF/dlam, one column, by central differences. Each step predicts along the unit
tangent and corrects by Newton on F = 0 with the arclength condition. Along the
branch the Floquet multipliers (eigenvalues of dP^n/dz) give the stability and
the bifurcations, located by bisection of the step between two points where a
test function changes sign:

- fold: a real multiplier through +1 (det(dP^n - I) changes sign);
- period doubling: a real multiplier through -1 (det(dP^n + I) changes sign);
- Neimark-Sacker (torus): a complex pair through the unit circle.

A branch also ends where the gait stops existing as a walking gait (the map
reports falling backward or lift-off, lambda2 <= 0, for every step tried), at
the ``stop`` value, or when it closes on its first point (an isola).
"""
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..core.descriptors import PSI_READING
from ..core.params import Params
from ..core.schema import Z_NAMES
from ..io.results import save
from ..util import checks
from ..util.differences import derivative
from ..util.progress import Progress
from ..util.reprs import brief_repr
from .orbits import (
    AUTONOMOUS,
    Gait,
    GaitError,
    autonomous_residual,
    gait_residual,
    phases,
    reduce_time,
    return_map,
)

#: Points of a branch at most, by default.
MAX_POINTS = 200


#: Parameters a branch may be continued in (k, c, L_0: the spring-damper drive's; phase_0:
#: the phase reset's).
CONTINUABLE = ("f_c", "phi", "m_c", "A_m", "k", "c", "L_0", "phase_0")


@dataclass
class BranchPoint:
    """One corrected point: the parameter value, z, the multipliers, its type
    ("regular", "fold", "period_doubling", "neimark_sacker", or "end: <reason>"), and
    psi of Section 4.1 at the gait's first minimum of L_c [rad] in [-pi, pi) under
    the vertical reading of mid-stance (descriptors.PSI_READING) once with_phases has
    computed it (NaN before, and where the gait has no minimum of L_c)."""

    __repr__ = brief_repr

    value: float
    z: np.ndarray
    multipliers: np.ndarray
    kind: str = "regular"
    psi: float = float("nan")

    @property
    def stable(self):
        return bool(np.max(np.abs(self.multipliers)) < 1.0)


@dataclass
class Branch:
    """The points of one continued n:m gait, in the order they were found."""

    __repr__ = brief_repr

    parameter: str
    n: int
    m: int
    points: list = field(default_factory=list)

    def bifurcations(self):
        """The points that are not regular: bifurcations and the end of the branch."""
        return [p for p in self.points if p.kind != "regular"]


def _tests(mu):
    """Test functions whose sign changes mark the three bifurcations, and the number
    of complex pairs (the torus test compares like with like only)."""
    mu = np.asarray(mu)
    fold = float(np.real(np.prod(mu - 1.0)))        # det(dP - I)
    pd = float(np.real(np.prod(mu + 1.0)))          # det(dP + I)
    pairs = mu[(mu.imag > 1e-9) & (np.abs(mu) > 1e-3)]
    ns = float(np.prod(np.abs(pairs) - 1.0)) if len(pairs) else 1.0
    return np.array([fold, pd, ns]), len(pairs)


class _System:
    def __init__(self, params, parameter, n, m, rtol):
        if parameter not in CONTINUABLE:
            raise ValueError(f"parameter = {parameter!r}: must be one of {CONTINUABLE}")
        self.params, self.parameter, self.n, self.m, self.rtol = params, parameter, n, m, rtol

    def at(self, lam):
        return self.params.with_value(self.parameter, float(lam))

    @property
    def autonomous(self):
        return self.params.drive in AUTONOMOUS

    def period(self, lam):
        """What z's time is defined modulo: the forcing period, or 1 s for an autonomous
        gait (whose time is held at 0)."""
        return 1.0 if self.autonomous else 1.0 / self.at(lam).f_c

    def _residual(self, z, lam):
        """F and the matrix whose eigenvalues are the multipliers: for an autonomous gait
        G(y) = Q^n(y) - y (orbits.autonomous_residual) and the time z[3] held at 0, with
        dQ^n/dy (3 x 3); otherwise F of orbits.gait_residual with dP^n/dz."""
        if not self.autonomous:
            return gait_residual(self.at(lam), z, self.n, self.m, rtol=self.rtol)
        g, J3, _ = autonomous_residual(self.at(lam), z[:3], self.n, rtol=self.rtol)
        return np.r_[g, z[3]], J3

    def F(self, u, jacobian=True):
        """F and, with ``jacobian``, [dF/dz | dF/dlam] (4 x 5) and the multipliers' matrix
        (dP^n/dz, or dQ^n/dy for an autonomous gait) at u = (z, lam)."""
        z, lam = u[:4], u[4]
        if not jacobian:
            return self._value(z, lam)
        r, J = self._residual(z, lam)
        DFz = J - np.eye(4) if not self.autonomous else np.block(
            [[J - np.eye(3), np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]])
        return r, np.column_stack((DFz, self._dF_dlam(z, lam, r))), J

    def _dF_dlam(self, z, lam, r):
        """dF/dlam: the central difference over lam +- h, or the one-sided one from
        ``r`` = F(z, lam) on the side Params admits where the other leaves its RANGES (a
        branch started at a range's end: k = 0 of the tracking drive, say)."""
        h = 1e-6 * max(1.0, abs(lam))
        return derivative(lambda t: self._value(z, lam + t), h,
                          lambda t: self.params.admits(self.parameter, lam + t), r,
                          self.parameter, lam)

    def _value(self, z, lam):
        """F alone at (z, lam)."""
        if self.autonomous:
            return self._residual(z, lam)[0]
        return gait_residual(self.at(lam), z, self.n, self.m, jacobian=False, rtol=self.rtol)


def tangent(DF, previous=None):
    """Unit null vector of the k x (k + 1) Jacobian ``DF``, oriented along ``previous``:
    the predictor direction of pseudo-arclength continuation."""
    v = np.linalg.svd(DF)[2][-1]
    if previous is not None and np.dot(v, previous) < 0:
        v = -v
    return v


def correct(residual, u_pred, v, tol, max_iter=8):
    """The pseudo-arclength corrector: Newton on [g(u) = 0, v.(u - u_pred) = 0] (without
    ``v``, the minimum-norm Newton step of the underdetermined g(u) = 0).

    Parameters
    ----------
    residual : callable
        u -> (g, Dg, *extra): k residuals and their k x (k + 1) Jacobian.
    u_pred : ndarray
        The predicted point.
    v : ndarray or None
        The unit tangent the correction is orthogonal to.
    tol : float
        Converged when the Newton step and the residual are below ``tol`` and
        100 ``tol``.
    max_iter : int
        Newton iterations at most.

    Returns
    -------
    (ndarray, int, tuple)
        The point, the iterations taken and ``residual`` at it.

    Raises
    ------
    GaitError
        No convergence in ``max_iter`` iterations.
    """
    u = u_pred.copy()
    at = residual(u)
    for it in range(1, max_iter + 1):
        g, Dg = at[0], at[1]
        if v is None:
            du = np.linalg.lstsq(Dg, -g, rcond=None)[0]
        else:
            du = np.linalg.solve(np.vstack((Dg, v)), -np.append(g, np.dot(v, u - u_pred)))
        u = u + du
        at = residual(u)
        if np.linalg.norm(du) < tol and np.linalg.norm(at[0]) < 100 * tol:
            return u, it, at
    raise GaitError(f"corrector did not converge in {max_iter} iterations")


def branch_size(max_points: int) -> int:
    """``max_points`` of a branch: an integer >= 2 within checks.limit("points")."""
    max_points = checks.integer("max_points", max_points, 2)
    checks.within_limit(f"max_points = {max_points}", max_points, "points", "the branch")
    return max_points


def continue_gait(gait: Gait, parameter: str, *, stop: float, h: float = 0.01,
                  h_min: float = 1e-6, h_max: float = 0.05, max_points: int = MAX_POINTS,
                  tol: float = 1e-10, rtol: float = 1e-12, progress=None) -> Branch:
    """Follow ``gait`` in ``parameter`` towards ``stop`` by pseudo-arclength continuation.

    The branch may turn back at folds; it ends at ``stop``, after ``max_points``, where
    the gait ceases to exist, or where it closes on its first point.

    Parameters
    ----------
    gait : orbits.Gait
        The n:m gait to start from, or an autonomous gait (the spring-damper and
        phase-reset drives: orbits.AUTONOMOUS), followed in y = z[:3] with its time held
        at 0 and its 3 multipliers (continue_with_doublings' switch at a period doubling
        is for n:m gaits only).
    parameter : str
        One of CONTINUABLE (f_c [Hz], phi [rad], m_c [kg], A_m [m], k [N/m], c [N s/m],
        L_0 [m], phase_0 [rad]).
    stop : float
        The value to continue towards, in the parameter's unit.
    h, h_min, h_max : float
        First, smallest and largest arclength step (in (z, parameter) units).
    max_points : int
        Points at most (>= 2).
    tol : float
        Newton tolerance of the corrector.
    rtol : float
        Integrator tolerance of the return map.
    progress : Progress, optional
        Updated once per point.

    Returns
    -------
    Branch
        Every point in order, the bifurcations located and marked, the last point's
        kind saying why the branch ended when it ended early.

    Raises
    ------
    TypeError
        A gait that is not a Gait, a setting of the wrong kind.
    ValueError
        A parameter not in CONTINUABLE, bad step settings (each finite and > 0, h_min <= h
        <= h_max), a tolerance out of range, or a stop that is not finite.
    """
    checks.instance("gait", gait, Gait, "a crw_sym.Gait (find_gait's)")
    h, h_min, h_max = (checks.real(name, v, 0.0, low_open=True)
                       for name, v in (("h", h), ("h_min", h_min), ("h_max", h_max)))
    if not h_min <= h <= h_max:
        raise ValueError(f"h = {h!r}: must satisfy 0 < h_min = {h_min!r} <= h <= "
                         f"h_max = {h_max!r}")
    max_points = branch_size(max_points)
    checks.real("stop", stop)
    tol, rtol = checks.real("tol", tol, 0.0, low_open=True), checks.tolerance("rtol", rtol)
    checks.instance("progress", progress, (Progress, type(None)), "a Progress or None")
    system = _System(gait.params, parameter, gait.n, gait.m, rtol)
    lam0 = getattr(gait.params, parameter)
    direction = np.sign(stop - lam0) or 1.0
    u = u_start = np.r_[gait.z, lam0]
    _, DF, J = system.F(u)
    v = tangent(DF, np.r_[np.zeros(4), direction])
    branch = Branch(parameter, gait.n, gait.m)
    branch.points.append(BranchPoint(lam0, gait.z.copy(), np.linalg.eigvals(J)))
    while len(branch.points) < max_points:
        if (u[4] - stop) * direction >= 0:
            break
        try:
            u_new, its, (_, DF_new, J_new) = correct(system.F, u + h * v, v, tol)
        except (GaitError, np.linalg.LinAlgError, ValueError) as e:     # ValueError: a
            # parameter predicted outside its range (Params refuses it)
            if h / 2 < h_min:
                branch.points[-1].kind = f"end: {e}"
                break
            h /= 2
            continue
        mu_new = np.linalg.eigvals(J_new)
        (t_old, pairs_old), (t_new, pairs_new) = (_tests(branch.points[-1].multipliers),
                                                  _tests(mu_new))
        for kind, i in (("fold", 0), ("period_doubling", 1), ("neimark_sacker", 2)):
            if i == 2 and pairs_old != pairs_new:
                continue
            if np.sign(t_old[i]) != np.sign(t_new[i]) and t_old[i] != 0:
                found = _locate(system, u, v, h, i, kind, tol)
                branch.points.append(found or BranchPoint(
                    u_new[4], u_new[:4].copy(), mu_new, kind + " (not refined)"))
        v = tangent(DF_new, v)
        u_prev = u
        u = np.r_[reduce_time(system.at(u_new[4]), u_new[:4]), u_new[4]]
        branch.points.append(BranchPoint(u[4], u[:4].copy(), mu_new))
        if progress:
            progress.update()
        if len(branch.points) > 10 and _near_segment(u_start, u_prev, u, 0.1 * h + 1e-6,
                                                    system.period(u[4])):
            branch.points[-1].kind = "end: the branch closed on its first point (an isola)"
            break
        h = min(h_max, h * 1.5) if its <= 3 else max(h_min, h / 2)
    return branch


def _near_segment(point, a, b, distance, period):
    """Whether ``point`` lies within ``distance`` of the segment from a to b, their
    times (component 3) taken to the copies nearest b's (they are defined modulo the
    forcing ``period``)."""
    a, point = a.copy(), point.copy()
    for q in (a, point):
        q[3] -= period * round((q[3] - b[3]) / period)
    ab = b - a
    s = np.clip(np.dot(point - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
    return np.linalg.norm(a + s * ab - point) < distance


def _locate(system, u, v, h, i, kind, tol, iterations=30):
    """Bisect the predictor length in (0, h) from u along v for a sign change of test
    function i; the point found carries the bifurcation's ``kind`` (None if the
    corrector fails before any bisection step)."""
    lo, hi = 0.0, h
    t_lo = _tests(np.linalg.eigvals(system.F(u)[2]))[0][i]
    best = None
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        try:
            u_mid, _, (_, _, J) = correct(system.F, u + mid * v, v, tol)
        except (GaitError, np.linalg.LinAlgError, ValueError):
            break
        t_mid = _tests(np.linalg.eigvals(J))[0][i]
        best = (u_mid, J)
        if np.sign(t_mid) == np.sign(t_lo):
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-9:
            break
    if best is None:
        return None
    u_b, J = best
    return BranchPoint(u_b[4], u_b[:4].copy(), np.linalg.eigvals(J), kind)


def with_phases(branch: Branch, base: Params) -> Branch:
    """Fill in psi of every point of ``branch`` (continued from the parameters ``base``):
    psi of the gait's first minimum of L_c (orbits.phases, one period simulated), so
    that what the bifurcation figure draws is computed once, here, and saved with the
    branch. Returns ``branch``."""
    for q in branch.points:
        try:
            psi = phases(replace(base, **{branch.parameter: q.value}), q.z, branch.n,
                         branch.m)
        except ValueError:      # a branch's last point where the rear tip lifts off: no start
            psi = []
        q.psi = psi[0] if psi else float("nan")
    return branch


def save_branch(branch: Branch, base: Params, path) -> Path:
    """Write ``branch`` (continued from the parameters ``base``) as a saved result
    (results.save, kind "branch"): table ``points``, one row per point with its parameter
    value, z = (L_c, theta1_d, L_c_d, t) [m, rad/s, m/s, s], type, stability, psi_vertical
    [rad] (with_phases) and the Floquet multipliers (mu<k>_re, mu<k>_im).

    Returns
    -------
    Path
        ``path``.
    """
    points = branch.points
    columns = {"value": [q.value for q in points],
               **{name: [q.z[k] for q in points] for k, name in enumerate(Z_NAMES)},
               "kind": [q.kind for q in points], "stable": [q.stable for q in points],
               f"psi_{PSI_READING}": [q.psi for q in points]}
    for k in range(len(points[0].multipliers) if points else 0):
        columns[f"mu{k}_re"] = [q.multipliers[k].real for q in points]
        columns[f"mu{k}_im"] = [q.multipliers[k].imag for q in points]
    return save(path, "branch", base, {"points": columns}, parameter=branch.parameter,
                n=branch.n, m=branch.m)


@dataclass
class Continued:
    """One branch of ``continue_with_doublings``: the gait it starts from, how many
    doublings deep it is, the branch, and why a switch at one of its period doublings
    found no doubled gait."""

    __repr__ = brief_repr

    start: Gait
    depth: int
    branch: Branch
    no_switch: list = field(default_factory=list)


@contextmanager
def progress_bar(total: int, label: str, enabled: bool = True):
    """A Progress of ``total`` points (None if not ``enabled``), closed on leaving, as a
    continuation may end before its last point."""
    bar = Progress(total, label, unit="points") if enabled else None
    try:
        yield bar
    finally:
        if bar:
            bar.close()


def continue_with_doublings(gait: Gait, parameter: str, *, stop: float,
                            max_points: int = MAX_POINTS, depth: int = 0,
                            progress: bool = True) -> list[Continued]:
    """Continue ``gait`` in ``parameter`` towards ``stop`` and, at each period doubling,
    the doubled gait born there, ``depth`` doublings deep (each doubling once).

    Parameters
    ----------
    gait : orbits.Gait
        The n:m gait to start from.
    parameter : str
        One of CONTINUABLE.
    stop : float
        The value every branch is continued towards.
    max_points : int
        Points per branch at most.
    depth : int
        Doublings to follow (0: the first branch only).
    progress : bool
        A progress bar per branch on stderr.

    Returns
    -------
    list of Continued
        The first branch, then the doubled ones in the order they were found.

    Raises
    ------
    ValueError
        A parameter not in CONTINUABLE, bad continuation settings, a stop that is not
        finite or a depth < 0.
    """
    checks.instance("gait", gait, Gait, "a crw_sym.Gait (find_gait's)")
    checks.integer("depth", depth, 0)
    checks.real("stop", stop)
    max_points = branch_size(max_points)
    todo, done, switched = [(gait, 0)], [], set()
    while todo:
        start, level = todo.pop(0)
        with progress_bar(max_points, f"{start.n}:{start.m} gait in {parameter}",
                          progress) as bar:
            branch = continue_gait(start, parameter, stop=stop, max_points=max_points,
                                   progress=bar)
        item = Continued(start, level, with_phases(branch, gait.params))
        done.append(item)
        for q in branch.bifurcations():
            key = (start.n, round(q.value, 6))
            if q.kind == "period_doubling" and level < depth and key not in switched:
                switched.add(key)
                try:
                    todo.append((switch_at_period_doubling(q, gait.params, parameter,
                                                           start.n, start.m), level + 1))
                except GaitError as e:
                    item.no_switch.append(str(e))
    return done


def switch_at_period_doubling(point: BranchPoint, params: Params, parameter: str, n: int,
                              m: int, *, tol: float = 1e-10, rtol: float = 1e-12,
                              offsets=(1e-3, 3e-3, 1e-2, 3e-2)) -> Gait:
    """The 2n:2m gait born at the period doubling ``point`` of an n:m branch in
    ``parameter`` (continued from ``params``). The doubled branch leaves the point
    along the eigenvector w of the multiplier -1: Newton on P^{2n} with the
    condition w.(z - z_pd) = offset picks it, and not the n:m branch (also a
    fixed point of P^{2n}).

    Parameters
    ----------
    point : BranchPoint
        A point of kind "period_doubling".
    params : Params
        The parameters the branch was continued from.
    parameter : str
        The branch's parameter, one of CONTINUABLE.
    n, m : int
        The branch's steps and forcing periods.
    tol, rtol : float
        Newton and integrator tolerances.
    offsets : sequence of float
        Distances along w tried in turn, each on both sides.

    Returns
    -------
    orbits.Gait
        The 2n:2m gait.

    Raises
    ------
    GaitError
        No 2n:2m gait at any offset.
    """
    system = _System(params, parameter, 2 * n, 2 * m, rtol)
    _, J = return_map(system.at(point.value), point.z, n, rtol=rtol, atol=rtol)
    mu, vecs = np.linalg.eig(J)
    w = np.real(vecs[:, np.argmin(np.abs(mu + 1.0))])
    v = np.r_[w / np.linalg.norm(w), 0.0]
    u_pd = np.r_[point.z, point.value]
    for offset in offsets:
        for sign in (1.0, -1.0):
            try:
                u, _, (_, _, J2) = correct(system.F, u_pd + sign * offset * v, v, tol)
            except (GaitError, np.linalg.LinAlgError, ValueError):
                continue
            p = system.at(u[4])
            if np.linalg.norm(gait_residual(p, u[:4], n, m, jacobian=False, rtol=rtol)) > 1e-6:
                mu2 = np.linalg.eigvals(J2)
                residual = float(np.linalg.norm(system.F(u, jacobian=False)))
                return Gait(p, 2 * n, 2 * m, reduce_time(p, u[:4]), mu2[np.argsort(-np.abs(mu2))],
                            residual, 0, (residual,))
    raise GaitError(f"no {2 * n}:{2 * m} gait found near the period doubling at "
                    f"{parameter} = {point.value}")
