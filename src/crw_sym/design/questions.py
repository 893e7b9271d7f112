"""The five design questions, each answered by optimizer.optimize or front.pareto with fixed
settings (the constants below), as a small table (a list of dicts); crw_sym.design.answers saves
them and renders them as markdown for docs/results.md.

1. Table 1's walker on phi = 0.07: the fastest stable 1:1 gait under each peak force limit
   of Q1_LIMITS, over (f_c, A_m), then over (f_c, A_m, m_c, K_P, K_D).
2. The least cost of transport at the walker's natural speed (the mass held still,
   f_c = 0, from Eq 27), and the front of speed against cost of transport.
3. Active against passive: the fastest spring-damper (k, c) and the fastest tracking
   drive of the same mass, what the tracking drive costs at the spring-damper's speed, the
   fastest tracking gaits at nearly the passive's cost, and the plain rimless wheel
   (m_c -> 0: Q3_PLAIN kg, the mass held still).
4. The prototype of Table 2 (phi = 3.9 deg): the f_c and A_m of the fastest gait under each
   force limit of Q4_LIMITS.
5. Level ground, phi = 0: the gait of the Fourier drive (design.level_gait: L_d three
   harmonics in the time since the last impact) with its multipliers, limits and basin, and
   the bound of derive/level_ground.py for the same walker; then, as before, the fastest
   stable gait of the phase-reset drive over (f_c, A_m, phase_0), or, if there is none, the
   searched region and the closest point.

Every question keeps Table 1's stability and lambda2 >= 0; each takes seconds to a minute
on 2 cores. ``workers`` changes only the time, never the answer.

Questions 1, 3 and 4 answer twice: the nominal optimum, which mostly lies on the gait's
fold (beyond it there is no gait, and on it the gait is only neutrally stable), and a
robust one (ROBUST): kept a distance of 5% of each varied range from the fold, with every
Floquet multiplier at most 0.9 in modulus. Its basin share over reach's fixed sample of
perturbed starts is checked against ROBUST_BASIN; a share counts starts, so it has no
gradient and is a check, not a constraint of the optimiser.
"""
import functools
import itertools
import math
from dataclasses import replace

import numpy as np

from ..core import quantities as table
from ..core.descriptors import describe, walking_speed
from ..core.params import PROTOTYPE, Params
from ..core.simulate import simulate
from . import edge, kkt, optimizer
from .front import pareto
from .grid import grid_search
from .level_gait import level_ground_answer
from .problem import problem

#: The robust designs' margins (problem.Constraints): the distance to the fold in shares of
#: the varied ranges, the largest |Floquet multiplier|; and the least basin share checked.
ROBUST = {"fold_margin": 0.05, "rho": 0.9}
ROBUST_BASIN = 0.5

#: Question 1: the force limits [N], the two searches and their grids.
Q1_LIMITS = (40.0, 45.0, 50.0, 54.0, 58.0, 62.0, 66.0, 70.0, 80.0)
Q1_VARY = {"f_c": (1.5, 6.0), "A_m": (0.005, 0.05)}
Q1_GRID = (10, 6)
Q1_VARY_ALL = {**Q1_VARY, "m_c": (0.2, 2.0), "K_P": (1000.0, 5000.0), "K_D": (50.0, 200.0)}
Q1_GRID_ALL = (6, 3, 3, 3, 3)
Q1_LIMITS_ALL = (58.0, 70.0)

#: Question 2: the search of the front, its speeds, the run that gives the natural speed,
#: and the stability margin: as A_m -> 0 the cost vanishes with the gait's entrainment
#: (its largest multiplier -> 1), so the question asks for |multiplier| <= Q2_RHO.
Q2_VARY = {"f_c": (1.0, 5.0), "A_m": (0.0, 0.05)}
Q2_RHO = 0.9
Q2_GRID = (9, 6)
Q2_SPEEDS = 6
T_NATURAL = 100.0

#: Question 3: the spring-damper's search (k [N/m], c [N s/m]), the plain wheel's m_c [kg].
Q3_VARY = {"k": (50.0, 5000.0), "c": (0.0, 50.0)}
Q3_GRID = (8, 6)
Q3_PLAIN = 1e-3
#: Question 3: the tracking drive's costs of transport "nearly the passive's" (which is 0).
Q3_EQUAL_COST = (0.01, 0.03)

#: Question 4: the force limits [N] and the search of the prototype.
Q4_LIMITS = (60.0, 70.0, 80.0, 90.0, 100.0, 120.0, 150.0)
Q4_VARY = {"f_c": (0.5, 6.0), "A_m": (0.005, 0.05)}
Q4_GRID = (12, 6)

#: Question 5: level ground's search (f_c [Hz], A_m [m], phase_0 [rad]).
Q5_VARY = {"f_c": (1.0, 6.0), "A_m": (0.005, 0.05), "phase_0": (0.0, 2 * math.pi)}
Q5_GRID = (6, 4, 6)
#: Question 5's walk search: the same region on a finer grid (phase_0 over a whole turn),
#: each point started from Eq (27) with each theta1_d of Q5_STARTS [rad/s] (a start with
#: lambda2 < 0 is none), run Q5_WALK s on the general path; Q5_CLOSEST longest walks shown.
Q5_WALK_GRID = (11, 10, 12)
Q5_STARTS = (3.0, 4.0, 6.0, 8.0)
Q5_WALK = 20.0
Q5_CLOSEST = 5


def _row(o, **head) -> dict:
    """One optimum as a row: ``head``, the optimum, its costs, what binds, its reach."""
    e = o.efficiency
    return {**head, "speed [m/s]": o.efficiency.speed, **o.x,
            "cost of transport": e.cost_of_transport,
            "total cost of transport": e.total_cost_of_transport,
            "peak |u| [N]": e.u_peak, "lambda2_min [N]": e.lambda2_min,
            "|multiplier|": max(abs(o.gait.multipliers)), "KKT residual": o.kkt_residual,
            "binds": "; ".join([kkt.binding(n, o.multipliers[n], o.multiplier_units[n])
                                for n in o.active]
                               + [edge.describe(o.edge, why=True)] * o.at_edge) or "none",
            "from Eq (27)": "yes" if o.reached_from_eq27 else "no",
            "basin": o.basin_fraction,
            "basin >= 0.5": "yes" if o.basin_fraction >= ROBUST_BASIN else "no"}


def _none(err: optimizer.NoFeasibleDesign, **head) -> dict:
    """A search with no feasible gait as a row: how much of the grid found a gait, the
    closest point and its violation."""
    points = err.grid.points
    found = sum(q.gait is not None for q in points)
    closest = err.closest
    where = ("no gait anywhere" if closest is None else
             ", ".join(f"{k} = {v:.4g}" for k, v in zip(err.grid.names, closest.x)))
    return {**head, "speed [m/s]": None, "binds": f"no feasible gait ({found} of "
            f"{len(points)} grid points have a gait; closest: {where})"}


#: The two designs of questions 1, 3 and 4: their names and margins.
DESIGNS = {"nominal": {}, "robust": ROBUST}


def _fastest_under(limits, vary, grid, base, workers=None,
                   designs=tuple(DESIGNS)) -> list[dict]:
    """The fastest gait under each force limit, over one coarse search, each limit started
    also from the optimum of the one below (so that a looser limit is never slower), for
    each of ``designs`` in turn (DESIGNS: nominal, then robust, ROBUST); the robust
    design's tightest limit not searched where the nominal one has no feasible design
    (_implied). A design's rows depend only on the search and its own limits, so each can
    be computed apart (the search is the same every time)."""
    prob = problem("speed", vary, None, (1, 1), base)
    found = grid_search(base, prob.bounds, prob.gait, grid, workers=workers)
    rows = []
    for design in designs:
        run = {"vary": vary, "base": base, "found": found, "workers": workers}
        margins = DESIGNS[design]
        optima = _ascending(sorted(limits), functools.partial(_search, margins=margins, **run),
                            functools.partial(_implied, margins=margins, **run))
        for u, o in zip(sorted(limits), optima):
            head = {"design": design, "u_max [N]": u}
            rows.append(_none(o, **head) if isinstance(o, optimizer.NoFeasibleDesign)
                        else _row(o, **head))
    return rows


def _search(u, warm, *, vary, base, found, margins, workers):
    """The fastest gait over ``vary`` under u [N] and ``margins``, over the search
    ``found``, started also from ``warm``; or the NoFeasibleDesign saying why there is
    none."""
    try:
        return optimizer.optimize("speed", vary, constraints={"u_max": u, **margins},
                                  base=base, grid=found, warm=warm, workers=workers)
    except optimizer.NoFeasibleDesign as err:
        return err


def _implied(u, *, vary, base, found, margins, workers):
    """_search's NoFeasibleDesign under u [N] and ``margins`` where the search without the
    margins (the nominal design's, whose feasible set contains this one's) has no feasible
    design either (optimizer.infeasible): tried only where no grid point of ``found`` is
    feasible, as a failing search is long (its local searches run to the trust region's
    least size) and the nominal one's short; else None."""
    prob = problem("speed", vary, {"u_max": u, **margins}, (1, 1), base)
    if not margins or any(q.gait is not None and prob.feasible(q) for q in found.points):
        return None
    nominal = _search(u, None, vary=vary, base=base, found=found, margins={}, workers=workers)
    if not isinstance(nominal, optimizer.NoFeasibleDesign):
        return None
    return optimizer.infeasible(prob, found, nominal)


def _ascending(limits, search, implied) -> list:
    """The optimum (or NoFeasibleDesign) under each of ``limits`` (ascending), each
    searched (``search(u, warm)``) from the optimum below it too, if any; the tightest
    not searched where a looser problem's having none implies it has none
    (``implied(u)``, or None)."""
    first = implied(limits[0])
    out = [search(limits[0], None) if first is None else first]
    for u in limits[1:]:
        below = next((o for o in reversed(out)
                      if not isinstance(o, optimizer.NoFeasibleDesign)), None)
        out.append(search(u, below))
    return out


def question1(workers=None) -> list[dict]:
    """The fastest 1:1 gait of Table 1's walker (phi = 0.07) under each of Q1_LIMITS over
    Q1_VARY, then under Q1_LIMITS_ALL over Q1_VARY_ALL."""
    return question1_pair(workers) + question1_all(workers)


def question1_pair(workers=None, designs=tuple(DESIGNS)) -> list[dict]:
    """Question 1's rows over Q1_VARY (f_c, A_m), of ``designs`` (DESIGNS)."""
    return [{"varied": "f_c, A_m", **r}
            for r in _fastest_under(Q1_LIMITS, Q1_VARY, Q1_GRID, Params(), workers=workers,
                                    designs=designs)]


def question1_all(workers=None, designs=tuple(DESIGNS)) -> list[dict]:
    """Question 1's rows over Q1_VARY_ALL (f_c, A_m, m_c, K_P, K_D), of ``designs``
    (DESIGNS)."""
    return [{"varied": "f_c, A_m, m_c, K_P, K_D", **r}
            for r in _fastest_under(Q1_LIMITS_ALL, Q1_VARY_ALL, Q1_GRID_ALL, Params(),
                                    workers=workers, designs=designs)]


def natural_speed(params: Params) -> float:
    """The walking speed [m/s] of ``params`` with the mass held still (f_c = 0) after
    T_NATURAL s from Eq (27)."""
    still = Params(**{**params.record(), "f_c": 0.0})
    return walking_speed(describe(simulate(still, T_NATURAL, t_record=T_NATURAL / 2)), still)


def question2(workers=None) -> list[dict]:
    """The least cost of transport at speed >= the natural speed over Q2_VARY, and the
    front of Q2_SPEEDS speeds, both with |multiplier| <= Q2_RHO."""
    v = natural_speed(Params())
    rows = []
    try:
        o = optimizer.optimize("cost_of_transport", Q2_VARY,
                            constraints={"speed_min": v, "rho": Q2_RHO}, grid=Q2_GRID,
                            workers=workers)
        rows.append(_row(o, point="least cost at the natural speed", **{"speed_min": v}))
    except optimizer.NoFeasibleDesign as err:
        rows.append(_none(err, point="least cost at the natural speed", speed_min=v))
    front = pareto(Q2_VARY, speeds=Q2_SPEEDS, constraints={"rho": Q2_RHO}, grid=Q2_GRID,
                   workers=workers)
    rows += [_row(o, point="front", speed_min=s) for s, o in zip(front.speeds_min, front.optima)]
    return rows


def _passive(row: dict, phi: float) -> dict:
    """A spring-damper optimum's row with its costs as paid: the spring-damper only
    exchanges energy with the mass (its work over a period is what its damper takes), so
    nothing is supplied but gravity's share, sin(phi) over any periodic gait."""
    return {**row, "cost of transport": 0.0, "total cost of transport": math.sin(phi)}


def question3(workers=None) -> list[dict]:
    """The spring-damper (Q3_VARY) against the tracking drive (Q1_VARY, Table 1's mass)
    and the plain rimless wheel (m_c = Q3_PLAIN, still): the fastest of each; what the
    tracking drive costs to walk as fast as the best spring-damper (least cost of
    transport at its speed); and the fastest tracking gait at nearly the passive's cost
    (cost of transport at most each of Q3_EQUAL_COST). A passive mass is paid for by
    gravity alone, sin(phi); the active one adds its cost of transport. The tracking
    drive's searches share one coarse search (Q1_GRID)."""
    spring = Params(drive="spring")
    rows = []
    try:
        passive = optimizer.optimize("speed", Q3_VARY, gait=1, base=spring, grid=Q3_GRID,
                                  workers=workers)
        rows.append(_passive(_row(passive, drive="spring-damper", best="fastest"),
                             spring.phi))
    except optimizer.NoFeasibleDesign as err:
        passive = None
        rows.append(_none(err, drive="spring-damper", best="fastest"))
    tracking = problem("speed", Q1_VARY, None, (1, 1), Params())
    found = grid_search(tracking.base, tracking.bounds, tracking.gait, Q1_GRID, workers=workers)
    for design, margins in DESIGNS.items():
        o = optimizer.optimize("speed", Q1_VARY, constraints=margins, grid=found,
                               workers=workers)
        rows.append(_row(o, drive="tracking", best=f"fastest ({design})"))
    if passive is not None:
        v = passive.efficiency.speed
        try:
            o = optimizer.optimize("cost_of_transport", Q1_VARY, constraints={"speed_min": v},
                                   grid=found, workers=workers)
            rows.append(_row(o, drive="tracking", best=f"least cost at >= {v:.4g} m/s"))
        except optimizer.NoFeasibleDesign as err:
            rows.append(_none(err, drive="tracking", best=f"least cost at >= {v:.4g} m/s"))
    for cost in Q3_EQUAL_COST:
        try:
            o = optimizer.optimize("speed", Q1_VARY, constraints={"cost_max": cost},
                                   grid=found, workers=workers)
            rows.append(_row(o, drive="tracking", best=f"fastest at cost <= {cost:g}"))
        except optimizer.NoFeasibleDesign as err:
            rows.append(_none(err, drive="tracking", best=f"fastest at cost <= {cost:g}"))
    wheel = Params(m_c=Q3_PLAIN)
    rows.append({"drive": "plain rimless wheel", "best": f"m_c = {Q3_PLAIN} kg, still",
                 "speed [m/s]": natural_speed(wheel), "cost of transport": 0.0,
                 "total cost of transport": math.sin(wheel.phi)})
    return rows


def question4(workers=None, designs=tuple(DESIGNS)) -> list[dict]:
    """The prototype's fastest gait under each force limit of Q4_LIMITS over Q4_VARY."""
    return _fastest_under(Q4_LIMITS, Q4_VARY, Q4_GRID, PROTOTYPE, workers=workers,
                          designs=designs)


def walks(level: Params) -> list[dict]:
    """Question 5's walk search over Q5_VARY: every start of Q5_WALK_GRID x Q5_STARTS,
    the steps it walks and how it ends, longest first (ties in grid order)."""
    axes = [np.linspace(lo, hi, k, endpoint=name != "phase_0")
            for (name, (lo, hi)), k in zip(Q5_VARY.items(), Q5_WALK_GRID)]
    found = []
    for values in itertools.product(*axes):
        params = replace(level, **{n: float(v) for n, v in zip(Q5_VARY, values)})
        for theta1_d in Q5_STARTS:
            x0 = params.initial_state()
            x0[2] = theta1_d
            try:
                run = simulate(params, Q5_WALK, x0=x0, exact_tracking=False)
            except ValueError:          # lambda2 < 0 at this start: no start
                continue
            found.append({**{n: float(v) for n, v in zip(Q5_VARY, values)},
                          "theta1_d at the start [rad/s]": theta1_d,
                          "steps walked": int(run.n_steps), "ends": run.status,
                          "time walked [s]": float(run.t_final)})
    return sorted(found, key=lambda r: -r["time walked [s]"] if r["ends"] == "walking"
                  else -r["steps walked"])


def level_ground(workers=None) -> dict:
    """Question 5's level-ground answer, as docs/questions.json keeps it under
    ``level_ground`` (design.level_gait.level_ground_answer: the gait's walker, x0, t0,
    period, speed, multipliers, limits, basin, and the bound), computed once: question 5's
    rows and the answers' record are the same answer (it takes no workers' choice)."""
    return _level_ground_answer()


@functools.cache
def _level_ground_answer() -> dict:
    return level_ground_answer()


def _level_rows(answer: dict) -> list[dict]:
    """The level-ground answer as question 5's first rows: the fastest gait, the gait first
    found, then the bound."""
    def gait_row(a: dict, what: str) -> dict:
        p = a["params"]
        coefficients = ", ".join(f"{k} {p[k]:.4g}" for k in ("L_0", "a1", "a2", "a3", "b1",
                                                              "b2", "b3"))
        return {"searched": f"{what}: Fourier drive, f_c {p['f_c']:.4g} Hz, {coefficients} "
                            f"[m]; L_rail {p['L_rail']:g} m, u_max {p['u_max']:g} N",
                "speed [m/s]": a["speed"],
                table.column("period"): a["period"], table.column("n_steps"): a["steps"],
                "|multipliers|": ", ".join(f"{m:.3g}" for m in a["multiplier_moduli"]),
                "lambda2_min [N]": a["lambda2_min"], "u_peak [N]": a["u_peak"],
                "basin share": a.get("basin_fraction"),
                "start": ("from Eq (27)" if a.get("from_eq27") else "not from Eq (27)")
                + (f"; from theta1_d {a['start_up']['x0'][2]:.4g} rad/s, the mass on L_d"
                   if a.get("start_up", {}).get("settles") else "")}
    margins = answer.get("margins", {})
    rows = [gait_row(answer, "fastest under |mu| <= {rho:g}, lambda2 >= {lambda2_min:g} N, "
                             "|u| <= {u_peak:g} N, |L_c| <= {L_c:g} m".format(**margins)
                     if margins else "level-ground gait")]
    if "found" in answer:
        rows.append(gait_row(answer["found"], "first found"))
    bound = answer["bound"]
    rows.append({"searched": "bound of derive/level_ground.py for this walker",
                 "binds": ("not ruled out" if bound["walks"] else "ruled out")
                 + f": returned {bound.get('returned', math.nan):.3g} J against the least "
                   f"loss {bound.get('least_loss', math.nan):.3g} J of a step that vaults; "
                   f"least stroke {bound['least_stroke']:.3g} m"})
    return rows


def question5(workers=None) -> list[dict]:
    """The level-ground gait of the Fourier drive and the bound (level_ground), then the
    fastest stable gait on level ground with the phase-reset drive over Q5_VARY
    (the optimiser from its grid Q5_GRID), or, if there is none, the evidence: the walk
    search (walks) over the same region, its count and its Q5_CLOSEST longest walks."""
    rows = _level_rows(level_ground(workers))
    level = Params(phi=0.0, drive="phase_reset")
    searched = ", ".join(f"{k} in [{lo:.3g}, {hi:.3g}]" for k, (lo, hi) in Q5_VARY.items())
    try:
        o = optimizer.optimize("speed", Q5_VARY, gait=1, base=level, grid=Q5_GRID,
                            workers=workers)
        return [*rows, _row(o, searched=f"phase reset: {searched}")]
    except optimizer.NoFeasibleDesign as err:
        rows.append(_none(err, searched=f"phase reset: {searched}"))
    found = walks(level)
    walking = sum(r["ends"] == "walking" for r in found)
    rows.append({"searched": f"walk search: {len(found)} starts ({Q5_WALK:g} s each, "
                 f"theta1_d in {list(Q5_STARTS)} rad/s)",
                 "binds": f"{walking} walk on to the end; the longest other walk "
                 f"{max((r['steps walked'] for r in found if r['ends'] != 'walking'), default=0)}"
                 " steps"})
    rows += [{"searched": f"phase reset's closest approach {i + 1}",
              "binds": ", ".join(f"{k} {r[k]:.4g}" for k in Q5_VARY)
              + f": from theta1_d {r['theta1_d at the start [rad/s]']:g} rad/s, "
                f"{r['steps walked']} steps, {r['ends']} after {r['time walked [s]']:.4g} s"}
             for i, r in enumerate(found[:Q5_CLOSEST])]
    return rows


QUESTIONS = {
    1: ("The fastest stable gait of Table 1's walker (phi = 0.07) under a peak force limit",
        question1),
    2: ("The least cost of transport at the natural speed, and the Pareto front", question2),
    3: ("Active against passive: spring-damper, tracking drive, plain rimless wheel",
        question3),
    4: ("The prototype of Table 2 (phi = 3.9 deg): f_c and A_m of the fastest gait by force "
        "limit", question4),
    5: ("Level ground (phi = 0): the Fourier drive's gait, the bound, the phase reset",
        question5),
}


def by_design(question) -> tuple:
    """``question`` (a function of ``workers`` and ``designs``) as one part per design of
    DESIGNS, in order: each part's rows are those of its design alone, and it makes the
    same coarse search again (about 1 s)."""
    return tuple(functools.partial(question, designs=(design,)) for design in DESIGNS)


#: The parts of a question computed on their own (crw_sym.design.answers runs them side by
#: side), whose rows joined in order are its table; a question not named is one part.
#: Question 1's two searches (over Q1_VARY, then Q1_VARY_ALL) and question 4 split by
#: design (by_design), so that the parts share 2 cores evenly.
PARTS = {1: (*by_design(question1_pair), *by_design(question1_all)), 4: by_design(question4)}
