"""The compiled hybrid stepper, through simulate(), against the independent scipy reference."""
import math

import numpy as np
from reference import TABLE1, simulate_reference

from crw_sym import Params, simulate


def test_table1_of_the_reference_is_the_default_params():
    p = Params()
    assert TABLE1["m_w"] == p.m_w and TABLE1["alpha"] == p.alpha and TABLE1["phi"] == p.phi


def test_impact_times_agree_with_the_scipy_reference_in_an_entrained_case():
    """f_c = 3.0 Hz (Fig 4): every impact of 5 s within 1e-8 s of scipy DOP853 at rtol 1e-12."""
    ref = simulate_reference(dict(TABLE1, f_c=3.0), 5.0)
    run = simulate(Params(f_c=3.0), 5.0, rtol=1e-12, atol=1e-12)
    assert run.status == "walking" and ref["status"] == "t_end"
    assert len(run.steps) == len(ref["impact_times"])
    np.testing.assert_allclose(run.steps["t_impact"], ref["impact_times"], atol=1e-8, rtol=0)
    np.testing.assert_allclose(run.steps["theta1_d_plus"], ref["theta1_d_plus"], rtol=1e-8)
    np.testing.assert_allclose(run.steps["L_c_d_plus"], ref["L_c_d_plus"], rtol=1e-8, atol=1e-9)


def test_falling_backward_happens_when_the_reference_says():
    p = Params(f_c=3.0)
    x0 = [p.phi - p.alpha, 0.0, 1.0, 2 * math.pi * 3.0 * p.A_m]
    run = simulate(p, 5.0, x0=x0, rtol=1e-12, atol=1e-12)
    ref = simulate_reference(dict(TABLE1, f_c=3.0), 5.0, x0=x0)
    assert run.status == "fell_backward" and ref["status"] == "fell_backward"
    assert abs(run.t_final - ref["t_fail"]) < 1e-8


def test_every_step_records_a_minimum_of_L_c():
    run = simulate(Params(f_c=3.0), 10.0)
    for s in run.steps[5:]:
        n = s["n_tc"]
        assert n >= 1 and np.all((s["t_start"] <= s["t_c"][:n]) & (s["t_c"][:n] <= s["t_impact"]))
