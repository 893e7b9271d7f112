"""Gait descriptors (Section 4.1) and the entrainment classification, on constructed
step records with known answers and on the model."""
import math
import re

import numpy as np
import pytest

from crw_sym import Params
from crw_sym.core.descriptors import (
    MAX_ORDER,
    PSI_READING,
    PSI_WINDOW,
    STEP_FIELDS,
    classify,
    describe,
    psi_field,
    rotation_number,
    step_length,
    walking_speed,
    wrap_psi,
)
from crw_sym.core.kernel import STEP_DTYPE
from crw_sym.core.simulate import Run
from crw_sym.gait.recorded import run_point

TABLE_1 = Params()


def constructed_run(t_impact, t_w, t_c, params=TABLE_1, t_w_vertical=math.nan):
    """A Run whose steps have the given impact times, t_w (both readings) and minima t_c."""
    steps = np.zeros(len(t_impact) - 1, dtype=STEP_DTYPE)
    steps["t_start"], steps["t_impact"] = t_impact[:-1], t_impact[1:]
    steps["t_w"], steps["t_w_vertical"] = t_w, t_w_vertical
    for k, tcs in enumerate(t_c):
        steps["n_tc"][k] = len(tcs)
        steps["t_c"][k, :len(tcs)] = tcs
    steps["lambda2_min"] = 5.0
    return Run("step_limit", t_impact[-1], np.zeros(4), steps, len(steps), 0, None, (), params)


def test_one_to_one_steps_give_T_f_w_psi_and_speed():
    f_c = 2.5
    t = np.arange(6) / f_c                                   # T = 0.4 s
    run = constructed_run(t, t[:-1] + 0.2, [[tk + 0.1] for tk in t[:-1]])
    d = describe(run)
    np.testing.assert_allclose(d["T"], 0.4)
    np.testing.assert_allclose(d["f_w"], 2.5)
    np.testing.assert_allclose(d["psi_floor_1"], 2 * math.pi * (0.1 - 0.2) / 0.4)   # -pi/2
    assert np.all(np.isnan(d["psi_floor_2"])) and np.all(d["n_tc"] == 1)
    np.testing.assert_allclose(d["speed"], 2 * 0.15 * math.sin(math.pi / 8) / 0.4)
    assert step_length(Params()) == pytest.approx(2 * 0.15 * math.sin(math.pi / 8))
    assert classify(d["t_impact"], f_c).kind == "1:1"


def test_one_to_two_steps_have_two_phases_either_side_of_t_w():
    """Fig 8: two minima of L_c per step, before and after t_w."""
    f_c = 3.5
    t = np.arange(6) * 2 / f_c
    T = 2 / f_c
    run = constructed_run(t, t[:-1] + T / 2, [[tk + 0.2 * T, tk + 0.7 * T] for tk in t[:-1]])
    d = describe(run)
    np.testing.assert_allclose(d["psi_floor_1"], 2 * math.pi * (0.2 - 0.5))
    np.testing.assert_allclose(d["psi_floor_2"], 2 * math.pi * (0.7 - 0.5))
    ent = classify(d["t_impact"], f_c)
    assert (ent.kind, ent.n, ent.m) == ("1:2", 1, 2)


def test_psi_under_each_reading_of_mid_stance_is_measured_from_its_own_t_w():
    """Section 4.1: psi from t_w (theta1 = phi, the text's) and from t_w_vertical
    (theta1 = 0, a little earlier in the step): the same minimum of L_c, two phases."""
    t = np.arange(6) * 0.4
    run = constructed_run(t, t[:-1] + 0.2, [[tk + 0.25] for tk in t[:-1]],
                          t_w_vertical=t[:-1] + 0.15)
    d = describe(run)
    np.testing.assert_allclose(d["psi_floor_1"], 2 * math.pi * 0.05 / 0.4)
    np.testing.assert_allclose(d["psi_vertical_1"], 2 * math.pi * 0.10 / 0.4)
    np.testing.assert_array_equal(d["t_w_vertical"], t[:-1] + 0.15)
    assert np.all(np.isnan(d["psi_vertical_2"]))


def test_psi_is_wrapped_to_one_window_and_named_by_its_reading():
    """A minimum of L_c late in the step after an early t_w is the same phase as one a
    little before t_w: psi lies in [-pi, pi) under both readings; no field is a bare
    psi_i."""
    t = np.arange(6) * 0.4
    run = constructed_run(t, t[:-1] + 0.02, [[tk + 0.38] for tk in t[:-1]],
                          t_w_vertical=t[:-1] + 0.01)
    d = describe(run)
    np.testing.assert_allclose(d["psi_floor_1"], 2 * math.pi * (0.36 / 0.4 - 1))
    np.testing.assert_allclose(d["psi_vertical_1"], 2 * math.pi * (0.37 / 0.4 - 1))
    assert not any(re.fullmatch(r"psi_\d", name) for name in STEP_FIELDS)
    assert psi_field(1) == f"psi_{PSI_READING}_1" == "psi_vertical_1"
    np.testing.assert_allclose(wrap_psi([math.pi, -math.pi, 3 * math.pi / 2]),
                               [-math.pi, -math.pi, -math.pi / 2])
    assert PSI_WINDOW == (-math.pi, math.pi)
    with pytest.raises(ValueError, match="reading"):
        psi_field(1, "text")


def test_walking_speed_is_distance_over_time_not_the_mean_of_step_speeds():
    t = np.concatenate([[0.0], np.cumsum([0.3, 0.5] * 5)])    # 10 steps in 4 s
    d = describe(constructed_run(t, t[:-1] + 0.1, [[] for _ in t[:-1]]))
    assert walking_speed(d, TABLE_1) == pytest.approx(10 * step_length(TABLE_1) / 4.0)
    assert np.mean(d["speed"]) > 1.06 * walking_speed(d, TABLE_1)  # (1/0.3 + 1/0.5)/2 * 0.4


def test_the_rotation_number_is_steps_per_forcing_period():
    t = np.arange(13) * 0.3                                 # 12 steps in 3.6 s
    assert rotation_number(t, 5 / 6 / 0.3) == pytest.approx(1.2)
    assert math.isnan(rotation_number(t, 0.0)) and math.isnan(rotation_number(t[:1], 1.0))


@pytest.mark.parametrize("pattern, f_c, kind", [
    ([0.3, 0.3], 1 / 0.3, "1:1"),
    ([0.2, 0.4], 1 / 0.3, "2:2"),            # period two, locked 1:1 on average
    ([0.2, 0.4], 1 / 0.6, "2:1"),            # two unequal steps in one forcing period
    ([0.25, 0.25, 0.25], 4 / 3 / 0.25, "3:4"),
    ([0.3, 0.3], 0.0, "natural"),
    ([0.2, 0.22, 0.24, 0.2, 0.24], 6 / 1.1, "5:6"),     # beyond order 4
    ([0.1] * 7, 12 / 0.7, "7:12"),                      # seven steps in twelve periods
    ([0.3], (MAX_ORDER + 1) / 0.3, "unlocked"),         # one step in 13 periods: too high
])
def test_periodic_step_sequences_are_classified(pattern, f_c, kind):
    t = np.concatenate([[0.0], np.cumsum(np.tile(pattern, 8))])
    assert classify(t, f_c).kind == kind


def test_a_sequence_locked_to_no_ratio_is_unlocked():
    golden = (1 + 5 ** 0.5) / 2
    k = np.arange(20)
    t = 0.5 * k + 0.05 * np.sin(2 * np.pi * golden * k)      # a quasi-periodic modulation
    assert classify(t, 2.0).kind == "unlocked"
    assert classify(t[:1], 2.0).kind == "none"


def test_a_drifting_gait_is_not_called_entrained():
    t = np.arange(21) * 0.4 * (1 + 1e-5)                       # 4e-6 s off per step
    assert classify(t, 2.5).kind == "unlocked"
    assert classify(t, 2.5, tol=1e-4).kind == "1:1"


@pytest.mark.parametrize("m_c, f_c, kind", [
    (1.0, 3.0, "1:1"),          # Fig 4
    (0.1, 3.5, "1:2"),          # Fig 8
    (1.0, 0.5, "unlocked"),     # f_c well below the natural f_w: modulated, not locked
    (1.0, 0.0, "natural"),
    (0.1, 1.95, "5:6"),         # five steps in six forcing periods, above order 4
])
def test_model_runs_are_classified_as_the_paper_describes(m_c, f_c, kind):
    result = run_point(Params(m_c=m_c, f_c=f_c), 100.0, 20, 1e-9)
    assert result["status"] == "walking" and len(result["steps"]) == 20
    assert result["entrainment"] == kind
