"""The design method the paper aims for: the wobbling mass's parameters that
make the best gait, under the machine's limits.

``optimize`` finds the gait (orbits.find_gait) over a coarse brute-force grid of the
varied parameters through the sweep engine's executors (grid), starts SLSQP
(scipy.optimize) on scaled variables from the best few feasible grid points, with the
exact gradients of crw_sym.gait.sensitivity, and returns the best of the local optima with
its active constraints and their Lagrange multipliers (kkt) and whether the
optimal gait attracts (reach). ``pareto`` (crw_sym.design.front) builds on it.

Every constraint is written g >= 0 (problem.CONSTRAINTS). A Lagrange multiplier
lambda_i >= 0 is what one more unit of the limit i buys: the objective improves (speed
rises, a cost falls) by lambda_i per unit the limit is relaxed, in the objective's unit
per the limit's unit (m/s per N of force limit, for instance).
"""
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

from ..core.efficiency import Efficiency
from ..core.params import Params
from ..gait.orbits import Gait, GaitError
from ..util import checks
from ..util.executors import run_batches
from ..util.progress import Progress
from ..util.reprs import brief_repr
from . import edge, fold, kkt, reach
from .grid import Grid, Point, axes_of, evaluate, grid_search
from .problem import CONSTRAINTS, Constraints, Problem, problem

#: Grid points of the coarse search per varied parameter, by default.
GRID = 7

#: The share of the objective's gradient (Optimum.kkt_residual) above which the active
#: constraints do not explain an optimum: it lies on the edge of the gait's existence,
#: which its report names (edge). The reports hold every optimum to it: a KKT point to
#: 1e-6, or the edge named.
EDGE = 1e-6

#: Feasible grid points that start a local optimisation.
STARTS = 3

#: Steps of a progress bar after the local searches: the fold's polish, and the KKT
#: conditions with the reach.
FINISH = 2

#: A new gait off the prediction by more than BRANCH times the predicted step (plus
#: BRANCH_FLOOR, in the units of z) is taken for another branch.
BRANCH = 0.5
BRANCH_FLOOR = 1e-6

#: The trust region of a local optimisation: its first half-width and least half-width
#: in the scaled variables, and its rounds at most.
BOX = 0.125
BOX_MIN = 1.0 / 512
ROUNDS = 24
#: An end of a local optimisation this close to its box's edge (scaled) lies on it: the
#: scaling's rounding moves a clipped end by about 1e-16 either way.
EDGE_ROUNDING = 1e-9

#: SLSQP's iterations per round, and its tolerance on the scaled objective.
MAX_ITER = 40
FTOL = 1e-10


class NoFeasibleDesign(GaitError):
    """No point of the search meets the constraints; ``closest`` is the grid point that
    comes nearest (the least total violation of the scaled constraints), or None when
    no gait was found at all."""

    def __init__(self, message: str, grid: Grid, closest: Point | None):
        super().__init__(message)
        self.grid, self.closest = grid, closest


@dataclass(frozen=True)
class Local:
    """One local optimisation: where it started and ended, its objective and whether
    the end meets every constraint."""

    __repr__ = brief_repr

    start: dict[str, float]
    x: dict[str, float]
    value: float
    feasible: bool
    iterations: int
    message: str


@dataclass(frozen=True)
class Optimum:
    """The answer of ``optimize``.

    Attributes
    ----------
    objective : str
        The objective's name (problem.OBJECTIVES).
    value : float
        Its value at the optimum, in its unit (problem.OBJECTIVES).
    x : dict of str to float
        The optimal values of the varied parameters, in their units (Params.RANGES).
    params : Params
        ``base`` with ``x``.
    gait : Gait
        The optimal gait: z, multipliers.
    efficiency : Efficiency
        Its efficiency.
    constraints : dict of str to float
        Every constraint's g >= 0, in its unit (problem.CONSTRAINTS), bounds
        (``bound:NAME:low`` / ``bound:NAME:high``) included.
    active : tuple of str
        The constraints that bind at the optimum.
    multipliers : dict of str to float
        The Lagrange multiplier of each active constraint: the objective's improvement
        per unit the limit is relaxed (units: ``multiplier_units``).
    multiplier_units : dict of str to str
        Their units.
    kkt_residual : float
        |grad f - sum lambda_i grad g_i| / |grad f| over the active set (0 when the
        active set explains the gradient exactly).
    edge : str
        Where the active constraints leave more than EDGE of the gradient unexplained,
        the status that ends the gait just beyond the optimum (edge: "lift_off",
        "fell_backward", ...; at "lift_off" the lambda2 constraint counts as binding, its
        multiplier included); else "".
    reached_from_eq27 : bool
        The run from Eq (27) (Params.initial_state) settles on this gait.
    basin_fraction : float
        The share of reach.N_BASIN perturbed starts around the gait that settle
        on it.
    locals : tuple of Local
        Every local optimisation, in the order of its start.
    grid : Grid
        The coarse search.
    problem : Problem
        The problem solved (objective, bounds, constraints, gait, base).
    """

    __repr__ = brief_repr

    objective: str
    value: float
    x: dict[str, float]
    params: Params
    gait: Gait
    efficiency: Efficiency
    constraints: dict[str, float]
    active: tuple[str, ...]
    multipliers: dict[str, float]
    multiplier_units: dict[str, str]
    kkt_residual: float
    edge: str
    reached_from_eq27: bool
    basin_fraction: float
    locals: tuple[Local, ...]
    grid: Grid
    problem: Problem

    @property
    def at_edge(self) -> bool:
        """The active constraints leave more than EDGE of the objective's gradient
        unexplained (kkt_residual): the optimum lies where the gait ceases to exist (its
        return map fails just beyond, e.g. by a grazing of a guard, which is no smooth
        constraint), found to the trust region's least size."""
        return self.kkt_residual > EDGE


def optimize(objective: str, vary: Mapping[str, tuple[float, float]], *,
             constraints: Constraints | Mapping[str, float] | None = None,
             gait: int | tuple[int, int] = (1, 1), base: Params | None = None,
             grid: int | Sequence[int] | Grid = GRID, starts: int = STARTS,
             warm: "Optimum | None" = None, workers: int | None = None, executor=None,
             progress: bool = False) -> Optimum:
    """The best gait over ``vary`` under ``constraints``.

    Parameters
    ----------
    objective : str
        "speed" (maximised) [m/s], or "cost_of_transport", "specific_resistance",
        "total_cost_of_transport" (minimised) [dimensionless] (crw_sym.core.efficiency).
    vary : dict of str to (float, float)
        The varied parameters (names of Params.RANGES) and their bounds (low, high),
        low < high, in the parameter's unit and within its range.
    constraints : Constraints or dict, optional
        The limits (problem.Constraints: rho, lambda2_margin [N], u_max [N],
        rail [m], speed_min [m/s], cost_max); default: stable (rho = 1) and nothing else.
    gait : (int, int) or int, optional
        (n, m): the n:m gait of the tracking drive; n: an n-step autonomous gait (the
        spring and phase-reset drives). Default (1, 1).
    base : Params, optional
        The walker; the varied parameters are replaced. Default Table 1.
    grid : int, sequence of int, or Grid, optional
        Points per varied parameter of the coarse search (one for all, or one each), or
        a search already made by grid.grid_search over the same ``vary``.
        Default GRID.
    starts : int, optional
        Grid points that start a local optimisation, >= 1; default STARTS.
    warm : Optimum, optional
        The optimum of a neighbouring problem (another limit, over the same ``vary``),
        started from first: the answer is then at least as good as it wherever it is
        feasible. Where this problem only loosens limits that do not bind at ``warm``, a
        KKT point of its own (relaxes), ``warm`` is the answer (kept), the search not
        made again.
    workers : int, optional
        Threads; default every core. The answer does not depend on it.
    executor : concurrent.futures.Executor, optional
        Instead of the threads: e.g. a dask.distributed client's executor.
    progress : bool, optional
        Progress bars on stderr.

    Returns
    -------
    Optimum

    Raises
    ------
    ValueError
        An unknown objective, parameter or constraint, bounds outside Params.RANGES or
        low >= high, a grid of the wrong size: naming the thing, its value and what is
        allowed.
    NoFeasibleDesign
        No point of the search meets the constraints (with the closest one).
    """
    prob = problem(objective, vary, constraints, gait, Params() if base is None else base)
    starts = checks.integer("starts", starts, 1)
    checks.instance("warm", warm, (Optimum, type(None)), "an Optimum or None")
    checks.instance("progress", progress, (bool, np.bool_, Progress), "True, False or a Progress")
    bar: bool | Progress = progress
    if progress is True:            # one bar: the grid's gaits, the local searches, the end
        points = 0 if isinstance(grid, Grid) else int(np.prod([len(a) for a in axes_of(
            prob.bounds, GRID if grid is None else grid)]))
        bar = Progress(points + int(starts) + (warm is not None) + FINISH, "optimize",
                       unit="steps")
    found = grid if isinstance(grid, Grid) else grid_search(
        prob.base, prob.bounds, prob.gait, grid, workers=workers, executor=executor,
        progress=bar)
    spans = tuple((float(a[0]), float(a[-1])) for a in found.axes)
    if found.names != prob.names or spans != tuple(b for _, b in prob.bounds):
        raise ValueError(f"grid: searched over {dict(zip(found.names, spans))}, not vary = "
                         f"{dict(prob.bounds)}")
    held = kept(prob, warm, found) if warm is not None and relaxes(prob, warm) else None
    if held is not None:
        if isinstance(bar, Progress):
            bar.update(int(starts) + 1 + FINISH)
        return held
    first = [] if warm is None else warm_start(prob, warm)
    chosen = first + starting_points(prob, found, starts)
    if isinstance(bar, Progress):
        bar.update(int(starts) + len(first) - len(chosen))     # starts the grid lacks
    return solve(prob, found, chosen, workers=workers, executor=executor, progress=bar)


def relaxes(prob: Problem, optimum: Optimum) -> bool:
    """``prob`` is ``optimum``'s problem with limits that do not bind at it loosened (or
    kept), and ``optimum`` a KKT point of it (no edge): every point feasible there is
    feasible here, and near ``optimum`` the two have the same constraints in force."""
    old = optimum.problem
    if optimum.at_edge or optimum.edge or replace(prob, constraints=old.constraints) != old:
        return False
    for name, (_, sign, limit) in CONSTRAINTS.items():
        was, now = getattr(old.constraints, limit), getattr(prob.constraints, limit)
        if now != was and (sign * (now - was) > 0 or name in optimum.active):
            return False
    return True


def kept(prob: Problem, optimum: Optimum, found: Grid) -> "Optimum | None":
    """``optimum`` as the optimum of ``prob``, which relaxes its problem (relaxes): its
    gait found again from its z with its gradients, still a KKT point to EDGE with the
    same active set (the loosened limits inactive, the multipliers unchanged: grad f =
    sum lambda_i grad g_i over the same g_i); its reach, the gait's, kept. The search of
    its problem started every point that is feasible here too and none led further; what
    only the loosened limits admit lies beyond limits that did not bind, so the search is
    not made again. None when the gait is lost or the conditions no longer hold."""
    q = evaluate(prob.base, prob.names, list(optimum.x.values()), prob.gait, optimum.gait.z,
                 sensitivity=True)
    if q.gait is None or q.efficiency is None or not prob.feasible(q):
        return None
    conditions = kkt.multipliers(prob, q)
    if conditions.residual > EDGE or set(conditions.active) != set(optimum.active):
        return None
    return replace(optimum, value=prob.value(q.quantities), x=prob.x_dict(q.x),
                   params=q.params, gait=q.gait, efficiency=q.efficiency,
                   constraints=prob.all_constraints(q), active=conditions.active,
                   multipliers=conditions.multipliers, multiplier_units=conditions.units,
                   kkt_residual=conditions.residual, grid=found, problem=prob)


def infeasible(prob: Problem, found: Grid, looser: NoFeasibleDesign) -> NoFeasibleDesign:
    """``prob``'s NoFeasibleDesign over the search ``found``, implied by ``looser``'s, of a
    problem whose feasible set contains ``prob``'s (looser limits, fewer margins): what
    ``solve`` would raise, the closest grid point to feasibility under ``prob``'s
    constraints (the first in grid order of the least violation, or None with no gait)."""
    points = [q for q in found.points if q.gait is not None]
    closest = min(points, key=prob.violation) if points else None
    return NoFeasibleDesign(f"no feasible gait under {prob.constraints.record()}, as under "
                            f"looser constraints: {looser}", found, closest)


def warm_start(prob: Problem, optimum: Optimum) -> list[Point]:
    """``optimum`` (of a neighbouring problem) as a start of ``prob``: its point with the
    gait found again from its z, or none if it is lost."""
    if tuple(optimum.x) != prob.names:
        raise ValueError(f"warm: an optimum over {tuple(optimum.x)}, not vary = {prob.names}")
    q = evaluate(prob.base, prob.names, list(optimum.x.values()), prob.gait, optimum.gait.z)
    return [q] if q.gait is not None else []


def starting_points(prob: Problem, found: Grid, starts: int = STARTS) -> list[Point]:
    """The best ``starts`` feasible points by objective (ties by grid order), or, when
    none is feasible, the ``starts`` closest to feasibility."""
    starts = checks.integer("starts", starts, 1)
    points = [q for q in found.points if q.gait is not None]
    feasible = [q for q in points if prob.feasible(q)]
    if feasible:
        return sorted(feasible, key=lambda q: prob.minimised(q.quantities))[:starts]
    return sorted(points, key=lambda q: prob.violation(q))[:starts]


def solve(prob: Problem, found: Grid, starts: Sequence[Point], *, workers=None,
          executor=None, progress: "bool | Progress" = False) -> Optimum:
    """SLSQP from each of ``starts`` (on the executor, one task each), the best feasible
    end (ties by the order of ``starts``) with its KKT multipliers and reach. Raises
    NoFeasibleDesign when no end is feasible."""
    bar = progress if isinstance(progress, Progress) else \
        Progress(len(starts) + FINISH, "local optima", unit="steps") if progress else None
    if not starts:
        if bar is not None:
            bar.update(FINISH)
        raise NoFeasibleDesign(f"no gait found at any of the {len(found.points)} grid points "
                               f"over {dict(prob.bounds)}", found, None)
    ends: dict[int, tuple[Local, Point]] = {}
    for done in run_batches(_local_batch, list(enumerate(starts)), (prob,), workers=workers,
                            executor=executor, batch_size=1):
        ends.update(done)
        if bar is not None:
            bar.update(len(done))
    ordered = [ends[i] for i in range(len(starts))]
    good = [(local, point) for local, point in ordered if local.feasible]
    if not good:
        if bar is not None:
            bar.update(FINISH)
        closest = min(starts, key=lambda q: prob.violation(q))
        raise NoFeasibleDesign(
            f"no feasible gait: {len(starts)} local optimisations from the grid over "
            f"{dict(prob.bounds)} end outside the constraints {prob.constraints.record()}; "
            f"closest grid point {prob.x_dict(closest.x)} violates by "
            f"{prob.violation(closest):.3g} (scaled)", found, closest)
    local, best = min(good, key=lambda lp: prob.minimised(lp[1].quantities))
    best = fold.polish(prob, best)
    if bar is not None:
        bar.update(1)
    found_optimum = _optimum(prob, best, tuple(lo for lo, _ in ordered), found, workers)
    if bar is not None:
        bar.update(1)
    return found_optimum


def _local_batch(batch, prob: Problem) -> dict[int, tuple[Local, Point]]:
    return {i: local(prob, start) for i, start in batch}


def local(prob: Problem, start: Point) -> tuple[Local, Point]:
    """SLSQP from the grid point ``start`` on the scaled variables s = (x - low) / (high
    - low) in [0, 1], with exact gradients, inside a box of half-width ``r`` about the
    current point (a trust region: the edge of a gait's existence is no constraint SLSQP
    can see, so steps are kept short). Each gait solve is seeded along the last gait's
    tangent; a failed solve is answered as infeasible, so that the line search
    backtracks. An end better than the current point (feasible and lower, or nearer
    feasibility) is taken and the box doubled if the end lies on its edge; otherwise the
    box is halved. It stops when an end lies inside its box, or the box is below
    BOX_MIN."""
    track = _Track(prob, start)
    here = track.point(prob.scaled(start.x))
    if here.gait is None:           # the start's gait lost when found again with gradients
        return Local(prob.x_dict(start.x), prob.x_dict(start.x), prob.value(start.quantities),
                     False, 0, f"the start's gait is lost: {here.error}"), start
    r, iterations, message = BOX, 0, "box below its least size"
    for _ in range(ROUNDS):
        s = prob.scaled(here.x)
        lo, hi = np.maximum(s - r, 0.0), np.minimum(s + r, 1.0)
        result = _slsqp(track, s, lo, hi)
        iterations += int(result.nit)
        end = track.point(np.clip(result.x, lo, hi))
        if result.success and np.allclose(prob.scaled(end.x), s, rtol=0.0, atol=1e-12):
            message = str(result.message)       # converged where it started
            break
        if not _better(prob, end, here):
            r /= 2
            if r < BOX_MIN:
                break
            continue
        here = end
        s_end = prob.scaled(end.x)      # on the box's edge to rounding: not inside
        inside = np.all(((s_end > lo + EDGE_ROUNDING) | (lo == 0.0))
                        & ((s_end < hi - EDGE_ROUNDING) | (hi == 1.0)))
        if inside and result.success:
            message = str(result.message)
            break
        r = min(2 * r, 0.5)
    feasible = prob.feasible(here)
    return Local(prob.x_dict(start.x), prob.x_dict(here.x), prob.value(here.quantities),
                 feasible, iterations, message), here


def _slsqp(track, s, lo, hi):
    from scipy.optimize import minimize  # type: ignore[import-untyped]
    return minimize(track.objective, s, jac=True, method="SLSQP", bounds=list(zip(lo, hi)),
                    constraints=[{"type": "ineq", "fun": track.constraints,
                                  "jac": track.jacobian}],
                    options={"maxiter": MAX_ITER, "ftol": FTOL})


def _better(prob: Problem, new: Point, old: Point) -> bool:
    """``new`` has a gait and is feasible with a lower minimised objective than ``old``,
    or nearer feasibility than an infeasible ``old``."""
    if new.gait is None:
        return False
    if prob.feasible(old):
        return prob.feasible(new) and \
            prob.minimised(new.quantities) < prob.minimised(old.quantities)
    return prob.violation(new) < prob.violation(old)


class _Track:
    """The objective and constraints of one local optimisation at scaled points, each
    point evaluated once (gait, efficiency, sensitivities), seeded by the last gait found
    and its tangent dz/dx; a gait that lands farther than BRANCH times the predicted
    step from the prediction is another branch, and counts as no gait."""

    def __init__(self, prob: Problem, start: Point):
        self.prob, self.last = prob, start
        self.size = abs(prob.value(start.quantities)) or 1.0
        self.cache: dict[bytes, Point] = {}

    def point(self, s: np.ndarray) -> Point:
        key = np.asarray(s, dtype=float).tobytes()
        if key not in self.cache:
            x = self.prob.unscaled(s)
            last = self.last
            assert last.gait is not None            # the track's points all have a gait
            step = last.dz_dx @ (x - last.x) if last.dz_dx is not None else np.zeros(4)
            q = evaluate(self.prob.base, self.prob.names, x, self.prob.gait, last.gait.z + step,
                         sensitivity=True)
            if q.gait is not None and not on_branch(q.gait.z, last.gait.z, step):
                q = replace(q, gait=None, error="Newton left the branch of the last gait")
            elif q.gait is not None and q.quantities["fold_test"] <= 0 \
                    < last.quantities["fold_test"]:
                # across the fold onto the unstable gait of the same branch: near the fold
                # the two lie within the branch test's reach of each other
                q = replace(q, gait=None, error="Newton crossed the fold to the unstable gait")
            if q.gait is not None:
                self.last = q
            self.cache[key] = q
        return self.cache[key]

    def objective(self, s):
        q = self.point(s)
        return self.prob.scaled_objective(q if q.gait is not None else self.last, self.size)

    def constraints(self, s):
        q = self.point(s)
        if q.gait is None:
            return self._lost(s)[0]
        return self.prob.scaled_constraints(q)[0]

    def jacobian(self, s):
        q = self.point(s)
        if q.gait is None:
            return self._lost(s)[1]
        return self.prob.scaled_constraints(q)[1]

    def _lost(self, s):
        """No gait at s: every constraint negative, growing with the distance from the
        last gait found, and pointing back to it."""
        back = np.asarray(s, dtype=float) - self.prob.scaled(self.last.x)
        distance = float(np.linalg.norm(back)) or 1e-12
        n = len(self.prob.scaled_constraints(self.last)[0])
        return (np.full(n, -distance), np.tile(-back / distance, (n, 1)))


def on_branch(z, z_last, step) -> bool:
    """z (L_c, theta1_d, L_c_d; the time aside) lies within BRANCH times the predicted
    step of the prediction z_last + step, or within BRANCH_FLOOR of it."""
    miss = float(np.linalg.norm(z[:3] - z_last[:3] - step[:3]))
    return miss <= BRANCH * float(np.linalg.norm(step[:3])) + BRANCH_FLOOR


def _optimum(prob: Problem, best: Point, locals_: tuple[Local, ...], found: Grid,
             workers: int | None = None) -> Optimum:
    assert best.gait is not None and best.efficiency is not None   # a feasible end
    conditions = kkt.multipliers(prob, best)
    status = edge.edge_status(prob, best) if conditions.residual > EDGE else ""
    if status == "lift_off":      # lambda2 reaches zero just beyond: its margin binds
        conditions = kkt.multipliers(prob, best, binding=("lambda2",))
        if conditions.residual > EDGE and fold.on_fold(prob, best) \
                and fold.singular(prob, best, "lambda2"):
            status = edge.CUSP    # and on the fold, where lambda2's contour touches it
    reached = reach.reach(best.gait, best.efficiency.period, prob.autonomous, workers)
    return Optimum(prob.objective, prob.value(best.quantities), prob.x_dict(best.x),
                   best.params, best.gait, best.efficiency, prob.all_constraints(best),
                   conditions.active, conditions.multipliers, conditions.units,
                   conditions.residual, status, reached.from_eq27, reached.basin_fraction,
                   locals_, found, prob)

