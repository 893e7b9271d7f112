"""The largest Lyapunov exponent of the return map: zero on a torus, positive in chaos,
log |mu| at a stable gait (its Floquet multiplier, an independent route)."""
import math

import numpy as np
import pytest

from crw_sym import Params
from crw_sym.gait.lyapunov import N_SIGMA, N_STEPS, kind_of, largest_exponent
from crw_sym.gait.orbits import find_gait
from crw_sym.gait.recorded import recorded_run, run_point


def after_transient(params):
    return recorded_run(params, 100.0, 20, 1e-9).z_after_impact()


def test_a_stable_one_to_one_gait_contracts_at_its_largest_floquet_multiplier():
    gait = find_gait(Params(f_c=3.0, m_c=1.0), 1, 1)
    e = largest_exponent(gait.params, gait.z)
    assert e.kind == "converging"
    assert e.value == pytest.approx(math.log(abs(gait.multipliers[0])), abs=2 * e.error)


def test_an_unlocked_gait_below_the_natural_frequency_is_quasi_periodic():
    """m_c = 0.1 kg, f_c = 1.0 Hz: f_w near its natural 1.615 Hz, modulated by the
    forcing (the dense band of Fig 6 below 1.2 Hz); the exponent stays zero over four
    times the steps."""
    p = Params(m_c=0.1, f_c=1.0)
    for n in (N_STEPS, 4 * N_STEPS):
        e = largest_exponent(p, after_transient(p), n)
        assert e.kind == "quasi-periodic" and abs(e.value) <= N_SIGMA * e.error < 0.01


def test_the_unlocked_gait_at_2_55_hz_for_0_1_kg_is_chaotic():
    p = Params(m_c=0.1, f_c=2.55)
    e = largest_exponent(p, after_transient(p))
    assert e.kind == "chaotic" and e.value > 0.1 and e.steps == 4 * N_STEPS


def test_the_verdict_is_the_exponent_in_errors():
    assert kind_of(0.1, 0.01) == "chaotic"
    assert kind_of(0.02, 0.01) == "quasi-periodic"
    assert kind_of(-0.1, 0.01) == "converging"
    with pytest.raises(ValueError, match="multiple of"):
        largest_exponent(Params(), np.zeros(4), 150)


def test_a_sweep_record_carries_the_exponent_of_unlocked_runs_only():
    locked = run_point(Params(m_c=1.0, f_c=3.0), 100.0, 20, 1e-9, lyapunov_steps=N_STEPS)
    unlocked = run_point(Params(m_c=0.1, f_c=1.0), 100.0, 20, 1e-9, lyapunov_steps=N_STEPS)
    assert locked["lyapunov"] is None and locked["gait"] == ""
    assert unlocked["gait"] == "quasi-periodic" and unlocked["lyapunov_error"] > 0
