"""One definition of each quantity (crw_sym.core.quantities): the step tally's route
(gait_efficiency) and the sensitivities' (gait_sensitivity) give the same value and the
same gradient of every quantity of a gait, the gradient also that of central differences
of the tally over re-solved gaits; no other module keeps a table of units."""
import ast
from dataclasses import fields, replace
from pathlib import Path

import numpy as np
import pytest

from crw_sym import Params, find_gait, gait_efficiency, gait_sensitivity, simulate
from crw_sym.core import quantities
from crw_sym.core.efficiency import Efficiency, steps_efficiency
from crw_sym.design import problem
from crw_sym.gait.sensitivity import QUANTITIES

SOURCE = Path(__file__).resolve().parent.parent / "src" / "crw_sym"

#: A gait of each kind: Table 1's 1:1 gait at f_c = 2.5 Hz, and the autonomous gaits of
#: free period of the spring-damper (k = 300 N/m, c = 3 N s/m) and of the phase reset
#: (f_c = 2.5 Hz, phase_0 = -1).
GAITS = {"tracking 1:1": (Params(f_c=2.5), 1, 1),
         "spring-damper": (Params(drive="spring", k=300.0, c=3.0), 1, None),
         "phase reset": (Params(drive="phase_reset", f_c=2.5, phase_0=-1.0), 1, None)}


def solved(params, n, m, seed=None):
    if m is None:
        return find_gait(params, n, seed=seed, tol=1e-13)
    return find_gait(params, n, m, seed=seed, tol=1e-13)


@pytest.fixture(scope="module", params=list(GAITS))
def gait(request):
    params, n, m = GAITS[request.param]
    return solved(params, n, m), n, m


def central(f, h):
    """df/dv at 0 by central differences, Richardson-extrapolated from h and h/2."""
    def d(step):
        return (f(step) - f(-step)) / (2 * step)
    return (4 * d(h / 2) - d(h)) / 3


def tally(gait):
    e = gait_efficiency(gait)
    return np.array([getattr(e, q) for q in quantities.GAIT])


def test_every_quantity_of_a_gait_has_one_value_and_one_gradient_by_both_routes(gait):
    """Value: the tally's (gravity's work integrated along the flow) against the
    sensitivities' (gravity's work M g d sin(phi) over a period), to 1e-9. Gradient: the
    sensitivities' against the central difference (h = 1e-4 of each parameter,
    Richardson-extrapolated) of the tally over the gaits re-solved at p +- h, to 1e-6 of
    the quantity's size per unit of the parameter."""
    gait, n, m = gait
    sens = gait_sensitivity(gait)
    at = tally(gait)
    for q, value in zip(quantities.GAIT, at):
        assert sens.values[q] == pytest.approx(value, rel=1e-9, abs=1e-12), q
    for j, name in enumerate(sens.parameters):
        value = getattr(gait.params, name)
        size = max(abs(value), 1e-2)

        def moved(step, name=name, value=value, j=j):
            params = replace(gait.params, **{name: value + step})
            return tally(solved(params, n, m, seed=gait.z + step * sens.dz_dp[:, j]))
        fd = central(moved, 1e-4 * size)
        got = np.array([sens.gradients[q][j] for q in quantities.GAIT])
        scale = np.maximum(np.abs(fd), np.abs(at) / size)
        worst = int(np.argmax(np.abs(got - fd) / np.maximum(scale, 1e-300)))
        assert abs(got[worst] - fd[worst]) <= 1e-6 * max(scale[worst], 1e-12), \
            (name, quantities.GAIT[worst], got[worst], fd[worst])


def test_the_total_cost_of_transport_is_gravity_s_work_and_the_actuator_s_over_m_g_d():
    """(W_g + W+) / (M g d) with W_g the work gravity did: over a gait's period M g d
    sin(phi), sin(phi) + the cost of transport; over a transient that does not come back
    to its posture, not (Table 1 at f_c = 2.5 Hz from Eq 27's start, 6 s: about 2 %)."""
    params = Params(f_c=2.5)
    e = gait_efficiency(find_gait(params, 1, 1))
    assert e.total_cost_of_transport == pytest.approx(
        np.sin(params.phi) + e.cost_of_transport, rel=1e-10)
    t = steps_efficiency(simulate(params, 6.0, efficiency=True))
    weight = (params.m_w + params.m_c) * params.g
    assert t.total_cost_of_transport == (t.gravity_work + t.work_positive) / (weight * t.distance)
    assert abs(t.total_cost_of_transport - np.sin(params.phi) - t.cost_of_transport) > 1e-3


def test_a_formula_s_gradient_is_its_central_difference_even_where_a_factor_is_zero():
    """evaluate's chain rule on sum(top) prod(times) / prod(per), at a point where a
    factor of the product vanishes (a passive gait's W+ = 0)."""
    formula = quantities.Formula(("a", "-b"), ("b", "c"), ("d",))
    point = {"a": 2.0, "b": 0.0, "c": 3.0, "d": 4.0}
    directions = {k: np.eye(4)[i] for i, k in enumerate(point)}
    _, grad = quantities.evaluate(formula, point, directions)
    for i, k in enumerate(point):
        ends = [quantities.evaluate(formula, {**point, k: point[k] + s * 1e-6})[0]
                for s in (1, -1)]
        assert grad[i] == pytest.approx((ends[0] - ends[1]) / 2e-6, abs=1e-9), k


def test_every_formula_reads_quantities_defined_before_it():
    seen = {"m_c", "g"}         # Params.RANGES' parameters
    for name, q in quantities.QUANTITIES.items():
        if q.formula is not None:
            assert set(q.formula.reads()) <= seen, name
        seen.add(name)
    for name, formula in quantities.PERIODIC.items():
        assert set(formula.reads()) <= set(quantities.QUANTITIES), name


def test_each_quantity_s_unit_and_sense_are_the_table_s():
    assert quantities.unit("speed") == "m/s" and quantities.sense("speed") == "maximise"
    assert quantities.unit("f_c") == "Hz" and quantities.unit("L_rail") == "m"
    assert quantities.unit("no such name", "") == ""
    with pytest.raises(KeyError, match="velocity"):
        quantities.unit("velocity")
    assert {q.sense for q in quantities.QUANTITIES.values()} == {None, "maximise", "minimise"}
    # a CSV's k is the step's index; a design's k the spring's stiffness it varies
    assert quantities.unit("k") == "" and problem.unit("k") == "N/m"
    assert problem.unit("speed_min") == "m/s" and problem.unit("fold_margin") == "range"
    assert problem.OBJECTIVES == ("speed", "cost_of_transport", "specific_resistance",
                                  "total_cost_of_transport")


#: Units that mark a table of units.
UNIT_WORDS = {"m/s", "J", "W", "N", "Hz"}


def _unit_tables(tree):
    """The dict literals of ``tree`` that map a quantity's name to its unit, or to a
    tuple holding it, with the line of each."""
    for node in ast.walk(tree):
        if not isinstance(node, ast.Dict):
            continue
        for key, value in zip(node.keys, node.values):
            if not (isinstance(key, ast.Constant) and key.value in quantities.QUANTITIES):
                continue
            cells = value.elts if isinstance(value, ast.Tuple) else [value]
            if any(isinstance(c, ast.Constant) and c.value in UNIT_WORDS for c in cells):
                yield key.value, node.lineno


def test_no_module_but_core_quantities_keeps_a_table_of_quantities_units():
    """Every dict literal of the package that maps a quantity of the table to a unit
    (m/s, J, W, N, Hz) or a tuple with one is core/quantities.py's: the units of the
    design, the options and the CSV sidecars are read from it."""
    found = []
    for path in sorted(SOURCE.rglob("*.py")):
        if path.name == "quantities.py" and path.parent.name == "core":
            continue
        found += [f"{path.relative_to(SOURCE)}:{line}: {name}"
                  for name, line in _unit_tables(ast.parse(path.read_text()))]
    assert not found, found


def test_the_scan_finds_a_table_of_units():
    source = 'OBJECTIVES = {"speed": ("maximise", "m/s")}\nUNITS = {"u_peak": "N"}\n'
    assert [name for name, _ in _unit_tables(ast.parse(source))] == ["speed", "u_peak"]


def test_the_efficiency_and_the_sensitivities_give_the_gait_quantities_of_the_table():
    assert {f.name for f in fields(Efficiency)} == {"n_steps", *quantities.GAIT}
    assert QUANTITIES == quantities.GAIT
