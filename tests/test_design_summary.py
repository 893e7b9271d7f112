"""The design section's prose summary (design.answers.summary): every number rounded as a
reader reads it, and level ground said whichever way its answer went."""
import re
from pathlib import Path

from crw_sym.design import answers, questions

GAIT = {"searched": "fastest under ...: Fourier drive", "speed [m/s]": 0.39244237375711627,
        "period [s]": 0.5851048061395254, "n_steps": 2, "basin share": 0.08333333333333333}
BOUND = {"searched": "bound of derive/level_ground.py for this walker",
         "binds": "not ruled out: returned 0.608 J against the least loss 0.0845 J"}


def test_a_level_ground_gait_is_said_with_its_speed_period_and_the_bound_admitting_it():
    text = answers.summary({"tables": {5: [GAIT, BOUND]}})
    assert "On level ground the Fourier drive walks at 0.392 m/s (period 0.5851 s, 2 steps, " \
           "basin share 0.08)." in text
    assert "The energy bound for level walking: not ruled out: returned 0.608 J" in text
    assert not re.search(r"\d\.\d{6,}", text), text


def test_question_5s_gait_rows_carry_the_period_and_the_steps_as_numbers():
    answer = {"params": {k: 0.01 for k in ("f_c", "L_0", "a1", "a2", "a3", "b1", "b2", "b3",
                                           "L_rail", "u_max")},
              "speed": 0.39, "period": 0.5851048061395254, "steps": 2,
              "multiplier_moduli": [0.5], "lambda2_min": 1.0, "u_peak": 10.0, "basin_fraction": 0.5,
              "bound": {"walks": True, "least_stroke": 0.006}}
    row = questions._level_rows(answer)[0]
    assert row["period [s]"] == 0.5851048061395254 and row["n_steps"] == 2
    assert "period 0.5851 s, 2 steps, " in answers.summary({"tables": {5: [row]}})


def test_a_gait_row_of_older_answers_is_said_without_its_text_period():
    older = dict(GAIT, **{"period [s]": "0.5851 (2 steps)"})
    del older["n_steps"]
    text = answers.summary({"tables": {5: [older]}})
    assert "walks at 0.392 m/s (basin share 0.08)." in text


def test_a_bound_that_rules_level_walking_out_is_the_finding():
    ruled_out = dict(BOUND, binds="ruled out: returned 0.01 J against the least loss 0.08 J")
    text = answers.summary({"tables": {5: [ruled_out]}})
    assert "walks at" not in text
    assert "The energy bound for level walking: ruled out: returned 0.01 J" in text


def test_the_saved_answers_summary_rounds_every_number():
    found = answers.load_answers(Path(__file__).parents[1] / "docs" / "questions.json")
    assert not re.search(r"\d\.\d{6,}", answers.summary(found))
