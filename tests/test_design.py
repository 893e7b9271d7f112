"""The design optimiser (crw_sym.design) on a problem whose answer is known: the 1:1 gait
of the tracking drive walks one step per forcing period, so its speed is f_c times the
step length and the fastest gait under a force limit lies where its peak |u| meets the
limit; the KKT multiplier of that limit is the derivative of the optimum in the limit."""
from pathlib import Path

import pytest

from crw_sym import Params
from crw_sym.core.descriptors import step_length
from crw_sym.design import answers, questions
from crw_sym.design.optimizer import NoFeasibleDesign, optimize

#: Between f_c = 2.5 Hz (peak |u| about 54 N) and 3 Hz (about 58 N) on Table 1's walker.
U_MAX = 56.0
VARY = {"f_c": (2.0, 3.2)}


def fastest(u_max, workers=1):
    return optimize("speed", VARY, constraints={"u_max": u_max}, grid=4, workers=workers)


@pytest.fixture(scope="module")
def optimum():
    return fastest(U_MAX)


def test_the_fastest_1_1_gait_under_a_force_limit_is_where_its_peak_force_meets_the_limit(
        optimum):
    assert optimum.active == ("force",)
    assert optimum.efficiency.u_peak == pytest.approx(U_MAX, abs=1e-6)
    assert optimum.value == pytest.approx(optimum.x["f_c"] * step_length(Params()), rel=1e-9)
    assert 2.5 < optimum.x["f_c"] < 3.0
    assert optimum.constraints["stability"] > 0 and optimum.constraints["lambda2"] > 0


def test_the_force_limits_multiplier_is_the_derivative_of_the_optimum_in_the_limit(optimum):
    h = 0.5
    derivative = (fastest(U_MAX + h).value - fastest(U_MAX - h).value) / (2 * h)
    assert optimum.multiplier_units["force"] == "m/s per N"
    assert optimum.multipliers["force"] > 0
    assert optimum.multipliers["force"] == pytest.approx(derivative, rel=1e-3)
    assert optimum.kkt_residual < 1e-6


def test_the_answer_is_the_same_for_any_number_of_workers(optimum):
    again = fastest(U_MAX, workers=2)
    assert again.x == optimum.x and again.value == optimum.value
    assert again.locals == optimum.locals


def test_the_run_from_eq_27_settles_on_the_optimal_gait_and_so_do_most_starts_about_it(
        optimum):
    assert optimum.reached_from_eq27 is True        # Eq (27) finds the 1:1 gait below 3 Hz
    assert 0.5 < optimum.basin_fraction <= 1.0


def test_a_limit_no_gait_of_the_grid_meets_is_refused_with_the_closest_point():
    with pytest.raises(NoFeasibleDesign, match="closest grid point") as e:
        optimize("speed", VARY, constraints={"u_max": 10.0}, grid=3, workers=1)
    assert e.value.closest is not None and e.value.closest.gait is not None


@pytest.mark.parametrize("objective, vary, constraints, match", [
    ("speed", {"f_cc": (2.0, 3.0)}, None, "'f_cc': unknown parameter; must be one of m1"),
    ("speed", {"f_c": (2.0, 300.0)}, None, r"vary\['f_c'\] = 300.0: must lie in \[0, 100\] Hz"),
    ("speed", {"f_c": (3.0, 2.0)}, None, r"vary\['f_c'\] = \(3.0, 2.0\): low must be < high"),
    ("sped", {"f_c": (2.0, 3.0)}, None, "objective = 'sped': unknown; must be one of speed"),
    ("speed", {"f_c": (2.0, 3.0)}, {"u_mx": 5.0}, "'u_mx' = 5.0: unknown constraint; must be "
     "one of rho"),
    ("speed", {"f_c": (2.0, 3.0)}, {"rho": -1.0}, r"rho = -1.0: must lie in \(0, inf\)"),
])
def test_bad_input_is_refused_naming_the_thing_its_value_and_what_is_allowed(
        objective, vary, constraints, match):
    with pytest.raises(ValueError, match=match):
        optimize(objective, vary, constraints=constraints, grid=3)


def test_a_grid_of_the_wrong_size_is_refused():
    with pytest.raises(ValueError, match="must be one size or 1 sizes"):
        optimize("speed", VARY, grid=(3, 3))
    with pytest.raises(ValueError, match=r"grid = 1: must be an integer in \[2, inf\)"):
        optimize("speed", VARY, grid=1)


def test_a_search_made_over_other_bounds_is_refused():
    from crw_sym.design.grid import grid_search
    found = grid_search(Params(), (("f_c", (2.0, 3.0)),), (1, 1), 3, workers=1)
    with pytest.raises(ValueError, match="grid: searched over"):
        optimize("speed", VARY, grid=found)


def test_a_question_table_renders_as_markdown_with_every_column_in_order():
    table = answers.markdown_table([{"u_max [N]": 50.0, "speed [m/s]": None},
                                      {"u_max [N]": 60.0, "speed [m/s]": 0.3838123, "f_c": 3}])
    assert table.splitlines() == ["| u_max [N] | speed [m/s] | f_c |", "|---|---|---|",
                                  "| 50 | - | - |", "| 60 | 0.3838 | 3 |"]


def test_the_prototypes_fastest_gait_is_no_slower_under_a_looser_force_limit():
    """Nominal and robust alike, a looser force limit is never slower: question 4 as saved
    in docs/questions.json, which tests/test_docs.py holds to be what this code computes
    (its fingerprint), so that the minutes of question 4 are not spent twice."""
    saved = answers.load_answers(Path(__file__).resolve().parents[1] / "docs" / "questions.json")
    assert saved["fingerprint"] == answers.answers_fingerprint()
    rows = saved["tables"][4]
    for design in ("nominal", "robust"):
        these = [r for r in rows if r["design"] == design]
        speeds = [r["speed [m/s]"] or 0.0 for r in these]
        assert [r["u_max [N]"] for r in these] == list(questions.Q4_LIMITS)
        assert all(b >= a - 1e-9 for a, b in zip(speeds, speeds[1:])), (design, speeds)


def test_the_saved_answers_are_the_same_bytes_whichever_task_ends_first(monkeypatch, tmp_path):
    """The records beside the tables (question 1's boundaries, question 5's level ground)
    are saved in the order of their names, not in the order the tasks end."""
    def answer(number, part=0, workers=None):
        record = {1: "boundaries", 5: "level_ground"}[number]
        return [{"question": number, "part": part}], {record: part}, 0.0
    monkeypatch.setattr(answers, "answer", answer)
    saved = []
    for order in (answers.LONGEST_FIRST, answers.LONGEST_FIRST[::-1]):
        monkeypatch.setattr(answers, "LONGEST_FIRST", order)
        path = answers.save_answers(answers.answers((5, 1), workers=1), tmp_path / "a.json")
        saved.append(path.read_bytes())
    assert saved[0] == saved[1]
    assert list(answers.load_answers(tmp_path / "a.json")) == ["fingerprint", "tables",
                                                                "boundaries", "level_ground"]
