"""Every row of `crw questions` that reports an optimum is a KKT point to
optimizer.EDGE (1e-6 of the objective's gradient left unexplained by the active
constraints), or names the one non-smooth condition that ends the gait beyond it and why
the optimiser cannot model it (edge.WHY): the gait's edge where lambda2 reaches 0
(a grazing of the lift-off guard, Section 2.1), on the fold or off it."""
from dataclasses import replace
from pathlib import Path

import pytest

from crw_sym.design import answers, edge, questions
from crw_sym.design.optimizer import EDGE, optimize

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
