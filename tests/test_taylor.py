"""The generated Taylor recurrence of the zero dynamics against sympy's own series."""
import random

import sympy as sp

from crw_sym import Params
from crw_sym._kernel import ffi, lib
from derive import symbols as S
from derive.record import load


def test_the_taylor_coefficients_solve_the_zero_dynamics_order_by_order():
    """theta'' = F(theta, v): with theta = sum Y_k t^k and v = sum V_k t^k, the
    coefficient of t^(k-2) of F equals k (k - 1) Y_k, here up to k = 9."""
    rng = random.Random(3)
    order = 9
    p = Params(m_c=0.7, f_c=2.0, phi=0.09)
    y0, yd0 = 0.21, 2.7
    V = [rng.uniform(-20, 20) for _ in range(order)]
    out = ffi.new("double[]", order + 1)
    out[0], out[1] = y0, yd0
    C = ffi.new("double[]", lib.CRW_ZERO_DYNAMICS_TAYLOR_NC)
    lib.crw_zero_dynamics_taylor_constants(p.kernel_array(), C)
    lib.crw_zero_dynamics_taylor(ffi.new("double[]", V), order, C, out)
    t = sp.Symbol("t")
    F = load()["theta1_dd_zero_dynamics"][1].subs(
        {S.m_w: p.m_w, S.m_c: p.m_c, S.L: p.L, S.g: p.g, S.phi: p.phi})
    Y = [sp.Float(y0, 30), sp.Float(yd0, 30)]
    v_t = sum(sp.Float(c, 30) * t ** k for k, c in enumerate(V))
    for k in range(2, order + 1):
        theta_t = sum(c * t ** j for j, c in enumerate(Y))
        series = sp.series(F.subs({S.theta1: theta_t, S.v: v_t}), t, 0, k - 1).removeO()
        Y.append(series.coeff(t, k - 2) / (k * (k - 1)))
    for k in range(2, order + 1):
        assert abs(out[k] - float(Y[k])) <= 1e-12 * max(1.0, abs(float(Y[k]))), k


def test_the_taylor_basis_of_v_is_the_series_of_eq_25_along_its_two_odes():
    """crw_outer_loop_basis: the i-th basis vector is the Taylor series of
    v = L_d'' + K_D e' + K_P e (Eq 25) for L_d'' = -(2 pi f_c)^2 L_d (Eq 26) and
    e'' + K_D e' + K_P e = 0, started from the i-th of (L_d, L_d', e, e') at one."""
    order = 12
    p = Params(f_c=2.5, K_D=120.0, K_P=2500.0)
    VB = ffi.new("double[]", 4 * (lib.CRW_TAYLOR_MAX + 1))
    lib.crw_outer_loop_basis(p.kernel_array(), VB)
    t, w = sp.Symbol("t"), 2 * sp.pi * sp.Rational(5, 2)
    e = sp.Function("e")
    law = sp.Eq(e(t).diff(t, 2) + 120 * e(t).diff(t) + 2500 * e(t), 0)
    for i in range(4):
        L_d = int(i == 0) * sp.cos(w * t) + int(i == 1) * sp.sin(w * t) / w
        err = sp.dsolve(law, e(t), ics={e(0): int(i == 2),
                                        e(t).diff(t).subs(t, 0): int(i == 3)}).rhs
        v = L_d.diff(t, 2) + 120 * err.diff(t) + 2500 * err
        series = sp.series(v, t, 0, order).removeO()
        for k in range(order):
            want = float(series.coeff(t, k))
            got = VB[i * (lib.CRW_TAYLOR_MAX + 1) + k]
            assert abs(got - want) <= 1e-12 * max(1.0, abs(want)), (i, k)
