"""The reduction itself: the full 10-DOF constrained system of Eq (6), integrated
numerically from the record's M, h, J, Jdot qdot with small wheel inertias, follows
the reduced model of Eq (10) over one stance."""
import math

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from crw_sym import Params, simulate
from derive import symbols as S
from derive.record import load

I_SMALL = 1e-9


def test_ten_dof_stance_matches_the_reduced_model():
    rec = {k: v for k, (_, v) in load().items()}
    p = Params(f_c=3.0)
    num = {S.m1: p.m1, S.m2: p.m1, S.m3: p.m3, S.m_c: p.m_c, S.L: p.L, S.L3: p.L3, S.g: p.g,
           S.I1: I_SMALL, S.I2: I_SMALL, S.m_w: p.m_w, S.phi: p.phi, S.alpha: p.alpha,
           S.A_m: p.A_m, S.f_c: p.f_c, S.K_P: p.K_P, S.K_D: p.K_D}
    args = [*S.q, *S.q_d, S.u]
    f_M = sp.lambdify(args, rec["M"].subs(num))
    f_h = sp.lambdify(args, rec["h"].subs(num))
    f_J = sp.lambdify(args, rec["J"].subs(num))
    f_Jdq = sp.lambdify(args, rec["J_d_q_d"].subs(num))
    desired = {S.L_d: rec["L_d"], S.L_d_d: rec["L_d_d"], S.L_d_dd: rec["L_d_dd"]}
    f_u = sp.lambdify([S.t, *S.x_reduced], rec["u_control"].subs(desired).subs(num))
    Smat = np.array(rec["S"], dtype=float).ravel()

    def rhs(t, y):
        q, qd = y[:10], y[10:]
        u = f_u(t, q[2], q[9], qd[2], qd[9])                   # Eqs (24)-(26)
        a = (*q, *qd, u)
        M, J = np.array(f_M(*a), float), np.array(f_J(*a), float)
        K = np.block([[M, -J.T], [J, np.zeros((8, 8))]])       # Eqs (1), (3)
        b = np.concatenate([Smat * u - np.array(f_h(*a), float).ravel(),
                            -np.array(f_Jdq(*a), float).ravel()])
        return np.concatenate([qd, np.linalg.solve(K, b)[:10]])

    th, thd, Lcd = p.phi - p.alpha, 4.0, 2 * math.pi * p.f_c * p.A_m
    hub = np.array([p.L * math.sin(th), p.L * math.cos(th)])
    x3, z3 = hub + p.L3 * np.array([math.cos(p.phi), -math.sin(p.phi)])
    q0 = [0, 0, th, 2 * p.L3 * math.cos(p.phi), -2 * p.L3 * math.sin(p.phi), th, x3, z3, p.phi, 0]
    qd0 = np.array(rec["q_d_constrained"].subs({S.theta1: th, S.theta1_d: thd, S.L_c_d: Lcd,
                                                S.L: p.L}), dtype=float).ravel()
    t_end = 0.2                                                 # before the first impact
    full = solve_ivp(rhs, (0, t_end), np.concatenate([q0, qd0]), method="DOP853",
                     rtol=1e-11, atol=1e-12).y[:, -1]
    reduced = simulate(p, t_end, rtol=1e-12, atol=1e-12, t_samples=[t_end])
    got = full[[2, 9, 12, 19]]                                  # theta1, L_c, their rates
    want = reduced.samples[0, 1:5]
    # I = 1e-9 kg m^2 perturbs the motion at O(I / (m L^2)) ~ 1e-8: measured 1.8e-8 relative.
    np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-8)
    assert abs(full[5] - full[2]) < 1e-8 and abs(full[8] - p.phi) < 1e-8   # theta2, theta3
