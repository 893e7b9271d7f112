"""Every row of `crw questions` that reports an optimum is a KKT point to
optimizer.EDGE (1e-6 of the objective's gradient left unexplained by the active
constraints), or names the one non-smooth condition that ends the gait beyond it and why
the optimiser cannot model it (edge.WHY): the gait's edge where lambda2 reaches 0
(a grazing of the lift-off guard, Section 2.1), on the fold or off it."""
from dataclasses import replace
from pathlib import Path

import pytest

from crw_sym.core.params import Params
from crw_sym.design import answers, edge, questions
from crw_sym.design.grid import grid_search
from crw_sym.design.optimizer import EDGE, NoFeasibleDesign, optimize
from crw_sym.design.problem import problem

#: The answers `make design` saved: the rows of `crw questions`, and the fingerprint of
#: the kernel and design code that computed them.
ANSWERS = Path(__file__).resolve().parent.parent / "docs" / "questions.json"


def explained(row: dict) -> bool:
    """``row`` reports no optimum (it has no KKT residual), or a KKT point, or names its
    edge with the reason. A residual of None is a saved non-finite one (the saved answers
    hold NaN as null): no KKT point."""
    if "KKT residual" not in row:
        return True
    residual = row["KKT residual"]
    if residual is not None and residual <= EDGE:
        return True
    binds = str(row.get("binds", ""))
    return any(f"{status}: {why}" in binds for status, why in edge.WHY.items())


@pytest.fixture(scope="module")
def optimum():
    """A KKT point: the fastest gait over f_c alone under peak |u| <= 56 N."""
    return optimize("speed", {"f_c": (2.0, 3.2)}, constraints={"u_max": 56.0}, grid=4,
                    workers=1)


def test_a_kkt_point_s_row_names_no_edge(optimum):
    row = questions._row(optimum)
    assert optimum.kkt_residual <= EDGE and not optimum.at_edge
    assert "edge" not in row["binds"] and explained(row)


@pytest.mark.parametrize("status", sorted(edge.WHY))
def test_a_row_left_above_the_tolerance_names_its_edge_and_why(optimum, status):
    """An optimum whose residual exceeds EDGE at a named edge says why it is no smooth
    constraint; one with no edge found beyond it (a stall) is not explained."""
    row = questions._row(replace(optimum, kkt_residual=10 * EDGE, edge=status))
    assert edge.WHY[status] in row["binds"] and explained(row)
    stalled = questions._row(replace(optimum, kkt_residual=10 * EDGE, edge="walks on"))
    assert not explained(stalled)


def test_the_cusp_of_the_fold_and_lift_off_is_named_as_such():
    assert edge.describe(edge.CUSP, why=True).startswith(
        "the gait's edge (lift_off on the fold: the stable gait's lambda2 falls as the square "
        "root of the distance from the fold")


def test_a_row_of_no_optimum_needs_nothing_and_a_non_finite_residual_is_no_kkt_point(
        optimum):
    """A search without a feasible gait (questions._none) reports no optimum; a residual
    saved as null (NaN) is explained only by a named edge, as a NaN one is."""
    assert explained({"speed [m/s]": None, "binds": "no feasible gait"})
    for residual in (float("nan"), None):
        row = {**questions._row(optimum), "KKT residual": residual}
        assert not explained(row)
        assert explained({**row, "binds": f"lift_off: {edge.WHY['lift_off']}"})


@pytest.mark.parametrize("number", [1, 2, 3, 4])
def test_every_row_of_the_questions_is_a_kkt_point_or_names_its_edge(number):
    """The rows of questions 1-4 as `make design` saved them (docs/questions.json), which
    are those of the code as it is: the saved fingerprint is that of today's kernel and
    design code (answers.answers_fingerprint; tests/test_docs.py holds it too), and the
    questions are deterministic (answers.answers; test_docs computes question 5 again
    against its saved table). Computing them again here took six minutes of both cores."""
    saved = answers.load_answers(ANSWERS)
    assert saved["fingerprint"] == answers.answers_fingerprint(), \
        "docs/questions.json is of other code: run `make design` and commit it"
    rows = saved["tables"][number]
    assert rows and all(explained(r) for r in rows), \
        [(r.get("KKT residual"), r.get("binds")) for r in rows if not explained(r)]


def _limits_searched(feasible_from, implied, limits=(40.0, 45.0, 50.0)):
    """questions._ascending over ``limits`` with a search feasible from ``feasible_from``
    [N] on (an optimum named by its limit and start), ``implied`` the tightest's verdict
    from a looser problem (or None): what it gives and the searches it makes."""
    calls = []

    def search(u, warm):
        calls.append(u)
        return f"optimum at {u} from {warm}" if u >= feasible_from else \
            NoFeasibleDesign(f"none at {u}", None, None)
    out = questions._ascending(list(limits), search, lambda u: implied)
    return [o if isinstance(o, str) else str(o) for o in out], calls


def test_the_limits_are_searched_in_ascending_order_each_from_the_optimum_below():
    out, calls = _limits_searched(45.0, None)
    assert out == ["none at 40.0", "optimum at 45.0 from None",
                   "optimum at 50.0 from optimum at 45.0 from None"]
    assert calls == [40.0, 45.0, 50.0]


def test_a_tightest_limit_that_a_looser_problem_rules_out_is_not_searched():
    out, calls = _limits_searched(45.0, NoFeasibleDesign("none, as nominal", None, None))
    assert out[0] == "none, as nominal" and calls == [45.0, 50.0]


def test_the_robust_tightest_limit_is_ruled_out_by_the_nominal_search_only():
    """_implied: no verdict for the nominal design, nor where a grid point is feasible;
    under 40 N (no grid point feasible) the nominal search has no feasible design, so the
    robust one has none, its closest grid point that of its own constraints."""
    prob = problem("speed", questions.Q1_VARY, None, (1, 1), Params())
    found = grid_search(Params(), prob.bounds, prob.gait, questions.Q1_GRID, workers=2)
    run = {"vary": questions.Q1_VARY, "base": Params(), "found": found, "workers": 2}
    assert questions._implied(40.0, margins={}, **run) is None
    assert questions._implied(80.0, margins=questions.ROBUST, **run) is None
    err = questions._implied(40.0, margins=questions.ROBUST, **run)
    robust = problem("speed", questions.Q1_VARY, {"u_max": 40.0, **questions.ROBUST}, (1, 1),
                     Params())
    points = [q for q in found.points if q.gait is not None]
    assert err.closest is min(points, key=robust.violation)
    assert "no feasible gait" in questions._none(err)["binds"]
