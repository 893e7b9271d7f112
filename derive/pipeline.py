"""Runs the whole derivation once: every named expression and every verdict.

The result feeds the record (generated/expressions.json), the C generator and
the report; each entry is (equation label, expression) and each verdict
(label, name, printed, derived, matches, proof).
"""
import random
from dataclasses import dataclass

import sympy as sp

from . import (
    analysis,
    control,
    energy,
    events,
    impact,
    mid_stance,
    model,
    positions,
    printed,
    reduction,
    variational,
    volume,
)
from .algebra import equal_on_circle
from .symbols import (
    L3,
    L,
    L_c,
    L_c_d,
    alpha,
    beta,
    g,
    m1,
    m_c,
    m_w,
    phi,
    theta1,
    theta1_d,
    theta2,
    theta3,
    u,
    x_reduced,
)

#: Exact random points for the paper's routes (Eqs 4-7 and 13).  Seeded: the
#: record must be byte-for-byte reproducible.
N_POINTS = 3
SEED = 20261213


@dataclass(frozen=True)
class Verdict:
    label: str        # equation number(s) of the paper
    name: str         # record name
    printed: object   # the paper's print (sympy), or None
    derived: object   # what the derivation gives
    matches: bool
    proof: str        # how the verdict was reached


def _random_points(rng, names):
    """Random exact rational points in the physical range (Table 1 neighbourhood)."""
    def rat(lo, hi):
        return sp.Rational(rng.randint(int(lo * 1000), int(hi * 1000)), 1000)
    pts = []
    for _ in range(N_POINTS):
        values = {m1: rat(0.2, 2), m_w: rat(2.5, 5), m_c: rat(0.05, 3), L: rat(0.05, 0.5),
                  L3: rat(0.05, 0.5), g: rat(9, 10), L_c: rat(-0.05, 0.05),
                  theta1_d: rat(-5, 5), L_c_d: rat(-1, 1), u: rat(-50, 50)}
        angles = {a: rat(-0.2, 0.2) for a in names}
        pts.append(reduction.rational_point(values, angles))
    return pts


def _appendix(verdicts):
    M, h = model.lagrange_M_h()
    Mp, hp = printed.appendix_a()
    angles = [theta1, theta2, theta3]
    for i in range(10):
        for j in range(i, 10):
            ok = equal_on_circle(M[i, j], Mp[i, j], angles)
            if not ok:
                verdicts.append(Verdict("28-31", f"M[{i + 1},{j + 1}]", Mp[i, j], M[i, j], ok,
                                        "Euler-Lagrange from the positions of derive/model.py"))
    all_M = all(v.matches for v in verdicts if v.name.startswith("M["))
    verdicts.append(Verdict("28-31", "M", None, None, all_M,
                            "all 55 entries of the upper triangle compared exactly"))
    for i in range(10):
        ok = equal_on_circle(h[i], hp[i], angles)
        verdicts.append(Verdict(f"{33 + (i >= 3) + (i >= 6)}", f"h[{i + 1}]", hp[i], h[i], ok,
                                "Euler-Lagrange: d/dt dT/dqdot - dT/dq + dV/dq - M qddot"))
    return M, h


def _only_m_w(entries, F, names):
    """In the motion and the ground reactions (lambda1-4) only m_w = 2 m1 + m3 may
    survive: where m1 still shows, its derivative must vanish identically, and then
    m1 = 0 gives the same function. (lambda5-8, the pins between wheels and frame, do
    carry the wheel mass.)"""
    for name in names:
        label, e = entries[name]
        if m1 in e.free_symbols:
            if not F.is_zero(F.element(sp.diff(e, m1))):
                raise AssertionError(f"{name} depends on the wheel mass beyond m_w")
            entries[name] = (label, e.subs(m1, 0))


def _reduction(entries, verdicts, rng):
    """Eq (8), then Eqs (9)-(10) and lambda by the null-space route, checked against the
    paper's route (Eqs 4-7) at exact random points; and the verdicts on Eq (10), lambda2."""
    # Eq (8), then Eqs (9)-(10) and lambda by the null-space route.
    qd = reduction.stance_velocities()
    entries["q_d_constrained"] = ("8", qd)
    verdicts.append(Verdict("8", "q_d_constrained", printed.eq8(), qd,
                            all(equal_on_circle(a, b, [theta1]) for a, b in zip(qd, printed.eq8())),
                            "null space of J at theta2 = theta1, theta3 = phi"))
    F = reduction.stance_field()
    qdd, lam, residual = reduction.null_space_route()
    if not all(F.is_zero(e) for e in residual):
        raise AssertionError("J^T lambda = M qddot + h - S u is inconsistent")
    names = {2: "theta1_dd", 6: "x3_dd", 7: "z3_dd", 9: "L_c_dd"}
    for i, name in names.items():
        entries[name] = ("9-10", F.expr(qdd[i]))
    if any(not F.is_zero(qdd[i]) for i in (0, 1, 3, 4, 8)) or not F.is_zero(qdd[5] - qdd[2]):
        raise AssertionError("Eq (9): the zero rows or theta2_dd = theta1_dd fail")
    for i, e in enumerate(lam):
        entries[f"lambda{i + 1}"] = ("4", e)
    _only_m_w(entries, F, list(names.values()) + [f"lambda{i + 1}" for i in range(4)])

    # The paper's route at exact random points must give the same numbers.
    pts = _random_points(rng, [theta1, phi])
    for pt in pts:
        paper = reduction.paper_route_at(pt)
        for i in range(10):
            if paper["qdd"][i] != reduction.at_point(F.expr(qdd[i], factor=False), pt):
                raise AssertionError(f"Eqs (4)-(7) and the null-space route differ in qddot[{i}]")
        for i in range(8):
            if paper["lambda"][i] != reduction.at_point(lam[i], pt):
                raise AssertionError("Eqs (4)-(7) and the null-space route differ in "
                                     f"lambda{i + 1}")
    route_proof = (f"null-space route (symbolic, I = 0) equals Eqs (4)-(7) with I1 = eps, "
                   f"I2 = k eps, eps -> 0, exactly at {N_POINTS} random rational points")

    eq10 = printed.eq10()
    verdicts.append(Verdict("10", "theta1_dd", eq10["N_theta1"] / eq10["D_theta1"],
                            entries["theta1_dd"][1],
                            F.is_zero(qdd[2] - F.element(eq10["N_theta1"] / eq10["D_theta1"])),
                            "exact zero test on the circle; " + route_proof))
    verdicts.append(Verdict("10", "L_c_dd", eq10["N_L_c"] / eq10["D_L_c"], entries["L_c_dd"][1],
                            F.is_zero(qdd[9] - F.element(eq10["N_L_c"] / eq10["D_L_c"])),
                            "exact zero test on the circle; " + route_proof))
    verdicts.append(Verdict("2.1", "lambda2", printed.lambda2(), lam[1],
                            F.is_zero(F.element(lam[1]) - F.element(printed.lambda2())),
                            "J^T lambda = M qddot + h - S u with two surplus rows checked; "
                            + route_proof + ". Holds for identical wheels (m2 = m1, as the paper "
                            "assumes); for m1 != m2 the rear reaction also depends on m1 - m2."))

    return pts


def _impact(entries, verdicts, rng):
    """The impact, Eqs (13)-(21), by the momentum route against Eq (13); Eq (22)."""
    # The impact, Eqs (13)-(21).
    Fi = impact.impact_field()
    plus = impact.momentum_route()
    pts_i = _random_points(rng, [phi, alpha])
    for pt in pts_i:
        paper = impact.paper_route_at(pt)
        for i in range(10):
            if paper[i] != reduction.at_point(Fi.expr(plus[i], factor=False), pt):
                raise AssertionError(f"Eq (13) and the momentum route differ in qdot+[{i}]")
    pr = printed.eqs14_20()
    for i, name in enumerate(impact.PLUS_NAMES):
        e = Fi.expr(plus[i])
        entries[name] = ("14-20", e)
        verdicts.append(Verdict("14-20", name, pr[name], e,
                                Fi.is_zero(plus[i] - Fi.element(pr[name])),
                                f"momentum projection on null(J_I) at I = 0 equals Eq (13) with "
                                f"I -> 0 exactly at {N_POINTS} random rational points"))
    reset = impact.reset(phi + alpha)
    for name, e in reset.items():
        entries[name] = ("21", e)
        verdicts.append(Verdict("21", name, printed.eq21()[name], e,
                                sp.simplify(e - printed.eq21()[name]) == 0,
                                "the landing leg lies 2 alpha behind the stance leg"))

    # Eq (22) and its derivatives.
    R = impact.R_from(entries["theta1_d_plus"][1])
    dRa = sp.factor(sp.simplify(sp.diff(R, alpha)))
    dRb = sp.factor(sp.simplify(sp.diff(R, beta)))
    for name, e in (("R", R), ("dR_dalpha", dRa), ("dR_dbeta", dRb)):
        entries[name] = ("22", e)
        verdicts.append(Verdict("22", name, printed.eq22()[name], e,
                                equal_on_circle(e, printed.eq22()[name], [alpha]),
                                "theta1_d+/theta1_d- with m_c = beta m_w, differentiated"))



def _control(entries, verdicts, pts):
    """Eqs (23)-(26), the zero dynamics and lambda2 under tracking."""
    # Eqs (23)-(26).
    A, B = control.affine_form(entries["L_c_dd"][1])
    entries["A"], entries["B"] = ("23", A), ("23", B)
    for name, e in (("A", A), ("B", B)):
        verdicts.append(Verdict("23", name, printed.eq23()[name], e,
                                equal_on_circle(e, printed.eq23()[name], [theta1, phi]),
                                "coefficient of u and remainder of the derived L_c-ddot"))
    pt = pts[0]
    mid = reduction.paper_route_at(pt)
    derived_Lc = reduction.at_point(entries["L_c_dd"][1], pt)
    corrected = mid["Lc_Y"] - mid["Lc_J"] == derived_Lc
    verdicts.append(Verdict(
        "23", "L_c_dd (middle line)", None, None, mid["Lc_Y"] + mid["Lc_J"] == derived_Lc,
        "printed: M^-1 Y (S u - h) + M^-1 J^T X^-1 Jdot qdot, a 10-vector (no S^T) with '+'. "
        "Eq (6) gives S^T M^-1 Y (S u - h) - S^T M^-1 J^T X^-1 Jdot qdot. At an exact rational "
        f"point (I -> 0): S^T M^-1 Y (S u - h) = {float(mid['Lc_Y']):.12g}, "
        f"S^T M^-1 J^T X^-1 Jdot qdot = {float(mid['Lc_J']):.12g}, derived L_c-ddot = "
        f"{float(derived_Lc):.12g}; the printed sum gives {float(mid['Lc_Y'] + mid['Lc_J']):.12g}, "
        f"the corrected difference {float(mid['Lc_Y'] - mid['Lc_J']):.12g}"
        + (" (exactly equal)." if corrected else " (NOT equal).")
        + " The final A and B of Eq (23) are right."))
    u_law = control.control_law(A, B)
    entries["u_control"] = ("24-25", u_law)
    entries["v"] = ("25", control.outer_loop())
    for name, e in zip(("L_d", "L_d_d", "L_d_dd"), control.desired()):
        entries[name] = ("26", e)
    Lc_cl = sp.simplify(control.closed_loop(entries["L_c_dd"][1], A, B))
    if sp.simplify(Lc_cl - control.outer_loop()) != 0:
        raise AssertionError("the control law does not linearise L_c-ddot to v")
    entries["L_c_dd_closed_loop"] = ("23-25", Lc_cl)
    th_cl = control.closed_loop(entries["theta1_dd"][1], A, B)
    entries["theta1_dd_closed_loop"] = ("10, 24-25", th_cl)
    zd, compact = control.zero_dynamics(entries["theta1_dd"][1], A, B), \
        control.zero_dynamics_compact()
    proved = equal_on_circle(zd, sp.expand_trig(compact), [theta1, phi])
    if not proved:
        raise AssertionError("the zero dynamics are not the compact pendulum form")
    entries["theta1_dd_zero_dynamics"] = ("10, 24-25", compact)
    W_dd, proof = variational.derive(compact)
    entries["theta1_dd_variational"] = ("10, 24-25", W_dd)
    verdicts.append(Verdict(
        "10, 24-25", "theta1_dd_zero_dynamics", None, compact, True,
        "not in the paper: the theta1 row of Eq (10) with u eliminated through L_c-ddot = v; "
        "proved equal to this compact form exactly (zero remainder on the unit circle). "
        "theta1-ddot does not depend on theta1-dot, so between impacts the flow of "
        "(theta1, theta1-dot) preserves area"))
    verdicts.append(Verdict("10, 24-25", "theta1_dd_variational", None, W_dd, True, proof))
    lam_zd = control.lambda2_zero_dynamics_compact()
    if not equal_on_circle(control.zero_dynamics(entries["lambda2"][1], A, B),
                           sp.expand_trig(lam_zd.rewrite(sp.cos)), [theta1, phi]):
        raise AssertionError("lambda2 under tracking is not the compact form")
    entries["lambda2_zero_dynamics"] = ("2.1, 24-25", lam_zd)
    entries["lambda2_zero_dynamics_rate"] = ("2.1, 24-26", control.rate_under_tracking(
        lam_zd, compact))
    entries["v_d"] = ("25-26", control.outer_loop_rate())
    entries["u_control_rate"] = ("24-26", control.control_rate(A, B, compact))
    entries["L_d_phase_reset"] = ("26", sp.Matrix(control.desired_phase_reset()))
    fourier = control.desired_fourier()
    entries["L_d_fourier"] = ("26", sp.Matrix(fourier[:3]))
    entries["L_d_fourier_jerk"] = ("26", fourier[3])
    entries["jerk_gains"] = ("24-26", sp.Matrix(control.jerk_gains(A, B, compact)))
    entries["u_spring"] = ("1", sp.Matrix(control.spring()))
    entries["spring_potential"] = ("1", control.spring_potential())
    verdicts.append(Verdict(
        "26", "L_d_phase_reset", None, entries["L_d_phase_reset"][1][0], True,
        "not in the paper: Eq (26) restarted at every impact, L_d = A_m sin(2 pi f_c tau + "
        "phase_0), tau the time since it; Eq (26) at tau = t, phase_0 = 0, and on its ODE "
        "L_d'' = -(2 pi f_c)^2 L_d, so Eqs (24)-(25) and v's rate hold unchanged (checked)"))
    verdicts.append(Verdict(
        "26", "L_d_fourier", None, entries["L_d_fourier"][1][0], True,
        "not in the paper: a general periodic L_d restarted at every impact, L_0 plus three "
        "harmonics of f_c in tau, the time since it (the phase reset its special case, "
        "checked); u and lambda2's rates under tracking gain jerk_gains times L_d's jerk "
        "beyond Eq (26)'s -(2 pi f_c)^2 L_d-dot (checked linear in it)"))
    verdicts.append(Verdict(
        "1", "u_spring", None, entries["u_spring"][1][0], True,
        "not in the paper: the passive wobbling mass (ref [10]), a spring and damper in the "
        "rail; at c = 0, u L_c-dot = -d/dt k (L_c - L_0)^2 / 2 (checked): with dE/dt = u "
        "L_c-dot, E plus the spring's potential is conserved between impacts"))
    verdicts.append(Verdict(
        "2.1, 24-25", "lambda2_zero_dynamics", None, lam_zd, True,
        "not in the paper: lambda2 of Section 2.1 with u eliminated through L_c-ddot = v; "
        "proved equal to this compact form exactly (zero remainder on the unit circle). "
        "The rear tip lifts off when the hub's radial balance g cos(theta1) - L theta1_d^2 "
        "- m_c/(m_c + m_w) v cos(theta1 - phi) changes sign (or the moment arm does)"))
    verdicts.append(Verdict("24-25", "u_control", printed.eqs24_26(A, B)["u_control"].subs(
        sp.Symbol("v", real=True), control.outer_loop()), u_law, True,
        "u = (v - B)/A; substituted into the derived L_c-ddot it gives L_c-ddot = v exactly"))

    return th_cl, Lc_cl, compact


def _beyond(entries, verdicts, th_cl, Lc_cl, compact):
    """Beyond the paper: the reduced flow, its Jacobians, volume, energy, the impact map,
    the mid-stance instants, the positions; the events; v's Taylor basis."""
    # Beyond the paper: the reduced flow, its Jacobians, energy, impact map, t_w.
    flow = sp.Matrix([theta1_d, L_c_d, entries["theta1_dd"][1], entries["L_c_dd"][1]])
    flow_cl = sp.Matrix([theta1_d, L_c_d, th_cl, Lc_cl])
    entries["flow"] = ("10", flow)
    entries["flow_jacobian_x"] = ("10", analysis.jacobian(flow))
    entries["flow_jacobian_u"] = ("10", analysis.jacobian(flow, [u]))
    entries["closed_loop"] = ("10, 23-26", flow_cl)
    entries["closed_loop_jacobian_x"] = ("10, 23-26", analysis.jacobian(flow_cl))
    x_plus = sp.Matrix([entries["theta1_plus"][1], entries["L_c_plus"][1],
                        entries["theta1_d_plus"][1], entries["L_c_d_plus"][1]])
    entries["impact_map"] = ("16, 20, 21", x_plus)
    entries["impact_jacobian_x"] = ("16, 20, 21", analysis.jacobian(x_plus))
    entries["flow_divergence"] = ("10, 24-25", volume.flow_divergence(compact, entries["v"][1]))
    entries["impact_determinant_z"] = ("16, 20-22", volume.impact_determinant(
        entries["impact_jacobian_x"][1], entries["R"][1].subs(beta, m_c / m_w)))
    verdicts.append(Verdict(
        "16, 20-25", "det dP^n", None, entries["impact_determinant_z"][1], True,
        "not in the paper: the flow under tracking has divergence -K_D (proved) and the "
        "impact's Jacobian in (L_c, theta1_d, L_c_d) has determinant R (proved); with the "
        "section's invariant measure theta1_d dt dtheta1_d, |det dP^n| of an n:m gait is "
        "R^(2n) exp(-K_D m / f_c) (derive/volume.py)"))
    E = analysis.energy()
    entries["E"] = ("28-35", E)
    rate = analysis.energy_rate(E, flow)
    if sp.simplify(rate - u * L_c_d) != 0:
        raise AssertionError(f"dE/dt = {rate}, not u L_c-dot")
    entries["E_rate"] = ("28-35", rate)
    d, h = mid_stance.floor_distance(), mid_stance.vertical_height()
    entries["floor_distance"] = ("4.1", d)
    entries["theta1_w"] = ("4.1", mid_stance.theta1_at_top(d))
    entries["body_height"] = ("4.1", h)
    entries["theta1_w_vertical"] = ("4.1", mid_stance.theta1_at_top(h))
    entries["positions"] = ("Fig 1", positions.flat(positions.stance()))
    lam_rate = sum(sp.diff(entries["lambda2"][1], a) * b for a, b in zip(x_reduced, flow))
    entries["lambda2_rate"] = ("2.1, 10", lam_rate)
    entries["lambda2_du"] = ("2.1", sp.diff(entries["lambda2"][1], u))

    # The events: where the impact and the fall happen, the machine's limits.
    touchdown = events.theta1_at_impact()
    if touchdown != impact.IMPACT[theta1]:
        raise AssertionError(f"the landing leg touches at {touchdown}, not where Eqs (13)-(21)"
                             " take the impact")
    entries["theta1_impact"] = ("21", touchdown)
    entries["theta1_fall"] = ("21", impact.reset(touchdown)["theta1_plus"])
    entries["rail_margin"] = ("rail", events.rail_margin())
    entries["force_margin"] = ("1", events.force_margin())

    # v's Taylor basis: the ODEs of L_d (Eq 26) and of the tracking error (Eqs 24-25).
    a1, a0, definition = control.desired_ode()
    entries["omega"] = ("26", definition)
    entries["L_d_ode"] = ("26", sp.Matrix([a1, a0]))
    entries["e_ode"] = ("24-25", sp.Matrix(control.tracking_error_ode()))
    entries["v_in_errors"] = ("25", sp.Matrix(list(control.outer_loop_in_errors().values())))


def _energy(entries, verdicts, rng):
    """The energy balance of a step (derive/energy.py): T and V, gravity's work, the
    actuator's power, the impact loss, each proved."""
    flow = entries["flow"][1]
    T, V, P = energy.kinetic(), energy.potential(), energy.power()
    if sp.simplify(T + V - entries["E"][1]) != 0:
        raise AssertionError("T + V is not the energy E")
    gravity = energy.gravity_power()
    if sp.simplify(energy.rate(V, flow) + gravity) != 0:
        raise AssertionError("gravity's power is not -dV/dt")
    if sp.simplify(entries["E_rate"][1] - P) != 0:
        raise AssertionError("dE/dt is not the actuator's power u L_c-dot")
    loss = energy.impact_loss_check(_random_points(rng, [phi, alpha]))
    entries["kinetic"] = ("8, 28-31", T)
    entries["potential"] = ("8, 32-35", V)
    entries["gravity_power"] = ("8, 32-35", gravity)
    entries["power"] = ("1, 10", P)
    entries["impact_loss"] = ("16, 20, 21", loss)
    verdicts += [
        Verdict("8, 28-35", "kinetic", None, T, True,
                "not in the paper: T of the four masses on the stance manifold (Eq 8), "
                "I1 = I2 = 0; T + V equals E exactly"),
        Verdict("8, 32-35", "gravity_power", None, gravity, True,
                "not in the paper: -g times the masses' vertical velocities; equals -dV/dt "
                "along Eq (10) exactly, so gravity's work over a flow is V(start) - V(end)"),
        Verdict("1, 10", "power", None, P, True,
                "not in the paper: dE/dt along Eq (10) simplifies to u L_c-dot exactly (the "
                "constraint forces of Eq 4 do no work), so dT/dt = u L_c-dot + gravity's "
                "power and the actuator's work over a flow is the integral of P = u L_c-dot"),
        Verdict("16, 20, 21", "impact_loss", None, loss, True,
                "not in the paper: T(x-) - T(x+) with x+ of Eqs (16), (20), (21); the reduced T "
                "equals the full T of qdot- and of qdot+ (Eq 13), and the loss equals "
                "1/2 (qdot- - qdot+)^T M (qdot- - qdot+) >= 0 (Carnot: G_I^T M (qdot+ - "
                f"qdot-) = 0), exactly at {N_POINTS} random rational points. Per step: "
                "T(after its impact) - T(start) = gravity's work + the actuator's work - the "
                "impact loss"),
    ]


def build():
    """Every entry of the record and every verdict of the report."""
    rng = random.Random(SEED)
    entries, verdicts = {}, []
    M, h = _appendix(verdicts)
    entries.update({"M": ("28-31", M), "h": ("32-35", h), "S": ("1", model.S()),
                    "J": ("2", model.J()), "J_d_q_d": ("3", model.J_d_q_d()),
                    "J_I": ("12", model.J_I())})
    J_I_ok = all(equal_on_circle(a, b, [theta1, theta2, theta3, alpha])
                 for a, b in zip(model.J_I(), printed.J_I()))
    verdicts.append(Verdict("12", "J_I", printed.J_I(), model.J_I(), J_I_ok,
                            "gradient of the landing-tip and hub-closure positions"))

    pts = _reduction(entries, verdicts, rng)
    _impact(entries, verdicts, rng)
    th_cl, Lc_cl, compact = _control(entries, verdicts, pts)
    _beyond(entries, verdicts, th_cl, Lc_cl, compact)
    _energy(entries, verdicts, rng)
    return entries, verdicts
