"""Sanity checks of the independent reference simulator (tests/support/reference.py).

Table 1 parameters with f_c = 3.0 Hz, initial condition Eq. (27): Section 3
(Fig. 4) reports a gait entrained to the wobbling motion.
"""
import numpy as np
import pytest
from reference import TABLE1, initial_state, restitution, simulate_reference

P3 = dict(TABLE1, f_c=3.0)
T_END = 5.0


@pytest.fixture(scope="module")
def run_3hz():
    return simulate_reference(P3, T_END)


def test_walks_and_entrains_to_3hz(run_3hz):
    r = run_3hz
    assert r["status"] == "t_end" and r["t_fail"] is None
    ti = r["impact_times"]
    assert ti.size >= 12                     # ~15 steps in 5 s
    periods = np.diff(ti)
    # After the transient the step period locks to 1/f_c (Sec. 3, Fig. 4).
    np.testing.assert_allclose(periods[-4:], 1.0 / P3["f_c"], rtol=0.10)
    # Eq. (22): theta1_d+ = R(alpha, beta) theta1_d- at every impact.
    np.testing.assert_allclose(r["theta1_d_plus"] / r["theta1_d_minus"],
                               restitution(P3), rtol=1e-12)
    # Eq. (20): L_c_d jumps up at every impact, since theta1_d- > 0.
    assert np.all(r["theta1_d_minus"] > 0)
    assert np.all(r["L_c_d_plus"] > r["L_c_d_minus"])


def test_impact_times_converge_in_rtol():
    a = simulate_reference(P3, T_END, rtol=1e-9, atol=1e-9)
    b = simulate_reference(P3, T_END, rtol=1e-11, atol=1e-11)
    assert a["status"] == b["status"] == "t_end"
    assert a["impact_times"].size == b["impact_times"].size
    assert np.max(np.abs(a["impact_times"] - b["impact_times"])) < 1e-6
    assert b["nfev"] > a["nfev"]


def test_slow_start_falls_backward():
    # theta1_d(0) = 1 rad/s cannot carry the wheel over mid-stance.
    x0 = initial_state(P3)
    x0[2] = 1.0
    r = simulate_reference(P3, T_END, x0=x0)
    assert r["status"] == "fell_backward"
    assert r["impact_times"].size == 0
    assert 0.0 < r["t_fail"] < 1.0
    np.testing.assert_allclose(r["x_final"][0], P3["phi"] - P3["alpha"], atol=1e-9)


def test_the_reference_is_built_from_the_print_not_from_the_derivation():
    """Its equations come from the hand transcription (paper_printed.py), so a wrong
    derived expression and a kernel built from it would both disagree with it; of the
    project it imports only derive.symbols, the names of the symbols."""
    import ast
    from pathlib import Path

    source = (Path(__file__).parent / "support" / "reference.py").read_text()
    tree = ast.parse(source)
    imported = {alias.name if isinstance(node, ast.Import) else f"{node.module}.{alias.name}"
                for node in ast.walk(tree) if isinstance(node, (ast.Import, ast.ImportFrom))
                for alias in node.names}
    assert {m for m in imported if m.startswith(("derive", "crw_sym"))} == {"derive.symbols"}
    assert "paper_printed" in imported and "expressions.json" not in source
