"""Hysteresis: carried from value to value, the 1:2 gait outlives the start of Eq (27)."""
from crw_sym import Params
from crw_sym.gait.continuation import continue_gait
from crw_sym.gait.hysteresis import hysteresis
from crw_sym.gait.orbits import find_gait


def test_the_up_pass_keeps_1_to_2_to_its_fold_and_the_down_pass_does_not():
    """m_c = 0.1 kg: from Eq (27) the walker falls above 4.2 Hz (procedure A), but the
    stable 1:2 gait lives on to its fold near 4.73 Hz; a sweep up carries it there."""
    up, down = hysteresis(Params(m_c=0.1), "f_c", 3.5, 5.0, 0.05)
    labels_up, labels_down = dict(zip(up.values, up.labels)), dict(zip(down.values, down.labels))
    assert all(labels_up[v] == "1:2" for v in up.values if v <= 4.70)
    assert labels_up[4.75] == "fell_backward"
    assert all(labels_down[v] == "fell_backward" for v in down.values if v >= 4.25)
    assert labels_down[4.2] == "1:2"
    fold = max(q.value for q in continue_gait(find_gait(Params(m_c=0.1, f_c=4.0), 1, 2), "f_c",
                                              stop=5.0, max_points=60).points)
    assert 4.70 < fold < 4.75


def test_a_bad_range_is_refused_with_its_values():
    import pytest
    with pytest.raises(ValueError, match=r"step = 0.0: must lie in \(0, inf\)"):
        hysteresis(Params(m_c=0.1), "f_c", 3.0, 4.0, 0.0)
    with pytest.raises(ValueError, match=r"hi = 3.0: must be > lo = 4.0"):
        hysteresis(Params(m_c=0.1), "f_c", 4.0, 3.0, 0.1)
