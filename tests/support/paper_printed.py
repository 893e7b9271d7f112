"""The paper's equations exactly as printed, typed by hand from the paper text.

This module is the independent witness the derivation is checked against: every
expression below was transcribed from the printed paper (Sections 2.1-2.3 and
Appendix A), never from ``derive/``.  What is printed is what is typed, typos
included; a suspected typo is marked ``PRINTED AS IS`` and the test module
states the corrected form next to its proof.

Conventions of the transcription:

* a pre-impact quantity (theta1^-, L_c-dot^-, ...) is the plain state symbol
  (``theta1``, ``theta1_d``, ``L_c``, ``L_c_d``);
* L1 = L2 = L (Section 2.1), so ``L`` stands for both;
* in the reduced model theta3 = phi (text after Eq. 10), so ``phi`` replaces
  theta3 there; the full-model objects (J_I, M, h) keep theta3.
"""
import sympy as sp

from derive.symbols import (
    I1,
    I2,
    K_D,
    K_P,
    L3,
    A_m,
    L,
    L_c,
    L_c_d,
    L_d,
    L_d_d,
    L_d_dd,
    alpha,
    beta,
    f_c,
    g,
    m1,
    m2,
    m3,
    m_c,
    m_w,
    phi,
    t,
    theta1,
    theta1_d,
    theta2,
    theta2_d,
    theta3,
    theta3_d,
    u,
    v,
)

sin, cos, tan = sp.sin, sp.cos, sp.tan

# --- Section 2.1: the synchronised gait and its reduction ------------------

# Eq. (8): velocity vector when the fore and rear legs move in phase.
q_d_constrained = sp.Matrix([
    0, 0,
    theta1_d,
    0, 0,
    theta1_d,
    L * theta1_d * cos(theta1),
    -L * theta1_d * sin(theta1),
    0,
    L_c_d,
])

# Eq. (10) and the lines under it (theta3 -> phi).
N_theta1 = ((2 * m_w + m_c) * g * sin(theta1)
            - m_c * g * sin(theta1 - 2 * phi)
            + m_c * L * theta1_d**2 * sin(2 * (theta1 - phi))
            - 2 * sin(theta1 - phi) * u)
D_theta1 = 2 * L * (m_w + m_c * cos(theta1 - phi)**2)
N_L_c = (m_w + m_c) * (u + m_c * (g * cos(theta1) - L * theta1_d**2) * cos(theta1 - phi))
D_L_c = m_c * (m_w + m_c * cos(theta1 - phi)**2)
theta1_dd = N_theta1 / D_theta1
L_c_dd = N_L_c / D_L_c

# Text under Eq. (10): "m_w := 2 m_1 + m_3"; with m1 = m2 this is m1 + m2 + m3.
m_w_definition = 2 * m1 + m3

# Section 2.1, vertical ground reaction force (theta3 -> phi).
N_lambda2 = (cos(theta1) * (m_w * (L * theta1_d**2 - g * cos(theta1)) + cos(theta1 - phi) * u)
             * ((m_w + m_c) * L3 - m_c * L_c * tan(theta1 - phi)))
D_lambda2 = 2 * L3 * (m_w + m_c * cos(theta1 - phi)**2)
lambda2 = -N_lambda2 / D_lambda2

# --- Section 2.2: collision ------------------------------------------------

# Matrix under Eq. (12), with the four entries printed below it.
J_I13 = L * (cos(theta1) - cos(theta1 - 2 * alpha))
J_I23 = -L * (sin(theta1) - sin(theta1 - 2 * alpha))
J_I36 = L * (cos(theta2) - cos(theta2 - 2 * alpha))
J_I46 = -L * (sin(theta2) - sin(theta2 - 2 * alpha))
J_I = sp.Matrix([
    [1, 0, J_I13, 0, 0, 0, 0, 0, 0, 0],
    [0, 1, J_I23, 0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 1, 0, J_I36, 0, 0, 0, 0],
    [0, 0, 0, 0, 1, J_I46, 0, 0, 0, 0],
    [1, 0, L * cos(theta1), 0, 0, 0, -1, 0, -L3 * sin(theta3), 0],
    [0, 1, -L * sin(theta1), 0, 0, 0, 0, -1, -L3 * cos(theta3), 0],
    [0, 0, 0, 1, 0, L * cos(theta2), -1, 0, L3 * sin(theta3), 0],
    [0, 0, 0, 0, 1, -L * sin(theta2), 0, -1, L3 * cos(theta3), 0],
])

# The common factor of Eqs. (14)-(18): theta1_d^+ / theta1_d^-.
_restitution = (m_w * cos(2 * alpha) + m_c * cos(alpha)**2) / (m_w + m_c * cos(alpha)**2)

# Eq. (14)
x1_d_plus = 2 * L * sin(alpha) * sin(phi) * _restitution * theta1_d
x2_d_plus = x1_d_plus
# Eq. (15)
z1_d_plus = 2 * L * sin(alpha) * cos(phi) * _restitution * theta1_d
z2_d_plus = z1_d_plus
# Eq. (16)
theta1_d_plus = _restitution * theta1_d
theta2_d_plus = theta1_d_plus
# Eq. (17)
x3_d_plus = L * cos(alpha - phi) * _restitution * theta1_d
# Eq. (18)
z3_d_plus = L * sin(alpha - phi) * _restitution * theta1_d
# Eq. (19)
theta3_d_plus = sp.Integer(0)
# Eq. (20)
L_c_d_plus = (L_c_d + (m_w + m_c) * L * sin(2 * alpha) * cos(alpha)
              / (m_w + m_c * cos(alpha)**2) * theta1_d)

# Eq. (21): leg exchange, theta1^+ = theta1^- - 2 alpha = phi - alpha, L_c^+ = L_c^-.
theta1_plus = theta1 - 2 * alpha
theta1_plus_at_impact = phi - alpha
L_c_plus = L_c

# The impact posture stated above Eq. (14): theta1^- = phi + alpha, theta3^- = phi.
theta1_at_impact = phi + alpha

# Eq. (22) and the two partial derivatives printed under it.
R = (cos(2 * alpha) + beta * cos(alpha)**2) / (1 + beta * cos(alpha)**2)
dR_dalpha = -2 * (1 + beta) * sin(2 * alpha) / (1 + beta * cos(alpha)**2)**2
dR_dbeta = sin(2 * alpha)**2 / (2 * (1 + beta * cos(alpha)**2)**2)

# --- Section 2.3: trajectory tracking control ------------------------------

# Eq. (23) (theta3 -> phi).
A = (m_w + m_c) / (m_c * (m_w + m_c * cos(theta1 - phi)**2))
B = ((m_w + m_c) * (g * cos(theta1) - L * theta1_d**2) * cos(theta1 - phi)
     / (m_w + m_c * cos(theta1 - phi)**2))

# Eq. (24), with v as a free symbol.
u_of_v = (v - B) / A
# Eq. (25)
v_tracking = L_d_dd + K_D * (L_d_d - L_c_d) + K_P * (L_d - L_c)
# Eqs. (24)-(25): the control law in the desired trajectory and the state.
u_control = u_of_v.subs(v, v_tracking)
# Eq. (26)
L_d_of_t = A_m * sin(2 * sp.pi * f_c * t)
# Eq. (27): the initial wobbling velocity, "the same as the desired one".
L_c_d_initial = 2 * sp.pi * f_c * A_m

# --- Appendix A: inertia matrix and nonlinear term of Eq. (1) ---------------

# Eq. (29)
M1 = sp.Matrix([
    [m1, 0, m1 * L * cos(theta1)],
    [0, m1, -m1 * L * sin(theta1)],
    [m1 * L * cos(theta1), -m1 * L * sin(theta1), m1 * L**2 + I1],
])
# Eq. (30)
M2 = sp.Matrix([
    [m2, 0, m2 * L * cos(theta2)],
    [0, m2, -m2 * L * sin(theta2)],
    [m2 * L * cos(theta2), -m2 * L * sin(theta2), m2 * L**2 + I2],
])
# Eq. (31)
M3 = sp.Matrix([
    [m3 + m_c, 0, -m_c * L_c * cos(theta3), -m_c * sin(theta3)],
    [0, m3 + m_c, m_c * L_c * sin(theta3), -m_c * cos(theta3)],
    [-m_c * L_c * cos(theta3), m_c * L_c * sin(theta3), m_c * L_c**2, 0],
    [-m_c * sin(theta3), -m_c * cos(theta3), 0, m_c],
])
# Eq. (28)
M = sp.diag(M1, M2, M3)

# Eq. (33)
h1 = sp.Matrix([
    -m1 * L * theta1_d**2 * sin(theta1),
    m1 * (g - L * theta1_d**2 * cos(theta1)),
    -m1 * g * L * sin(theta1),
])
# Eq. (34)
h2 = sp.Matrix([
    -m2 * L * theta2_d**2 * sin(theta2),
    m2 * (g - L * theta2_d**2 * cos(theta2)),
    -m2 * g * L * sin(theta2),
])
# Eq. (35).  PRINTED AS IS: the first entry carries theta3_d**2 in front of a
# bracket that already holds a theta3_d (compare the second entry, printed
# with a single theta3_d in front).
h3 = sp.Matrix([
    m_c * theta3_d**2 * (L_c * theta3_d * sin(theta3) - 2 * L_c_d * cos(theta3)),
    (m3 + m_c) * g + m_c * theta3_d * (L_c * theta3_d * cos(theta3) + 2 * L_c_d * sin(theta3)),
    m_c * L_c * (g * sin(theta3) + 2 * L_c_d * theta3_d),
    -m_c * (g * cos(theta3) + L_c * theta3_d**2),
])
# Eq. (32)
h = sp.Matrix.vstack(h1, h2, h3)
