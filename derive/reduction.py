"""The constrained reduction of Section 2.1: Eqs (4)-(10) and lambda.

Two routes, which must agree.

The null-space route gives the closed forms that flow downstream.  With
qdot = G(q) nu, nu = (theta1_d, L_c_d), G spanning the null space of J (this
*is* Eq 8, derived), the constraint forces drop out of
G^T (M qddot + h - S u) = 0, which is solved with I1 = I2 = 0 directly:
G^T M G is invertible although M is not.  lambda then follows from
J^T lambda = M qddot + h - S u, ten equations for eight unknowns whose
consistency is checked exactly.

The paper's route, Eqs (4)-(7), needs M^-1 and so I1, I2 > 0.  It is carried
out exactly with I1 = eps, I2 = k eps symbolic and the limit eps -> 0 taken
from the lowest orders in eps; k dropping out shows that the limit does not
depend on how I1, I2 go to zero.  An 8 x 8 inverse with every parameter
symbolic is beyond sympy in minutes, so this route runs with every other
symbol at an exact rational point (angles as rational points on the unit
circle); agreement with the closed forms at many random points is then an
identity test (Schwartz-Zippel) for rational functions.
"""
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from . import model
from .algebra import TrigField, leading_limit, solve
from .symbols import (
    I1,
    I2,
    L3,
    L,
    L_c,
    L_c_d,
    g,
    m1,
    m2,
    m3,
    m_c,
    m_w,
    phi,
    q_d,
    theta1,
    theta1_d,
    theta2,
    theta3,
    u,
)

eps, k = sp.symbols("epsilon k", positive=True)   # I1 = eps, I2 = k * eps

#: theta2 = theta1 and theta3 = phi (Section 2.1: a parallelogram on the slope).
CONFIGURATION = {theta2: theta1, theta3: phi}
#: Identical wheels (m2 = m1, Section 2.1) and m3 eliminated, so that any
#: dependence on the wheel mass beyond m_w = 2 m1 + m3 would show.
MASSES = {m2: m1, m3: m_w - 2 * m1}
DEPENDENT = [q_d[i] for i in (0, 1, 3, 4, 5, 6, 7, 8)]   # all but theta1_d, L_c_d
NU = sp.Matrix([theta1_d, L_c_d])


def null_space_velocities(jacobian, configuration):
    """qdot in terms of (theta1_d, L_c_d) solving jacobian * qdot = 0."""
    Jc = jacobian.xreplace(configuration)
    solution = sp.solve(list(Jc * q_d), DEPENDENT, dict=True)
    if len(solution) != 1:
        raise ValueError(f"the constraints do not fix {DEPENDENT} uniquely at {configuration}")
    return q_d.xreplace(solution[0]).applyfunc(sp.simplify)


def stance_velocities():
    """Eq (8), derived: the null space of J at the synchronised configuration."""
    return null_space_velocities(model.J(), CONFIGURATION)


def substitutions(velocities):
    """Configuration, dependent velocities and m3: what both routes substitute."""
    sub = dict(CONFIGURATION)
    sub.update({a: b for a, b in zip(q_d, velocities) if a not in (theta1_d, L_c_d)})
    sub.update(MASSES)
    return sub


def stance_field():
    """Rational functions in sin/cos of theta1, phi and the other symbols."""
    return TrigField([theta1, phi], [L_c, theta1_d, L_c_d, u, m1, m_w, m_c, L, L3, g])


def _flat(dm):
    return dm.to_list_flat()


def null_space_route():
    """qddot (Eq 9) and lambda (Eq 4) at I = 0, with the check of the surplus rows.

    Returns (qddot, lambda, residual): qddot as elements of
    :func:`stance_field`; lambda as sympy expressions, each a small linear
    combination of the generalised reaction r = M qddot + h - S u (the
    inverse of eight rows of J^T, which hold only the geometry); and the two
    rows of J^T lambda = r that the eight do not use, as field elements that
    must be exactly zero.
    """
    F = stance_field()
    M, h = model.lagrange_M_h()
    qd = stance_velocities()
    G = qd.jacobian(NU)
    G_d_nu = sp.diff(qd, theta1) * theta1_d                 # Gdot nu, theta1 the only q in G
    sub = substitutions(qd)
    sub.update({I1: 0, I2: 0})
    Md, hd, Gd = F.matrix(M.xreplace(sub)), F.matrix(h.xreplace(sub)), F.matrix(G)
    force = F.matrix(model.S() * u) - hd - Md * F.matrix(G_d_nu)
    nu_dd, _ = solve(F, (Gd.transpose() * Md * Gd).to_list(), (Gd.transpose() * force).to_list())
    qdd = Gd * DomainMatrix(nu_dd, (2, 1), F.domain) + F.matrix(G_d_nu)
    reaction = [F.normal(e) for e in (Md * qdd + hd - F.matrix(model.S() * u)).to_list_flat()]
    # Each multiplier from its own row of J^T: the tips (x1, z1, x2, z2), the
    # frame's forces (x3, z3), its moment balance (theta3) and the rear wheel
    # (theta1); the rows of theta2 and L_c are left over as the check.
    Jt = model.J().xreplace(sub).T
    rows, spare = [0, 1, 3, 4, 6, 7, 8, 2], [5, 9]
    r = sp.Matrix(sp.symbols("r0:10"))
    lam_of_r = Jt.extract(rows, list(range(8))).LUsolve(r.extract(rows, [0]))
    fill = {r[i]: F.expr(reaction[i]) for i in range(10)}
    lam = [sp.simplify(e).xreplace(fill) for e in lam_of_r]
    lam_d = F.matrix(sp.Matrix(lam))
    residual = [F.normal(e) for e in (F.matrix(Jt.extract(spare, list(range(8)))) * lam_d
                                      ).to_list_flat()]
    residual = [a - reaction[i] for a, i in zip(residual, spare)]
    return [F.normal(e) for e in qdd.to_list_flat()], lam, residual


def rational_point(values, angles):
    """Substitution for an exact rational point: ``angles`` maps an angle to tau = tan(angle/2).

    sin and cos of each angle become the rational point (2 tau, 1 - tau**2)/(1 + tau**2)
    on the unit circle; ``values`` gives the other symbols.
    """
    point = dict(values)
    for a, tau in angles.items():
        tau = sp.Rational(tau)
        point[sp.sin(a)] = 2 * tau / (1 + tau ** 2)
        point[sp.cos(a)] = (1 - tau ** 2) / (1 + tau ** 2)
    return point


def at_point(expr, point):
    """An expression (trig expanded) evaluated exactly at a :func:`rational_point`."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: at_point(e, point))
    return sp.expand_trig(sp.sympify(expr)).xreplace(point)


def limit_vector(dm, field):
    """Entry-wise eps -> 0 limit of a DomainMatrix over QQ(eps, k); k must drop out."""
    out = []
    for e in _flat(dm):
        lim = leading_limit(e, eps, field)
        value = field.field.new(lim.numer) / field.field.new(lim.denom)
        expr = value.as_expr()
        if k in expr.free_symbols:
            raise ValueError(f"the limit I -> 0 depends on the path (k remains in {expr})")
        out.append(expr)
    return out


def paper_route_at(point):
    """Eqs (4)-(7) at an exact point, I1 = eps, I2 = k eps, then eps -> 0.

    Returns a dict of exact rationals: ``qdd`` (Eq 6) and ``lambda`` (Eq 4),
    and the two terms of Eq (23)'s middle line, ``Lc_Y`` = S^T M^-1 Y (S u - h)
    and ``Lc_J`` = S^T M^-1 J^T X^-1 Jdot qdot, so that the sign printed
    between them can be judged.
    """
    F = TrigField([], [eps, k])
    M, h = model.lagrange_M_h()
    sub = substitutions(stance_velocities())
    sub.update({I1: eps, I2: k * eps})

    def here(mat):
        return F.matrix(at_point(mat.xreplace(sub), point))

    Md, hd, Jd, Jdq, Sd = here(M), here(h), here(model.J()), here(model.J_d_q_d()), here(model.S())
    force = Sd * F.matrix(sp.Matrix([at_point(u, point)])) - hd
    Minv = Md.inv()
    Xinv = (Jd * Minv * Jd.transpose()).inv()                    # Eq (5)
    lam = -Xinv * (Jd * Minv * force + Jdq)                      # Eq (4)
    Y = Md.eye(Md.shape[0], F.domain) - Jd.transpose() * Xinv * Jd * Minv   # Eq (7)
    term_Y = Minv * Y * force
    term_J = Minv * Jd.transpose() * Xinv * Jdq
    St = Sd.transpose()
    return {"qdd": limit_vector(term_Y - term_J, F),            # Eq (6)
            "lambda": limit_vector(lam, F),
            "Lc_Y": limit_vector(St * term_Y, F)[0],
            "Lc_J": limit_vector(St * term_J, F)[0]}
