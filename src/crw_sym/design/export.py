"""The design method's results as files: a JSON document (what ``--json`` prints) and a
tidy CSV with its JSON sidecar of units, as crw_sym.io.export writes a store's.

``crw optimize`` writes the coarse search, one row per grid point, and the optimum as the
last row (``kind``: grid or optimum); ``crw pareto`` one row per point of the front. Every
file goes through files.atomic_output (written under a temporary name, renamed into
place, never over an input or a store).
"""
import csv
import json
import shlex
import sys

from ..core import quantities
from ..core.params import RANGES
from ..io import jsonable
from ..io.export import _cell, sidecar_path
from ..util.files import atomic_output
from . import edge, kkt
from .problem import unit

#: The quantities of a gait in the CSV of ``crw optimize`` (units: core.quantities).
QUANTITIES = ("speed", "period", "cost_of_transport", "specific_resistance",
              "total_cost_of_transport", "mean_power", "work_positive", "work_absolute",
              "u_peak", "lambda2_min", "L_c_min", "L_c_max", "multiplier")

#: The columns that are not quantities (no unit), and their type.
TYPES = {"kind": "text", "found": "integer", "feasible": "integer"}


def optimum_document(o) -> dict:
    """An Optimum as plain data: the optimum, its gait and efficiency, the constraints,
    the active ones with their multipliers and units, the reach, the local optima."""
    prob = o.problem
    return {
        "objective": o.objective, "sense": quantities.sense(o.objective),
        "unit": unit(o.objective), "value": o.value, "x": o.x,
        "bounds": dict(prob.bounds), "limits": prob.constraints.record(),
        "params": o.params.record(), "gait": {"spec": list(prob.gait), **jsonable.gait(o.gait)},
        "efficiency": {name: getattr(o.efficiency, name)
                       for name in o.efficiency.__dataclass_fields__},
        "constraints": o.constraints,
        "active": {name: {"multiplier": o.multipliers[name], "unit": o.multiplier_units[name]}
                   for name in o.active},
        "kkt_residual": o.kkt_residual, "at_edge": o.at_edge, "edge": o.edge,
        "reached_from_eq27": o.reached_from_eq27,
        "basin_fraction": o.basin_fraction,
        "locals": [vars(local) for local in o.locals]}


def front_document(front) -> dict:
    """A pareto.Front: every point's document, the cheapest and fastest, the missed speeds."""
    return {"speeds_min": front.speeds_min, "missed": front.missed,
            "cheapest": optimum_document(front.cheapest),
            "fastest": optimum_document(front.fastest),
            "front": [optimum_document(o) for o in front.optima]}


def write_json(path, document) -> None:
    """``document`` as standard JSON at ``path``, atomically."""
    with atomic_output(path, name="json") as tmp:
        tmp.write_text(jsonable.dumps(document) + "\n")


def write_table(path, header, rows, fixed, command=None) -> int:
    """The CSV at ``path`` (cells as crw_sym.io.export writes them) and its sidecar: each
    column's unit (problem.unit; none for TYPES') and type, the ``fixed`` settings and the
    command. Returns the rows."""
    with atomic_output(path, name="csv") as tmp, open(tmp, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(header)
        out.writerows([_cell(v) for v in row] for row in rows)
    sidecar = {"csv": path.name,
               "columns": [{"name": n, "unit": "" if n in TYPES else unit(n),
                            "type": TYPES.get(n, "real")} for n in header],
               "fixed": fixed, "command": shlex.join(sys.argv) if command is None else command}
    with atomic_output(sidecar_path(path), name="csv sidecar") as tmp:
        tmp.write_text(json.dumps(jsonable.plain(sidecar), indent=1, sort_keys=True) + "\n")
    return len(rows)


def _fixed(prob) -> dict:
    return {"objective": prob.objective, "bounds": dict(prob.bounds),
            "limits": prob.constraints.record(), "gait": list(prob.gait),
            "params": prob.base.record()}


def write_optimum_csv(path, o, command=None) -> int:
    """The coarse search and the optimum of ``o`` as CSV, with its sidecar."""
    names = list(o.grid.names)
    header = ["kind", *names, "found", "feasible", *QUANTITIES]
    prob = o.problem
    rows = []
    for q in o.grid.points:
        found = q.gait is not None
        rows.append(["grid", *map(float, q.x), int(found),
                     int(found and prob.feasible(q)),
                     *(q.quantities.get(k) for k in QUANTITIES)])
    best = {**{k: getattr(o.efficiency, k, None) for k in QUANTITIES},
            "multiplier": float(max(abs(o.gait.multipliers)))}
    rows.append(["optimum", *(o.x[n] for n in names), 1, 1, *(best[k] for k in QUANTITIES)])
    return write_table(path, header, rows, _fixed(prob), command)


def write_front_csv(path, front, command=None) -> int:
    """The Pareto front's table (pareto.Front.table) as CSV, with its sidecar."""
    t = front.table()
    header = list(t.dtype.names)
    return write_table(path, header, [list(map(float, r)) for r in t],
                       _fixed(front.cheapest.problem), command)


def stem(kind: str, objective: str | None, vary) -> str:
    """The files' name: the kind (optimum, pareto), the objective (if any), the names of
    the varied parameters."""
    middle = f"_{objective}" if objective else ""
    return f"{kind}{middle}_{'_'.join(vary)}"


def optimum_report(o) -> str:
    """An Optimum in a few lines: the optimum, its costs, what binds and what it buys."""
    e = o.efficiency
    lines = [f"{quantities.sense(o.objective)} {o.objective}: {o.value:.6g} "
             f"{unit(o.objective)} at "
             + ", ".join(f"{k} = {v:.6g} {RANGES[k][2]}" for k, v in o.x.items()),
             f"gait {':'.join(map(str, o.problem.gait))}: speed {e.speed:.4g} m/s, cost of "
             f"transport {e.cost_of_transport:.4g}, specific resistance "
             f"{e.specific_resistance:.4g}, peak |u| {e.u_peak:.4g} N, lambda2_min "
             f"{e.lambda2_min:.4g} N, |multiplier| {max(abs(o.gait.multipliers)):.4g}",
             "active: " + ("; ".join(kkt.binding(n, o.multipliers[n], o.multiplier_units[n])
                                     for n in o.active) or "none")
             + f"; KKT residual {o.kkt_residual:.2g}"
             + (f"; {edge.describe(o.edge)}" if o.at_edge else ""),
             f"reached from Eq (27): {'yes' if o.reached_from_eq27 else 'no'}; basin sample: "
             f"{o.basin_fraction:.0%} settle on it"]
    return "\n".join(lines)


def front_report(front) -> str:
    """The front, one line per point."""
    lines = [f"{'speed_min':>10} {'speed':>8} {'CoT':>8} {'SR':>8} {'u_peak':>8}  x"]
    for row, o in zip(front.table(), front.optima):
        x = ", ".join(f"{k} = {v:.4g}" for k, v in o.x.items())
        lines.append(f"{row['speed_min']:10.4g} {row['speed']:8.4g} "
                     f"{row['cost_of_transport']:8.4g} {row['specific_resistance']:8.4g} "
                     f"{row['u_peak']:8.4g}  {x}")
    if front.missed:
        lines.append("no gait at speed >= " + ", ".join(f"{v:.4g}" for v in front.missed)
                     + " m/s")
    return "\n".join(lines)
