"""How the return map contracts phase volume: det dP^n of an n:m gait, in closed form.

Beyond the paper. Under tracking the state between impacts is (theta1, theta1_d) and the
tracking error (e, e_d), e = L_d - L_c. Their flow has divergence -K_D: the zero
dynamics' theta1-ddot does not depend on theta1-dot, and the error obeys
e'' + K_D e' + K_P e = 0 (Eqs 24-25). On the section theta1 = const the invariant
measure of the extended flow (Liouville in (theta1, theta1_d, t)) is theta1_d dt dtheta1_d,
so the flow from one impact to the next scales z-volume by
exp(-K_D T) theta1_d+ / theta1_d- (T the step's duration). The impact (Eqs 16, 20, 21)
keeps L_c and t, and its Jacobian in (L_c, theta1_d, L_c_d) has determinant R(alpha,
beta) of Eq (22). Over the n steps of an n:m gait, with theta1_d+ = R theta1_d- at each
impact, the ratios telescope:

    |det dP^n| = R^(2n) exp(-K_D m / f_c),

about 1e-15 per step at K_D = 100 s^-1. The Floquet multipliers split it into a
dominant pair, whose product is close to cos^2(2 alpha) (not R^2), and a pair near
exp(-K_D T) that carries the rest.
"""
import sympy as sp

from .symbols import K_D, L_c_d, theta1_d


def flow_divergence(theta1_dd, v):
    """The divergence of the flow of (theta1, theta1_d, L_c, L_c_d) under tracking:
    d(theta1_dd)/d(theta1_d) + d(v)/d(L_c_d) (L_c-ddot = v, Eq 25), proved -K_D."""
    divergence = sp.simplify(sp.diff(theta1_dd, theta1_d) + sp.diff(v, L_c_d))
    if divergence != -K_D:
        raise AssertionError(f"the flow's divergence is {divergence}, not -K_D")
    return divergence


def impact_determinant(impact_jacobian, R):
    """The determinant of the impact's Jacobian in z's coordinates (L_c, theta1_d,
    L_c_d): rows and columns 1-3 of d(x+)/d(x-) (theta1+ is fixed, Eq 21), proved
    R(alpha, beta) of Eq (22)."""
    determinant = sp.simplify(impact_jacobian[1:, 1:].det())
    if sp.simplify(determinant - R) != 0:
        raise AssertionError(f"the impact's determinant in z is {determinant}, not R")
    return determinant
