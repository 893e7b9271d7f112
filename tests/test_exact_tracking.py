"""The fast path (tracking error in closed form, only theta1 integrated) against the general path.

Eqs (24)-(26) make L_c_dd = v exactly (test_derivation), so between impacts
e = L_d - L_c obeys e'' + K_D e' + K_P e = 0; the kernel's fast path uses its
closed form. Both paths must describe the same walker, for every damping case.
"""
import numpy as np
import pytest

from crw_sym import Params, simulate

T_SAMPLES = np.linspace(0.0, 9.0, 500)


@pytest.mark.parametrize("K_D", [40.0, 100.0, 300.0],
                         ids=["under-damped", "critical (Table 1)", "over-damped"])
def test_fast_and_general_paths_give_the_same_run(K_D):
    p = Params(f_c=3.0, K_D=K_D)
    fast, general = (simulate(p, 10.0, rtol=1e-12, atol=1e-12, exact_tracking=exact,
                              t_samples=T_SAMPLES) for exact in (True, False))
    assert fast.status == general.status == "walking" and len(fast.steps) == len(general.steps)
    np.testing.assert_allclose(fast.steps["t_impact"], general.steps["t_impact"], rtol=0,
                               atol=1e-10)
    np.testing.assert_allclose(fast.steps["L_c_d_plus"], general.steps["L_c_d_plus"], rtol=0,
                               atol=1e-9)
    # lambda2 on the fast path is the compact form under tracking (crw_lambda2_zero_dynamics)
    for name, atol in (("L_c", 1e-10), ("L_c_d", 1e-8), ("e", 1e-10), ("u", 1e-6),
                       ("lambda2", 1e-6)):
        np.testing.assert_allclose(fast.sample(name), general.sample(name), rtol=0, atol=atol,
                                   err_msg=name)


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_impact_times_converge_as_the_tolerance_shrinks(exact):
    """DOP853 with error-per-step control: the global error falls with rtol at every
    step of the tolerance, by at least 1e4 over six decades, to below 1e-10 s at 1e-11."""
    p = Params(f_c=3.0)
    ref = simulate(p, 10.0, rtol=1e-13, atol=1e-13, exact_tracking=exact).steps["t_impact"]
    err = [np.abs(simulate(p, 10.0, rtol=tol, atol=tol, exact_tracking=exact).steps["t_impact"]
                  - ref).max() for tol in (1e-5, 1e-7, 1e-9, 1e-11)]
    assert all(a > 2 * b for a, b in zip(err, err[1:])), err
    assert err[0] > 1e4 * err[-1] and err[-1] < 1e-10, err


@pytest.mark.parametrize("exact", [True, False], ids=["fast path", "general path"])
def test_every_minimum_of_L_c_is_found_even_inside_the_post_impact_transient(exact):
    """At m_c = 1 kg, f_c = 3.5 Hz, phi = 0.134 the jump of L_c-dot at impact (Eq 20)
    makes L_c-dot cross zero twice within ~20 ms, inside one ~50-ms Taylor step; the
    extrema of L_c-dot are events, so the pair is split and its minimum of L_c kept.
    Every upward zero of L_c-dot on a 1e-5-s grid is a recorded t_c, and no other."""
    p = Params(m_c=1.0, f_c=3.5, phi=0.134)
    run = simulate(p, 12.0, exact_tracking=exact)
    t = np.linspace(0.0, 12.0, 1_200_001)
    ld = simulate(p, 12.0, exact_tracking=exact, t_samples=t).sample("L_c_d")
    up = t[1:][(ld[:-1] < 0) & (ld[1:] >= 0)]
    s = run.steps
    t_c = np.concatenate([row["t_c"][:row["n_tc"]] for row in s])
    # upward zeros at impact instants are jumps of L_c-dot, not minima of L_c
    up = up[np.min(np.abs(up[:, None] - s["t_impact"][None, :]), axis=1) > 2e-5]
    assert len(t_c) == len(up) and np.abs(t_c - up).max() < 2e-5
    assert any(row["n_tc"] and row["t_c"][0] - row["t_start"] < 0.02 for row in s)  # the case


@pytest.mark.parametrize("K_D", [40, 100, 300], ids=["under-damped", "critical", "over-damped"])
def test_the_closed_form_tracking_error_is_sympys_solution_of_the_error_law(K_D):
    """Before the first impact the fast path's e = L_d - L_c is the solution that
    sympy's dsolve gives of e'' + K_D e' + K_P e = 0 (Eqs 24-25) from e(0), e'(0)."""
    import sympy as sp
    p = Params(f_c=3.0, K_D=float(K_D))
    x0 = [p.phi - p.alpha, 0.002, 4.0, 2 * np.pi * 3.0 * 0.03 - 0.02]     # lambda2 > 0
    t_first = simulate(p, 1.0, x0=x0).steps["t_impact"][0]
    ts = np.linspace(0.0, t_first, 400, endpoint=False)
    run = simulate(p, 1.0, x0=x0, t_samples=ts)
    t, e = sp.Symbol("t"), sp.Function("e")
    e0, e_d0 = -sp.Rational(1, 500), sp.Rational(1, 50)
    law = sp.Eq(e(t).diff(t, 2) + K_D * e(t).diff(t) + 2500 * e(t), 0)
    solution = sp.dsolve(law, e(t), ics={e(0): e0, e(t).diff(t).subs(t, 0): e_d0}).rhs
    want = sp.lambdify(t, solution, "mpmath")
    np.testing.assert_allclose(run.sample("e"), [float(want(v)) for v in ts], rtol=0,
                               atol=1e-15)
