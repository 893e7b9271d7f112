"""Every row of `crw questions` that reports an optimum is a KKT point to
optimizer.EDGE (1e-6 of the objective's gradient left unexplained by the active
constraints), or names the one non-smooth condition that ends the gait beyond it and why
the optimiser cannot model it (edge.WHY): the gait's edge where lambda2 reaches 0
(a grazing of the lift-off guard, Section 2.1), on the fold or off it."""
from dataclasses import replace

import pytest

from crw_sym.design import edge, questions
from crw_sym.design.optimizer import EDGE, optimize


def explained(row: dict) -> bool:
    """``row`` reports no optimum, or a KKT point, or names its edge with the reason."""
    residual = row.get("KKT residual")
    if residual is None or residual <= EDGE:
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


@pytest.mark.slow
@pytest.mark.parametrize("part", [questions.question1_pair, questions.question1_all,
                                  questions.question2, questions.question3,
                                  questions.question4],
                         ids=lambda f: f.__name__)
def test_every_row_of_the_questions_is_a_kkt_point_or_names_its_edge(part):
    rows = part(workers=2)
    assert rows and all(explained(r) for r in rows), \
        [(r.get("KKT residual"), r.get("binds")) for r in rows if not explained(r)]
