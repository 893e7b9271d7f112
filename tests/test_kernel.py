"""The compiled hybrid stepper against the independent scipy reference (tests/reference.py)."""
import numpy as np
import pytest

from reference import PARAM_NAMES, TABLE1, initial_state, simulate_reference

kernel = pytest.importorskip("crw_sym._kernel")
ffi, lib = kernel.ffi, kernel.lib


def run_kernel(params, t_end, rtol=1e-12, atol=1e-12, max_steps=1000):
    p = ffi.new("double[]", [params[n] for n in PARAM_NAMES])
    x0 = ffi.new("double[]", list(initial_state(params)))
    steps = ffi.new("crw_step_t[]", max_steps)
    run = ffi.new("crw_run_t *")
    lib.crw_run(p, x0, 0.0, t_end, rtol, atol, max_steps, steps, run)
    return run, [steps[i] for i in range(min(run.n_steps, max_steps))]


def test_impact_times_agree_with_the_scipy_reference_in_an_entrained_case():
    """f_c = 3.0 Hz (Fig 4): the first impacts within 1e-8 s of scipy DOP853 at rtol 1e-12."""
    params = dict(TABLE1, f_c=3.0)
    ref = simulate_reference(params, 5.0)
    run, steps = run_kernel(params, 5.0)
    assert run.status == lib.CRW_T_END
    t_k = np.array([s.t_impact for s in steps])
    assert len(t_k) == len(ref["impact_times"])
    np.testing.assert_allclose(t_k, ref["impact_times"], atol=1e-8, rtol=0)
    np.testing.assert_allclose([s.theta1_d_plus for s in steps], ref["theta1_d_plus"], rtol=1e-8)


def test_every_step_records_mid_stance_and_a_minimum_of_L_c():
    params = dict(TABLE1, f_c=3.0)
    _, steps = run_kernel(params, 10.0)
    for s in steps[5:]:
        assert s.t_start < s.t_w < s.t_impact
        assert s.n_tc >= 1 and all(s.t_start <= s.t_c[i] <= s.t_impact for i in range(s.n_tc))
        assert s.lambda2_min > 0


def test_a_weak_start_falls_backward():
    params = dict(TABLE1, f_c=3.0)
    p = ffi.new("double[]", [params[n] for n in PARAM_NAMES])
    x0 = ffi.new("double[]", [params["phi"] - params["alpha"], 0.0, 1.0, 2 * np.pi * 3 * 0.03])
    steps = ffi.new("crw_step_t[]", 10)
    run = ffi.new("crw_run_t *")
    lib.crw_run(p, x0, 0.0, 5.0, 1e-10, 1e-10, 10, steps, run)
    ref = simulate_reference(params, 5.0, x0=list(x0))
    assert run.status == lib.CRW_FELL_BACKWARD and ref["status"] == "fell_backward"
    assert abs(run.t_final - ref["t_fail"]) < 1e-8
