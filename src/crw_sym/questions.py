"""The questions of issue 14, each answered by design.optimize or pareto.pareto with fixed
settings (the constants below), as a small table (a list of dicts); ``design_report``
renders them as markdown for docs/results.md.

1. Table 1's walker on phi = 0.07: the fastest stable 1:1 gait under each peak force limit
   of Q1_LIMITS, over (f_c, A_m), then over (f_c, A_m, m_c, K_P, K_D).
2. The least cost of transport at the walker's natural speed (the mass held still,
   f_c = 0, from Eq 27), and the front of speed against cost of transport.
3. Active against passive: the best spring-damper (k, c) for speed and for total cost of
   transport, the best tracking drive of the same mass, the plain rimless wheel
   (m_c -> 0: Q3_PLAIN kg, the mass held still), and the fastest tracking drive at the
   spring-damper's cost of transport.
4. The prototype of Table 2 (phi = 3.9 deg): the f_c and A_m of the fastest gait under each
   force limit of Q4_LIMITS.
5. Level ground, phi = 0, with the phase-reset drive: the fastest stable gait over
   (f_c, A_m, phase_0), or, if there is none, the searched region and the closest point.

Every question keeps Table 1's stability and lambda2 >= 0; each takes seconds to a minute
on 2 cores. ``workers`` changes only the time, never the answer.
"""
import hashlib
import json
import math
from pathlib import Path

from . import design, kernel
from .descriptors import describe, walking_speed
from .design_grid import grid_search
from .design_problem import problem
from .files import atomic_output
from .jsonable import plain
from .params import PROTOTYPE, Params
from .pareto import pareto
from .simulate import simulate

#: Question 1: the force limits [N], the two searches and their grids.
Q1_LIMITS = (40.0, 45.0, 50.0, 54.0, 58.0, 62.0, 66.0, 70.0, 80.0)
Q1_VARY = {"f_c": (1.5, 6.0), "A_m": (0.005, 0.05)}
Q1_GRID = (10, 6)
Q1_VARY_ALL = {**Q1_VARY, "m_c": (0.2, 2.0), "K_P": (1000.0, 5000.0), "K_D": (50.0, 200.0)}
Q1_GRID_ALL = (6, 3, 3, 3, 3)
Q1_LIMITS_ALL = (58.0, 70.0)

#: Question 2: the search of the front, its speeds, the run that gives the natural speed.
Q2_VARY = {"f_c": (1.0, 5.0), "A_m": (0.0, 0.05)}
Q2_GRID = (9, 6)
Q2_SPEEDS = 6
T_NATURAL = 100.0

#: Question 3: the spring-damper's search (k [N/m], c [N s/m]), the plain wheel's m_c [kg].
Q3_VARY = {"k": (50.0, 5000.0), "c": (0.0, 50.0)}
Q3_GRID = (8, 6)
Q3_PLAIN = 1e-3

#: Question 4: the force limits [N] and the search of the prototype.
Q4_LIMITS = (60.0, 70.0, 80.0, 90.0, 100.0, 120.0, 150.0)
Q4_VARY = {"f_c": (0.5, 6.0), "A_m": (0.005, 0.05)}
Q4_GRID = (12, 6)

#: Question 5: level ground's search (f_c [Hz], A_m [m], phase_0 [rad]).
Q5_VARY = {"f_c": (1.0, 6.0), "A_m": (0.005, 0.05), "phase_0": (0.0, 2 * math.pi)}
Q5_GRID = (6, 4, 6)


def _row(o, **head) -> dict:
    """One optimum as a row: ``head``, the optimum, its costs, what binds, its reach."""
    e = o.efficiency
    return {**head, "speed [m/s]": o.efficiency.speed, **o.x,
            "cost of transport": e.cost_of_transport,
            "total cost of transport": e.total_cost_of_transport,
            "peak |u| [N]": e.u_peak, "lambda2_min [N]": e.lambda2_min,
            "|multiplier|": max(abs(o.gait.multipliers)), "KKT residual": o.kkt_residual,
            "binds": ", ".join([f"{n} ({o.multipliers[n]:.3g} {o.multiplier_units[n]})"
                                for n in o.active]
                               + [f"the gait's edge ({o.edge})"] * o.at_edge) or "none",
            "from Eq (27)": "yes" if o.reached_from_eq27 else "no",
            "basin": o.basin_fraction}


def _none(err: design.NoFeasibleDesign, **head) -> dict:
    """A search with no feasible gait as a row: how much of the grid found a gait, the
    closest point and its violation."""
    points = err.grid.points
    found = sum(q.gait is not None for q in points)
    closest = err.closest
    where = ("no gait anywhere" if closest is None else
             ", ".join(f"{k} = {v:.4g}" for k, v in zip(err.grid.names, closest.x)))
    return {**head, "speed [m/s]": None, "binds": f"no feasible gait ({found} of "
            f"{len(points)} grid points have a gait; closest: {where})"}


def _fastest_under(limits, vary, grid, base, workers=None) -> list[dict]:
    """The fastest gait under each force limit, over one coarse search, each limit started
    also from the optimum of the one below (so that a looser limit is never slower)."""
    prob = problem("speed", vary, None, (1, 1), base)
    found = grid_search(base, prob.bounds, prob.gait, grid, workers=workers)
    rows, previous = [], None
    for u in sorted(limits):
        try:
            previous = design.optimize("speed", vary, constraints={"u_max": u}, base=base,
                                       grid=found, warm=previous, workers=workers)
            rows.append(_row(previous, **{"u_max [N]": u}))
        except design.NoFeasibleDesign as err:
            rows.append(_none(err, **{"u_max [N]": u}))
    return rows


def question1(workers=None) -> list[dict]:
    """The fastest 1:1 gait of Table 1's walker (phi = 0.07) under each of Q1_LIMITS over
    Q1_VARY, then under Q1_LIMITS_ALL over Q1_VARY_ALL."""
    rows = [{"varied": "f_c, A_m", **r}
            for r in _fastest_under(Q1_LIMITS, Q1_VARY, Q1_GRID, Params(), workers=workers)]
    rows += [{"varied": "f_c, A_m, m_c, K_P, K_D", **r}
             for r in _fastest_under(Q1_LIMITS_ALL, Q1_VARY_ALL, Q1_GRID_ALL, Params(),
                                     workers=workers)]
    return rows


def natural_speed(params: Params) -> float:
    """The walking speed [m/s] of ``params`` with the mass held still (f_c = 0) after
    T_NATURAL s from Eq (27)."""
    still = Params(**{**params.record(), "f_c": 0.0})
    return walking_speed(describe(simulate(still, T_NATURAL, t_record=T_NATURAL / 2)), still)


def question2(workers=None) -> list[dict]:
    """The least cost of transport at speed >= the natural speed over Q2_VARY, and the
    front of Q2_SPEEDS speeds."""
    v = natural_speed(Params())
    rows = []
    try:
        o = design.optimize("cost_of_transport", Q2_VARY, constraints={"speed_min": v},
                            grid=Q2_GRID, workers=workers)
        rows.append(_row(o, point="least cost at the natural speed", **{"speed_min": v}))
    except design.NoFeasibleDesign as err:
        rows.append(_none(err, point="least cost at the natural speed", speed_min=v))
    front = pareto(Q2_VARY, speeds=Q2_SPEEDS, grid=Q2_GRID, workers=workers)
    rows += [_row(o, point="front", speed_min=s) for s, o in zip(front.speeds_min, front.optima)]
    return rows


def question3(workers=None) -> list[dict]:
    """The spring-damper against the tracking drive (Table 1's mass) and the plain wheel."""
    spring = Params(drive="spring")
    rows = []
    passive = {}
    for objective in ("speed", "total_cost_of_transport"):
        try:
            o = design.optimize(objective, Q3_VARY, gait=1, base=spring, grid=Q3_GRID,
                                workers=workers)
            passive[objective] = o
            rows.append(_row(o, drive="spring-damper", best="for " + objective))
        except design.NoFeasibleDesign as err:
            rows.append(_none(err, drive="spring-damper", best="for " + objective))
    for objective in ("speed", "total_cost_of_transport"):
        o = design.optimize(objective, Q1_VARY, grid=Q1_GRID, workers=workers)
        rows.append(_row(o, drive="tracking", best="for " + objective))
    if "speed" in passive:
        cost = passive["speed"].efficiency.cost_of_transport
        try:
            o = design.optimize("speed", Q1_VARY, constraints={"cost_max": max(cost, 1e-9)},
                                grid=Q1_GRID, workers=workers)
            rows.append(_row(o, drive="tracking", best="for speed at the spring's cost"))
        except design.NoFeasibleDesign as err:
            rows.append(_none(err, drive="tracking", best="for speed at the spring's cost"))
    wheel = Params(m_c=Q3_PLAIN)
    # No actuator: gravity pays for all, M g d sin(phi) over any periodic gait.
    rows.append({"drive": "plain rimless wheel", "best": f"m_c = {Q3_PLAIN} kg, still",
                 "speed [m/s]": natural_speed(wheel), "cost of transport": 0.0,
                 "total cost of transport": math.sin(wheel.phi)})
    return rows


def question4(workers=None) -> list[dict]:
    """The prototype's fastest gait under each force limit of Q4_LIMITS over Q4_VARY."""
    return _fastest_under(Q4_LIMITS, Q4_VARY, Q4_GRID, PROTOTYPE, workers=workers)


def question5(workers=None) -> list[dict]:
    """The fastest stable gait on level ground with the phase-reset drive, or the
    evidence that there is none."""
    level = Params(phi=0.0, drive="phase_reset")
    try:
        o = design.optimize("speed", Q5_VARY, gait=1, base=level, grid=Q5_GRID,
                            workers=workers)
    except design.NoFeasibleDesign as err:
        return [_none(err, searched=", ".join(f"{k} in [{lo:.3g}, {hi:.3g}]"
                                              for k, (lo, hi) in Q5_VARY.items()))]
    return [_row(o, searched="f_c, A_m, phase_0")]


QUESTIONS = {
    1: ("The fastest stable gait of Table 1's walker (phi = 0.07) under a peak force limit",
        question1),
    2: ("The least cost of transport at the natural speed, and the Pareto front", question2),
    3: ("Active against passive: spring-damper, tracking drive, plain rimless wheel",
        question3),
    4: ("The prototype of Table 2 (phi = 3.9 deg): f_c and A_m of the fastest gait by force "
        "limit", question4),
    5: ("Level ground (phi = 0) with the phase-reset drive", question5),
}


def _cell(value) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def markdown_table(rows: list[dict]) -> str:
    """``rows`` as a markdown table, the columns in order of first appearance."""
    columns = list(dict.fromkeys(k for r in rows for k in r))
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_cell(r.get(c)) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


#: The modules whose code decides the answers, besides the kernel (kernel.CODE_VERSION):
#: a change to any of them makes stored answers stale (answers_fingerprint).
SOURCES = ("questions", "design", "design_edge", "design_grid", "design_kkt",
           "design_problem", "design_reach", "pareto", "efficiency", "sensitivity", "orbits",
           "simulate", "params", "descriptors", "continuation")


def answers_fingerprint() -> str:
    """A hash of the kernel (CODE_VERSION) and of the Python sources of SOURCES."""
    h = hashlib.sha256(kernel.CODE_VERSION.encode())
    here = Path(__file__).resolve().parent
    for name in SOURCES:
        h.update((here / f"{name}.py").read_bytes())
    return h.hexdigest()[:16]


def answers(questions=tuple(QUESTIONS), workers=None, progress=None) -> dict:
    """The tables of ``questions`` (numbers of QUESTIONS), computed now:
    {"fingerprint": answers_fingerprint(), "tables": {number: rows}}. ``progress(number,
    seconds)`` is called after each question."""
    import time
    tables = {}
    for number in questions:
        start = time.perf_counter()
        tables[int(number)] = QUESTIONS[int(number)][1](workers=workers)
        if progress is not None:
            progress(int(number), time.perf_counter() - start)
    return {"fingerprint": answers_fingerprint(), "tables": tables}


def as_saved(found: dict) -> dict:
    """``found`` (answers()) as save_answers writes it and load_answers reads it back:
    plain JSON numbers and text, missing values None, question numbers int."""
    saved = json.loads(json.dumps(plain(found), allow_nan=False))
    saved["tables"] = {int(k): v for k, v in saved["tables"].items()}
    return saved


def save_answers(found: dict, path) -> Path:
    """``found`` (answers()) as JSON at ``path``, written atomically."""
    with atomic_output(path, name="answers") as tmp:
        Path(tmp).write_text(json.dumps(as_saved(found), indent=1) + "\n")
    return Path(path)


def load_answers(path) -> dict:
    """Answers saved by save_answers (as_saved)."""
    found = json.loads(Path(path).read_text())
    found["tables"] = {int(k): v for k, v in found["tables"].items()}
    return found


def design_report(found: dict) -> str:
    """The answers ``found`` (answers() or load_answers()) as markdown: a section per
    question, its settings (the function's docstring) and its table."""
    parts = ["## The design questions (issue 14)",
             "Computed by `crw questions` (`make design`: crw_sym.questions, with the "
             f"settings each names; answers fingerprint {found['fingerprint']}). `binds` "
             "lists the active constraints with their Lagrange multipliers (what one more "
             "unit of the limit buys); \"the gait's edge\" marks an optimum that the active "
             "constraints do not explain, where the gait ceases to exist, with the status "
             "that ends a walker started on it just beyond (lift_off: lambda2 reaches zero; "
             "fell_backward: theta1 returns through phi - alpha); `from Eq (27)` whether "
             "the run from Eq (27) settles on the gait, `basin` the share of a fixed "
             "sample of perturbed starts that does."]
    for number, rows in sorted(found["tables"].items()):
        title, ask = QUESTIONS[number]
        parts += [f"### {number}. {title}", " ".join((ask.__doc__ or "").split()),
                  markdown_table(rows)]
    return "\n\n".join(parts) + "\n"
