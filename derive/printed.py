"""The equations exactly as the paper prints them, for the derivation report.

This is the one place in derive/ where the paper's print is typed; nothing
downstream uses it.  The report sets each entry beside the derived expression
and records the verdict; tests/support/paper_printed.py is a second, independent
transcription, and the tests check that both read the paper alike.
"""
import sympy as sp

from .symbols import (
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

_c13 = sp.cos(theta1 - phi)


def eq8():
    """Eq (8): the stance velocity vector."""
    return sp.Matrix([0, 0, theta1_d, 0, 0, theta1_d, L * theta1_d * sp.cos(theta1),
                      -L * theta1_d * sp.sin(theta1), 0, L_c_d])


def eq10():
    """Eq (10): N/D of theta1-ddot and L_c-ddot (theta3 = phi)."""
    N_th = ((2 * m_w + m_c) * g * sp.sin(theta1) - m_c * g * sp.sin(theta1 - 2 * phi)
            + m_c * L * theta1_d ** 2 * sp.sin(2 * (theta1 - phi)) - 2 * sp.sin(theta1 - phi) * u)
    D_th = 2 * L * (m_w + m_c * _c13 ** 2)
    N_Lc = (m_w + m_c) * (u + m_c * (g * sp.cos(theta1) - L * theta1_d ** 2) * _c13)
    D_Lc = m_c * (m_w + m_c * _c13 ** 2)
    return {"N_theta1": N_th, "D_theta1": D_th, "N_L_c": N_Lc, "D_L_c": D_Lc}


def lambda2():
    """Section 2.1: the vertical ground reaction lambda_2 = -N/D."""
    N = (sp.cos(theta1) * (m_w * (L * theta1_d ** 2 - g * sp.cos(theta1)) + _c13 * u)
         * ((m_w + m_c) * L3 - m_c * L_c * sp.tan(theta1 - phi)))
    D = 2 * L3 * (m_w + m_c * _c13 ** 2)
    return -N / D


def J_I():
    """The impact Jacobian printed under Eq (12)."""
    c, s = sp.cos, sp.sin
    J13 = L * (c(theta1) - c(theta1 - 2 * alpha))
    J23 = -L * (s(theta1) - s(theta1 - 2 * alpha))
    J36 = L * (c(theta2) - c(theta2 - 2 * alpha))
    J46 = -L * (s(theta2) - s(theta2 - 2 * alpha))
    return sp.Matrix([
        [1, 0, J13, 0, 0, 0, 0, 0, 0, 0],
        [0, 1, J23, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 1, 0, J36, 0, 0, 0, 0],
        [0, 0, 0, 0, 1, J46, 0, 0, 0, 0],
        [1, 0, L * c(theta1), 0, 0, 0, -1, 0, -L3 * s(theta3), 0],
        [0, 1, -L * s(theta1), 0, 0, 0, 0, -1, -L3 * c(theta3), 0],
        [0, 0, 0, 1, 0, L * c(theta2), -1, 0, L3 * s(theta3), 0],
        [0, 0, 0, 0, 1, -L * s(theta2), 0, -1, L3 * c(theta3), 0]])


def eqs14_20():
    """Eqs (14)-(20): velocities just after impact; theta1_d, L_c_d stand for the '-' values."""
    ca = sp.cos(alpha)
    k = (m_w * sp.cos(2 * alpha) + m_c * ca ** 2) / (m_w + m_c * ca ** 2)
    x_d = 2 * L * sp.sin(alpha) * sp.sin(phi) * k * theta1_d
    z_d = 2 * L * sp.sin(alpha) * sp.cos(phi) * k * theta1_d
    return {
        "x1_d_plus": x_d, "x2_d_plus": x_d, "z1_d_plus": z_d, "z2_d_plus": z_d,
        "theta1_d_plus": k * theta1_d, "theta2_d_plus": k * theta1_d,
        "x3_d_plus": L * sp.cos(alpha - phi) * k * theta1_d,
        "z3_d_plus": L * sp.sin(alpha - phi) * k * theta1_d,
        "theta3_d_plus": sp.S.Zero,
        "L_c_d_plus": L_c_d + (m_w + m_c) * L * sp.sin(2 * alpha) * ca / (m_w + m_c * ca ** 2)
        * theta1_d,
    }


def eq21():
    """Eq (21): the reset of the angle and the wobbling length."""
    return {"theta1_plus": phi - alpha, "L_c_plus": L_c}


def eq22():
    """Eq (22) and the partial derivatives printed after it."""
    ca2 = sp.cos(alpha) ** 2
    return {
        "R": (sp.cos(2 * alpha) + beta * ca2) / (1 + beta * ca2),
        "dR_dalpha": -2 * (1 + beta) * sp.sin(2 * alpha) / (1 + beta * ca2) ** 2,
        "dR_dbeta": sp.sin(2 * alpha) ** 2 / (2 * (1 + beta * ca2) ** 2),
    }


def eq23():
    """Eq (23): A(theta1), B(theta1, theta1_d) (theta3 = phi)."""
    D = m_w + m_c * _c13 ** 2
    return {"A": (m_w + m_c) / (m_c * D),
            "B": (m_w + m_c) * (g * sp.cos(theta1) - L * theta1_d ** 2) * _c13 / D}


def eqs24_26(A, B):
    """Eqs (24)-(26): the control law, for given A and B."""
    v_law = L_d_dd + K_D * (L_d_d - L_c_d) + K_P * (L_d - L_c)
    return {"u_control": (v - B) / A, "v": v_law, "L_d": A_m * sp.sin(2 * sp.pi * f_c * t)}


def appendix_a():
    """Eqs (28)-(35): M(q) and h(q, qdot) as printed (L1 = L2 = L)."""
    c, s = sp.cos, sp.sin
    M1 = sp.Matrix([[m1, 0, m1 * L * c(theta1)], [0, m1, -m1 * L * s(theta1)],
                    [m1 * L * c(theta1), -m1 * L * s(theta1), m1 * L ** 2 + I1]])
    M2 = sp.Matrix([[m2, 0, m2 * L * c(theta2)], [0, m2, -m2 * L * s(theta2)],
                    [m2 * L * c(theta2), -m2 * L * s(theta2), m2 * L ** 2 + I2]])
    M3 = sp.Matrix([
        [m3 + m_c, 0, -m_c * L_c * c(theta3), -m_c * s(theta3)],
        [0, m3 + m_c, m_c * L_c * s(theta3), -m_c * c(theta3)],
        [-m_c * L_c * c(theta3), m_c * L_c * s(theta3), m_c * L_c ** 2, 0],
        [-m_c * s(theta3), -m_c * c(theta3), 0, m_c]])
    h = sp.Matrix([
        -m1 * L * theta1_d ** 2 * s(theta1), m1 * (g - L * theta1_d ** 2 * c(theta1)),
        -m1 * g * L * s(theta1),
        -m2 * L * theta2_d ** 2 * s(theta2), m2 * (g - L * theta2_d ** 2 * c(theta2)),
        -m2 * g * L * s(theta2),
        m_c * theta3_d ** 2 * (L_c * theta3_d * s(theta3) - 2 * L_c_d * c(theta3)),
        (m3 + m_c) * g + m_c * theta3_d * (L_c * theta3_d * c(theta3) + 2 * L_c_d * s(theta3)),
        m_c * L_c * (g * s(theta3) + 2 * L_c_d * theta3_d),
        -m_c * (g * c(theta3) + L_c * theta3_d ** 2)])
    return sp.diag(M1, M2, M3), h
