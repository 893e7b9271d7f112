"""The symbols of the paper, one place, named as the paper names them.

Generalised coordinates follow Eq. (1): q = [x1 z1 theta1 x2 z2 theta2 x3 z3
theta3 L_c]^T.  A trailing ``_d`` is a time derivative (``theta1_d`` is
theta1-dot), ``_dd`` the second one.  Every module of ``derive`` and every test
takes its symbols from here, so that an expression read back from
``generated/expressions.json`` compares equal to one built in a test.
"""
import sympy as sp

_POS = dict(positive=True)
_REAL = dict(real=True)

# Parameters (Table 1 and Section 2.1).  m1 and m2 are kept apart in the full
# model; the reduction shows that only m_w = m1 + m2 + m3 survives.
m1, m2, m3, m_c, m_w = sp.symbols("m1 m2 m3 m_c m_w", **_POS)
L, L3, g = sp.symbols("L L3 g", **_POS)
I1, I2 = sp.symbols("I1 I2", **_POS)          # wheel inertias, Eqs (29)-(30)
alpha = sp.Symbol("alpha", **_POS)            # half the inter-leg angle
phi = sp.Symbol("phi", **_REAL)               # slope angle
beta = sp.Symbol("beta", **_POS)              # m_c / m_w, Eq (22)
A_m, f_c, K_D, K_P = sp.symbols("A_m f_c K_D K_P", **_POS)
u = sp.Symbol("u", **_REAL)                   # actuator force, Eq (1)
# Beyond the paper: the rail's length (centred on the frame) and the actuator's force limit.
L_rail, u_max = sp.symbols("L_rail u_max", **_POS)
t = sp.Symbol("t", **_REAL)
# Beyond the paper, the other drives of the wobbling mass: a spring and damper in the rail
# (stiffness k, damping c, rest position L_0; the passive wobbling mass of the paper's
# ref [10]), and the phase-reset tracking, L_d restarted at every impact with phase_0;
# tau is the time since the last impact (or the start).
k, c = sp.symbols("k c", nonnegative=True)
L_0, phase_0, tau = sp.symbols("L_0 phase_0 tau", **_REAL)
# Beyond the paper, level ground (derive/level_ground.py): the upward speed of the wobbling
# mass relative to the body just before an impact, L_c_d- = -V_up.
V_up = sp.Symbol("V_up", **_REAL)

# Generalised coordinates, velocities and accelerations, Eq (1).
Q_NAMES = ("x1", "z1", "theta1", "x2", "z2", "theta2", "x3", "z3", "theta3", "L_c")
q = sp.Matrix(sp.symbols(" ".join(Q_NAMES), **_REAL))
q_d = sp.Matrix(sp.symbols(" ".join(n + "_d" for n in Q_NAMES), **_REAL))
q_dd = sp.Matrix(sp.symbols(" ".join(n + "_dd" for n in Q_NAMES), **_REAL))
x1, z1, theta1, x2, z2, theta2, x3, z3, theta3, L_c = q
x1_d, z1_d, theta1_d, x2_d, z2_d, theta2_d, x3_d, z3_d, theta3_d, L_c_d = q_d

# Desired trajectory of the wobbling mass and its derivatives, Eqs (25)-(26).
L_d, L_d_d, L_d_dd = sp.symbols("L_d L_d_d L_d_dd", **_REAL)
v = sp.Symbol("v", **_REAL)                   # outer-loop input, Eq (25)

# The reduced state of Eq (10), in the order every generated array uses.
x_reduced = sp.Matrix([theta1, L_c, theta1_d, L_c_d])

BY_NAME = {s.name: s for s in (
    m1, m2, m3, m_c, m_w, L, L3, g, I1, I2, alpha, phi, beta, A_m, f_c, K_D,
    K_P, L_rail, u_max, u, t, k, c, L_0, phase_0, tau, V_up, L_d, L_d_d, L_d_dd, v, *q, *q_d,
    *q_dd)}
