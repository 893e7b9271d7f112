"""Level ground (phi = 0): how much energy the wobbling mass can return in a step, set
against the least impact loss of a step that vaults mid-stance (beyond the paper).

On level ground gravity does no net work over a period, so a periodic gait needs the
actuator's work per step (dE/dt = u L_c-dot, derive/energy.py) to equal the impact loss.
Everything below follows from the derived model; the exact facts are proved in facts().

Exact (any slope, with theta1 - phi the angle to the slope's normal):

* The impact loss is (1/2) M m_w L^2 sin^2(2 alpha) theta1_d-^2 / (m_w + m_c cos^2 alpha),
  M = m_w + m_c: it depends on theta1_d- alone (the rail cannot pass a vertical impulse, so
  the mass's own velocity is not struck). With the mass at rest on its rail the impact keeps
  the fraction (m_w cos^2(2 alpha) + m_c cos^2 alpha) / (m_w + m_c cos^2 alpha) of T,
  cos^2(2 alpha) = 1/2 only as m_c -> 0.
* p = L theta1_d + (m_c/M) sin(theta1 - phi) L_c_d is the velocity of the walker's centre of
  mass along the tangent of the stance circle, and T = M p^2 / 2 + mu L_c_d^2 / 2 with
  mu = m_c (m_w + m_c cos^2(theta1 - phi)) / M. The impact keeps the centre of mass's
  velocity along the new tangent (the impulse runs along the new leg):
  p+ = L cos(2 alpha) theta1_d- - (m_c/M) sin(alpha) L_c_d-. A mass moving up the rail at
  the impact (L_c_d- < 0: a push-off) raises p+.
* Along Eq (10), dp/dt = g sin(theta1) + (m_c/M) cos(theta1 - phi) theta1_d L_c_d, free of u.

Level ground, with the stance leg's radial force F_r (lambda2 = cos(theta1) F_r times a
positive moment arm, Section 2.1): lambda2 >= 0 is F_r >= 0, i.e. L_c-ddot <= (M/m_c)
(g - L theta1_d^2 / cos(theta1)). Then theta1-ddot = g_t sin(theta1) / L with
g_t = g - (m_c/M) L_c-ddot >= L theta1_d^2 / cos(theta1) > 0: theta1_d and theta1_d^2
cos(theta1) fall over the first half of the stance and rise over the second, whatever u does.
The actuator's power splits exactly as

    u L_c_d = d/dt(mu L_c_d^2 / 2) - m_c G L_c_d + (m_c^2/M) sin cos(theta1) theta1_d L_c_d^2,
    d/dt(M p^2 / 2 + M g L cos theta1) = m_c H L_c_d + (m_c^2/M) sin cos(theta1) theta1_d L_c_d^2,

G = g cos^2(theta1) - L theta1_d^2 cos(theta1) the effective gravity along the rail (largest
at mid-stance) and H = g - G. Over a period-one gait (the mass's state repeats each step)
the first gives loss = T_imp + P + P2: T_imp = mu(alpha) j theta1_d- (V - j theta1_d- / 2)
is what the mass's motion along the rail gives up at the impact (V = -L_c_d- its upward
speed there, j theta1_d- the jump of Eq 20), P = -m_c (closed integral of G dL_c) the
pumping, P2 = (m_c^2/M) integral of L_c_d^2 sin cos(theta1) dtheta1. Equivalently the centre
of mass's tangential energy lost at the impact, M (p-^2 - p+^2) / 2 = loss - T_imp, is
returned by P + P2.

The bound (a rigorous upper bound, not the supremum; assumptions A1-A4):

A1. A period-one gait on level ground that walks forward (theta1_d > 0), with lambda2 >= 0
    throughout and the moment arm of lambda2 positive (|L_c| tan(alpha) < M L3 / m_c).
A2. The rail: L_c stays within a stroke s = L_rail; the actuator: |u| <= u_max.
A3. No run of the mass in one direction along its rail spans two impacts.
A4. Nothing else: u may be impulsive when u_max is infinite.

Between impacts L_c-ddot <= a_down (lambda2 >= 0, and u <= u_max) and -L_c-ddot <= a_up
(u >= -u_max, Eq 23), so an upward speed V at the impact, built over the rail before it and
(less j theta1_d-) stopped after it, obeys V^2 / (2 a_up) + (V - j theta1_d-)_+^2 / (2 a_down)
<= s: V <= V_hat. Since G rises to mid-stance and falls after it, the pumping P is at most
m_c s (G(0) - G(alpha-)); the second half-stance's energy identity bounds theta1_d(0) from
below, and P2 <= (m_c^2/M) sin^2(alpha) V_bar^2 / 2. With every term at its largest (all
grow with V and with s), a step that ends at theta1_d- returns at most `returned` (push_off +
pumping + P2_bar), and it can vault mid-stance only if `vault` >= 0 (the first half-stance's
identity with the mass lowered by s where H is largest, at the start). A gait needs some
theta1_d- with vault >= 0 and returned >= loss; the least loss of a step that vaults is the
loss at the least such theta1_d- (verdict()). bound_chain's docstring proves each step.
"""
import sympy as sp

from . import analysis, model
from .algebra import equal_on_circle
from .symbols import (
    L3,
    L,
    L_c,
    L_c_d,
    L_rail,
    V_up,
    alpha,
    beta,
    g,
    m1,
    m2,
    m3,
    m_c,
    m_w,
    phi,
    theta1,
    theta1_d,
    u,
    u_max,
    v,
    x3,
    x_reduced,
    z3,
)

#: The walker's total mass.
M = m_w + m_c
#: Slope-relative angle of the stance leg.
_rel = theta1 - phi


def _rate(expr, flow):
    """d/dt of an expression of the reduced state (and u, held) along x-dot = flow."""
    return sum(sp.diff(expr, a) * b for a, b in zip(x_reduced, flow))


# --- The exact facts -------------------------------------------------------------------

def impact_loss():
    """The impact loss of Eqs (16), (20), (21) in closed form, (1/2) M m_w L^2 sin^2(2 alpha)
    theta1_d-^2 / (m_w + m_c cos^2 alpha); facts() proves it equal to the record's T(x-) -
    T(x+) (derive/energy.py) for every slope, L_c and L_c_d-."""
    return M * m_w * L ** 2 * sp.sin(2 * alpha) ** 2 * theta1_d ** 2 / (
        2 * (m_w + m_c * sp.cos(alpha) ** 2))


def kept_fraction():
    """T(x+) / T(x-) with the mass at rest on its rail before the impact (L_c_d- = 0):
    (m_w cos^2(2 alpha) + m_c cos^2 alpha) / (m_w + m_c cos^2 alpha)."""
    return (m_w * sp.cos(2 * alpha) ** 2 + m_c * sp.cos(alpha) ** 2) / (
        m_w + m_c * sp.cos(alpha) ** 2)


def com_tangential_velocity():
    """p: the velocity of the walker's centre of mass (the four masses of derive/model.py on
    the stance manifold, Eq 8) along the stance circle's tangent (cos theta1, -sin theta1),
    derived from the positions; facts() proves it L theta1_d + (m_c/M) sin(theta1 - phi)
    L_c_d."""
    bodies = [(m1, model.hub(1)), (m2, model.hub(2)),
              (m3, sp.Matrix([x3, z3])), (m_c, model.wobbling_mass())]
    total = m1 + m2 + m3 + m_c
    velocity = sum((m * model._rate(r) for m, r in bodies), sp.zeros(2, 1)) / total
    tangent = sp.Matrix([sp.cos(theta1), -sp.sin(theta1)])
    return sp.simplify(analysis.on_stance((tangent.T * velocity)[0]))


def p_form():
    """The closed form of p that com_tangential_velocity is proved equal to."""
    return L * theta1_d + m_c / M * sp.sin(_rel) * L_c_d


def rail_inertia(angle=_rel):
    """mu = m_c (m_w + m_c cos^2(angle)) / M: with T = M p^2 / 2 + mu L_c_d^2 / 2, the
    inertia of the mass's motion along its rail at fixed p."""
    return m_c * (m_w + m_c * sp.cos(angle) ** 2) / M


def p_after_impact():
    """Eq (13)'s effect on p: p+ = L cos(2 alpha) theta1_d- - (m_c/M) sin(alpha) L_c_d-
    (theta1_d-, L_c_d- the plain state symbols), the centre of mass's velocity along the
    new tangent, kept by an impulse along the new leg."""
    return L * sp.cos(2 * alpha) * theta1_d - m_c / M * sp.sin(alpha) * L_c_d


def jump():
    """j of Eq (20): L_c_d+ - L_c_d- = j theta1_d-, j = M L sin(2 alpha) cos(alpha) /
    (m_w + m_c cos^2 alpha)."""
    return M * L * sp.sin(2 * alpha) * sp.cos(alpha) / (m_w + m_c * sp.cos(alpha) ** 2)


def p_rate():
    """dp/dt along Eq (10): g sin(theta1) + (m_c/M) cos(theta1 - phi) theta1_d L_c_d, u-free
    (gravity along the tangent and the turning of the tangent)."""
    return g * sp.sin(theta1) + m_c / M * sp.cos(_rel) * theta1_d * L_c_d


def radial_force(L_c_dd):
    """F_r: the stance legs' radial force, M (g cos theta1 - L theta1_d^2) - m_c L_c-ddot
    cos(theta1 - phi) (the centre of mass's radial balance), with the derived L_c-ddot."""
    return M * (g * sp.cos(theta1) - L * theta1_d ** 2) - m_c * L_c_dd * sp.cos(_rel)


def moment_arm():
    """lambda2 = cos(theta1) F_r arm / (2 L3 M), arm = M L3 - m_c L_c tan(theta1 - phi):
    positive for |L_c| tan(alpha) < M L3 / m_c (A1)."""
    return M * L3 - m_c * L_c * sp.tan(_rel)


def level(expr):
    """An expression on level ground, phi = 0."""
    return expr.subs(phi, 0)


def effective_gravities():
    """(G, H) on level ground: G = g cos^2 theta1 - L theta1_d^2 cos theta1, the effective
    gravity along the (vertical) rail when the mass is held still, and H = g - G =
    g sin^2 theta1 + L theta1_d^2 cos theta1."""
    G = g * sp.cos(theta1) ** 2 - L * theta1_d ** 2 * sp.cos(theta1)
    return G, sp.expand(g - G)


def facts(entries):
    """The exact facts of the module docstring, each proved against the record's entries
    (zero remainder on the unit circle): [(claim, holds)]."""
    e = {name: expr for name, (_, expr) in entries.items()}
    flow = e["flow"]
    claims = []

    def claim(text, holds):
        claims.append((text, bool(holds)))

    loss = e["impact_loss"]
    claim("the impact loss T(x-) - T(x+) is (1/2) M m_w L^2 sin^2(2 alpha) theta1_d-^2 / "
          "(m_w + m_c cos^2 alpha) on every slope, whatever L_c and L_c_d-",
          equal_on_circle(loss, impact_loss(), [phi, alpha])
          and all(equal_on_circle(sp.diff(loss, s), 0, [phi, alpha]) for s in (L_c, L_c_d)))
    T_minus = e["kinetic"].xreplace({theta1: phi + alpha})
    claim("with L_c_d- = 0 the impact keeps (m_w cos^2(2 alpha) + m_c cos^2 alpha) / "
          "(m_w + m_c cos^2 alpha) of T, cos^2(2 alpha) at m_c = 0",
          equal_on_circle(((T_minus - loss) / T_minus).subs(L_c_d, 0), kept_fraction(),
                          [phi, alpha])
          and sp.simplify(kept_fraction().subs(m_c, 0) - sp.cos(2 * alpha) ** 2) == 0)
    claim("p, the centre of mass's velocity along the stance circle's tangent, is "
          "L theta1_d + (m_c/M) sin(theta1 - phi) L_c_d",
          equal_on_circle(com_tangential_velocity(), p_form(), [theta1, phi]))
    claim("T = M p^2 / 2 + mu L_c_d^2 / 2, mu = m_c (m_w + m_c cos^2(theta1 - phi)) / M",
          equal_on_circle(e["kinetic"], M * p_form() ** 2 / 2 + rail_inertia() * L_c_d ** 2 / 2,
                          [theta1, phi]))
    x_plus = e["impact_map"]
    after = {theta1: x_plus[0], theta1_d: x_plus[2], L_c_d: x_plus[3]}
    p_plus = p_form().xreplace(after).xreplace({theta1: phi + alpha})
    claim("the impact (Eqs 16, 20, 21) sets p+ = L cos(2 alpha) theta1_d- - (m_c/M) "
          "sin(alpha) L_c_d-", equal_on_circle(p_plus, p_after_impact(), [phi, alpha]))
    claim("Eq (20): L_c_d+ - L_c_d- = j theta1_d-, j = M L sin(2 alpha) cos(alpha) / "
          "(m_w + m_c cos^2 alpha)",
          equal_on_circle(x_plus[3] - L_c_d, jump() * theta1_d, [phi, alpha]))
    claim("R of Eq (22) is (m_w cos(2 alpha) + m_c cos^2 alpha) / (m_w + m_c cos^2 alpha)",
          equal_on_circle(e["R"].subs(beta, m_c / m_w), restitution(), [alpha]))
    claim("along Eq (10) dp/dt = g sin(theta1) + (m_c/M) cos(theta1 - phi) theta1_d L_c_d, "
          "whatever u", equal_on_circle(_rate(p_form(), flow), p_rate(), [theta1, phi]))
    claim("lambda2 = cos(theta1) F_r (M L3 - m_c L_c tan(theta1 - phi)) / (2 L3 M), F_r = "
          "M (g cos theta1 - L theta1_d^2) - m_c L_c-ddot cos(theta1 - phi)",
          equal_on_circle(e["lambda2"], sp.cos(theta1) * radial_force(e["L_c_dd"])
                          * moment_arm() / (2 * L3 * M), [theta1, phi]))
    F_r_u = M * (m_w * (g * sp.cos(theta1) - L * theta1_d ** 2) - u * sp.cos(_rel)) / (
        m_w + m_c * sp.cos(_rel) ** 2)
    claim("F_r = M (m_w (g cos theta1 - L theta1_d^2) - u cos(theta1 - phi)) / (m_w + m_c "
          "cos^2(theta1 - phi)): lambda2 >= 0 is u <= m_w (g - L theta1_d^2 / cos theta1) on "
          "level ground", equal_on_circle(radial_force(e["L_c_dd"]), F_r_u, [theta1, phi]))
    g_t = g - m_c / M * level(e["L_c_dd"])
    claim("on level ground theta1-ddot = g_t sin(theta1) / L, g_t = g - (m_c/M) L_c-ddot, and "
          "F_r = M cos(theta1) (g_t - L theta1_d^2 / cos theta1): lambda2 >= 0 is g_t >= "
          "L theta1_d^2 / cos theta1",
          equal_on_circle(level(flow[2]), g_t * sp.sin(theta1) / L, [theta1])
          and equal_on_circle(level(radial_force(e["L_c_dd"])),
                              M * (sp.cos(theta1) * g_t - L * theta1_d ** 2), [theta1]))
    flow0 = flow.subs(phi, 0)
    claim("on level ground d/dt(theta1_d^2 cos theta1) = theta1_d sin(theta1) (2 g_t "
          "cos(theta1) / L - theta1_d^2): negative on the first half-stance, positive on the "
          "second, whenever lambda2 >= 0",
          equal_on_circle(_rate(theta1_d ** 2 * sp.cos(theta1), flow0),
                          theta1_d * sp.sin(theta1) * (2 * g_t * sp.cos(theta1) / L
                                                       - theta1_d ** 2), [theta1]))
    G, H = effective_gravities()
    parametric = m_c ** 2 / M * sp.sin(theta1) * sp.cos(theta1) * theta1_d * L_c_d ** 2
    p0, mu0 = level(p_form()), level(rail_inertia())
    claim("on level ground d/dt(M p^2 / 2 + M g L cos theta1) = m_c H L_c_d + (m_c^2/M) "
          "sin(theta1) cos(theta1) theta1_d L_c_d^2",
          equal_on_circle(_rate(M * p0 ** 2 / 2 + M * g * L * sp.cos(theta1), flow0),
                          m_c * H * L_c_d + parametric, [theta1]))
    claim("on level ground u L_c_d = d/dt(mu L_c_d^2 / 2) - m_c G L_c_d + (m_c^2/M) sin(theta1) "
          "cos(theta1) theta1_d L_c_d^2",
          equal_on_circle(u * L_c_d, _rate(mu0 * L_c_d ** 2 / 2, flow0) - m_c * G * L_c_d
                          + parametric, [theta1]))
    # The impact's split: M (p-^2 - p+^2) / 2 = loss - T_imp, with L_c_d- = -V_up.
    minus = {theta1: alpha, L_c_d: -V_up}
    p_minus, p_plus_V = level(p_form()).xreplace(minus), p_after_impact().xreplace(minus)
    J = jump() * theta1_d
    T_imp = rail_inertia(alpha) * J * (V_up - J / 2)
    claim("at the impact M (p-^2 - p+^2) / 2 = loss - T_imp, T_imp = mu(alpha) j theta1_d- "
          "(V_up - j theta1_d- / 2) = mu(alpha) (L_c_d-^2 - L_c_d+^2) / 2 (L_c_d- = -V_up)",
          equal_on_circle(M * (p_minus ** 2 - p_plus_V ** 2) / 2, impact_loss() - T_imp, [alpha])
          and equal_on_circle(T_imp, rail_inertia(alpha) * (V_up ** 2 - (J - V_up) ** 2) / 2,
                              [alpha]))
    A, B = (level(e[n]) for n in ("A", "B"))
    claim("Eq (23) on level ground: A = M / (m_c (m_w + m_c cos^2 theta1)), B = M (g cos theta1 "
          "- L theta1_d^2) cos(theta1) / (m_w + m_c cos^2 theta1), which bound L_c-ddot by "
          "a_down and a_up (accelerations)",
          equal_on_circle(A, M / (m_c * (m_w + m_c * sp.cos(theta1) ** 2)), [theta1])
          and equal_on_circle(B, M * (g * sp.cos(theta1) - L * theta1_d ** 2) * sp.cos(theta1)
                              / (m_w + m_c * sp.cos(theta1) ** 2), [theta1]))
    return claims


def restitution():
    """R of Eq (22) in the masses: (m_w cos 2 alpha + m_c cos^2 alpha) / (m_w + m_c cos^2
    alpha)."""
    return (m_w * sp.cos(2 * alpha) + m_c * sp.cos(alpha) ** 2) / (
        m_w + m_c * sp.cos(alpha) ** 2)


# --- The bound, as a chain of named closed forms ----------------------------------------

def name(n):
    """The symbol standing for an earlier quantity of the chain."""
    return sp.Symbol(n, real=True)


def bound_chain(push_off=True):
    """The bound as an ordered chain {name: expression}, each in the inputs (m_w, m_c, L, g,
    alpha, L_rail = s, u_max, theta1_d = theta1_d-, the angular speed just before the
    step's impact) and the names before it; ``push_off=False`` holds the mass at rest on
    its rail at the impact (V_hat = 0), the bound of gaits without a push-off.

    * a_down: the largest L_c-ddot between impacts, min(M g / m_c, g + M u_max / (m_c (m_w
      + m_c cos^2 alpha))): lambda2 >= 0 gives L_c-ddot <= (M/m_c)(g - L theta1_d^2 / cos)
      <= M g / m_c; u <= u_max gives A u_max + B <= M u_max / (m_c (m_w + m_c cos^2 alpha))
      + g, since A is largest at |theta1| = alpha and B <= M g cos^2 / (m_w + m_c cos^2)
      <= g.
    * a_up: the largest -L_c-ddot, -A u_max - B <= M (u_max / m_c + max(0, L theta1_d-^2 -
      g cos^2 alpha)) / (m_w + m_c cos^2 alpha), theta1_d <= theta1_d- over the step
      (theta1_d falls over the first half and rises over the second, and R < 1).
    * V_hat: the largest upward speed of the mass at the impact. Backwards from the impact
      the upward speed falls at most at a_up (impacts only add to it), so the run up to the
      impact is at least V^2 / (2 a_up) long; after it the mass moves up at V - J (Eq 20)
      and stops at most at a_down (A3), another (V - J)^2 / (2 a_down): together <= s.
      The root, finite as u_max -> inf (rho = a_down / a_up -> 0: V_hat = J + sqrt(2 s
      a_down)), or sqrt(2 s a_up) when even that cannot reach J.
    * p_minus, p_plus: p just before and just after the impact with L_c_d- = -V_hat.
    * vault: the first half-stance's identity, M L^2 theta1_d(0)^2 / 2 = M p+^2 / 2 - M g L
      (1 - cos alpha) + m_c (integral of H dL_c) + (negative: sin theta1 < 0), and H falls
      from H_plus over it (so the integral over a stroke s is at most s H_plus): a step
      reaches theta1 = 0 only if vault >= 0.
    * V_bar: the largest |L_c_d| over the second half-stance (up: <= V_hat; down: built at
      most at a_down from the jump J after the step's first impact, A3, and stopped at most
      at a_up). P2_bar bounds the parametric term (m_c^2/M) integral of L_c_d^2 sin cos
      dtheta1 over the second half (the first half's is negative).
    * theta1_d0_sq: the second half-stance's identity bounds theta1_d(0)^2 from below
      (H rises to H_minus, so the integral of H dL_c is at most s H_minus).
    * pumping: -m_c times the closed integral of G dL_c is at most m_c s (G(0) - G(alpha-))
      (integrate by parts with L_c centred on its stroke: over a period G rises from
      G(-alpha+) to its largest at mid-stance, falls to G(alpha-) and jumps back up through
      the impact, theta1_d+ = R theta1_d- < theta1_d-: its total variation is 2 (G(0) -
      G(alpha-))), G(0) = g - L theta1_d(0)^2.
    * push_off: T_imp at V_hat; returned = push_off + pumping + P2_bar: the largest energy
      the mass can return in a step ending at theta1_d-.
    * loss: the impact loss; margin = returned - loss.
    """
    ca, sa, c2 = sp.cos(alpha), sp.sin(alpha), sp.cos(2 * alpha)
    s = L_rail
    n = name
    chain = {}
    chain["R"] = restitution()
    chain["j"] = jump()
    chain["mu_impact"] = rail_inertia(alpha)
    chain["loss"] = impact_loss()
    chain["a_down"] = sp.Min(M * g / m_c, g + M * u_max / (m_c * (m_w + m_c * ca ** 2)))
    chain["a_up"] = M * (u_max / m_c + sp.Max(0, L * theta1_d ** 2 - g * ca ** 2)) / (
        m_w + m_c * ca ** 2)
    chain["rho"] = n("a_down") / n("a_up")
    chain["J"] = n("j") * theta1_d
    J, a_dn, a_up, rho = n("J"), n("a_down"), n("a_up"), n("rho")
    if push_off:
        chain["V_hat"] = sp.Piecewise(
            ((J + sp.sqrt(2 * s * a_dn * (1 + rho) - rho * J ** 2)) / (1 + rho),
             rho * J ** 2 <= 2 * s * a_dn),
            (sp.sqrt(2 * s * a_up), True))
    else:
        chain["V_hat"] = sp.S.Zero
    V = n("V_hat")
    chain["p_minus"] = L * theta1_d - m_c / M * sa * V
    chain["p_plus"] = L * c2 * theta1_d + m_c / M * sa * V
    chain["H_plus"] = g * sa ** 2 + L * (n("R") * theta1_d) ** 2 * ca
    chain["H_minus"] = g * sa ** 2 + L * theta1_d ** 2 * ca
    chain["vault"] = M * n("p_plus") ** 2 / 2 + m_c * s * n("H_plus") - M * g * L * (1 - ca)
    chain["V_bar"] = sp.Max(V, sp.Min(sp.sqrt(2 * s * a_up), J + sp.sqrt(2 * s * a_dn)))
    chain["P2_bar"] = m_c ** 2 * sa ** 2 * n("V_bar") ** 2 / (2 * M)
    chain["theta1_d0_sq"] = sp.Max(0, (n("p_minus") ** 2 - 2 * g * L * (1 - ca)
                                       - 2 * m_c / M * s * n("H_minus")
                                       - 2 * n("P2_bar") / M) / L ** 2)
    chain["pumping"] = m_c * s * (g * sa ** 2 + L * theta1_d ** 2 * ca
                                  - L * n("theta1_d0_sq"))
    chain["push_off"] = n("mu_impact") * J * (V - J / 2)
    chain["returned"] = n("push_off") + n("pumping") + n("P2_bar")
    chain["margin"] = n("returned") - n("loss")
    return chain


def rigid_loss():
    """The rough estimate's loss: with the mass held still (a rigid walker, R = cos 2 alpha)
    and no pumping, the slowest vault (M (L cos(2 alpha) theta1_d-)^2 / 2 = M g L (1 - cos
    alpha)) loses M (p-^2 - p+^2) / 2 = M g L (1 - cos alpha) tan^2(2 alpha) of the centre
    of mass's tangential energy."""
    return M * g * L * (1 - sp.cos(alpha)) * sp.tan(2 * alpha) ** 2


def inputs():
    """The chain's inputs, in the order the numbers are given."""
    return (m_w, m_c, L, g, alpha, L_rail, u_max, theta1_d)


def check_chain(chain):
    """The chain's closed forms are the derived ones: at V_up = V_hat, p_minus and p_plus
    are p_form() before and after the impact (p_after_impact), push_off is T_imp, and
    loss is impact_loss (proved in facts); every name is defined before it is used."""
    defined = set(inputs())
    for key, expr in chain.items():
        unknown = {s for s in expr.free_symbols if s not in defined}
        if unknown:
            raise AssertionError(f"{key} uses {unknown} before they are defined")
        defined.add(name(key))
    V = name("V_hat")
    minus = {theta1: alpha, L_c_d: -V}
    if not equal_on_circle(chain["p_minus"], level(p_form()).xreplace(minus), [alpha]):
        raise AssertionError("p_minus is not p just before the impact")
    if not equal_on_circle(chain["p_plus"], p_after_impact().xreplace(minus), [alpha]):
        raise AssertionError("p_plus is not p just after the impact")


# --- Numbers ----------------------------------------------------------------------------

#: Table 1's walker (m_w = 2 m1 + m3 = 3 kg, m_c = 1 kg, L = 0.15 m, eight legs; g = 9.81
#: m/s^2 as in Params) and the prototype of Table 2 mapped as params.PROTOTYPE maps it
#: (m1 = 0.8 kg, m3 = 1.3 + (3.070 - 1.508) kg, m_c = 1.508 kg, L = 0.15 m). The stroke each
#: is driven over in the paper is 2 A_m (A_m = 0.03 m in Table 1, 0.035 m in Section 5.1).
WALKERS = {
    "Table 1": {"m_w": 3.0, "m_c": 1.0, "L": 0.15, "g": 9.81, "legs": 8, "stroke": 0.06},
    "prototype": {"m_w": 2 * 0.8 + 1.3 + (3.070 - 1.508), "m_c": 1.508, "L": 0.15, "g": 9.81,
                  "legs": 8, "stroke": 0.07},
}
#: The force limits of the verdicts [N] (inf: none, Params' default; 58 N, question 1's).
FORCES = (float("inf"), 58.0)
#: The angular speeds theta1_d- scanned for a step that vaults and returns its loss [rad/s].
THETA1_D_MAX, N_SCAN = 40.0, 20001
#: The region's m_c / M (m_w held at Table 1's 3 kg) and its force limits [N].
REGION_FRACTIONS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
REGION_FORCES = (float("inf"), 100.0, 58.0, 20.0)


class Evaluator:
    """The chain evaluated with numpy (lambdify), name after name."""

    def __init__(self, chain):
        import numpy as np
        self.np = np
        self.steps = []
        args = [*inputs(), *(name(k) for k in chain)]
        for key, expr in chain.items():
            self.steps.append((key, sp.lambdify(args, expr, modules="numpy")))

    def __call__(self, values, theta1_d_values):
        """{name: array over theta1_d_values} at the inputs ``values`` (by symbol name)."""
        np = self.np
        th = np.asarray(theta1_d_values, dtype=float)
        base = [values[s.name] for s in inputs()[:-1]] + [th]
        out = {}
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            for key, f in self.steps:
                later = [out.get(k, np.nan) for k, _ in self.steps]
                out[key] = np.broadcast_to(np.asarray(f(*base, *later), dtype=float),
                                           th.shape).copy()
        return out


def _values(walker, stroke, u_limit, m_c_value=None):
    w = WALKERS[walker] if isinstance(walker, str) else walker
    return {"m_w": w["m_w"], "m_c": w["m_c"] if m_c_value is None else m_c_value, "L": w["L"],
            "g": w["g"], "alpha": float(sp.pi / w["legs"]), "L_rail": stroke,
            "u_max": u_limit}


def verdict(evaluate, values):
    """The bound at ``values``: the least theta1_d- that vaults, the least loss and what the
    mass can return there, and the largest margin over the steps that vault."""
    import numpy as np
    th = np.linspace(THETA1_D_MAX / (N_SCAN - 1), THETA1_D_MAX, N_SCAN)
    out = evaluate(values, th)
    vaults = out["vault"] >= 0
    if not vaults.any():
        return {"vaults": False, "walk": False}
    i = int(np.argmax(vaults))
    margin = np.where(vaults, out["margin"], -np.inf)
    k = int(np.argmax(margin))
    return {"vaults": True, "walk": bool(margin[k] >= 0), "theta1_d_min": float(th[i]),
            "least_loss": float(out["loss"][i]), "returned": float(out["returned"][i]),
            "push_off": float(out["push_off"][i]), "pumping": float(out["pumping"][i]),
            "P2_bar": float(out["P2_bar"][i]), "best_margin": float(margin[k]),
            "theta1_d_best": float(th[k])}


def least_stroke(evaluate, walker, u_limit, m_c_value=None, s_max=10.0):
    """The least stroke [m] at which the bound lets the walker walk (more never hurts: every
    term grows with s), by bisection in log s; inf beyond s_max."""
    import math

    def walks(s):
        return verdict(evaluate, _values(walker, s, u_limit, m_c_value))["walk"]
    if not walks(s_max):
        return math.inf
    lo, hi = 1e-6, s_max
    if walks(lo):
        return 0.0
    for _ in range(30):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if walks(mid) else (mid, hi)
    return hi


#: The witness drive (a push-off): the mass's acceleration along its rail prescribed piece by
#: piece, u = (v - B)/A (Eq 23) applied. After each impact a mass still moving up is stopped
#: at v = +a_stop; it is lowered to the rail's lower end L_low bang-bang at +-a_low; held
#: (v = 0) until theta1 = theta_kick; then kicked up at v = -a_kick until the impact. Table 1's
#: walker on level ground, L_low = 0.03 m the lower end of a 0.06 m rail (2 A_m) centred on
#: the frame. tests/support/push_off.py runs the same drive on the paper's printed equations.
WITNESS = {"a_stop": 30.0, "a_low": 20.0, "a_kick": 55.0, "theta_kick": 0.34, "L_low": 0.03,
           "L3": 0.2, "theta1_d": 3.5, "steps": 60}


def _witness_model(entries, walker, drive):
    """The lambdified pieces of the model the witness needs, on level ground: theta1-ddot
    (zero dynamics), lambda2 and u (v given), the impact map and its loss."""
    e = {k: expr for k, (_, expr) in entries.items()}
    w = WALKERS[walker]
    val = {m_w: w["m_w"], m_c: w["m_c"], L: w["L"], g: w["g"], alpha: sp.pi / w["legs"],
           L3: drive["L3"], phi: 0}
    state = (theta1, L_c, theta1_d, L_c_d)
    return {"acc": sp.lambdify((theta1, v), e["theta1_dd_zero_dynamics"].subs(val), "numpy"),
            "lambda2": sp.lambdify((*state, v), e["lambda2_zero_dynamics"].subs(val), "numpy"),
            "u": sp.lambdify((*state, v), ((v - e["B"]) / e["A"]).subs(val), "numpy"),
            "impact": sp.lambdify(state, e["impact_map"].subs(val), "numpy"),
            "loss": sp.lambdify(state, e["impact_loss"].subs(val), "numpy"),
            "alpha": float(sp.pi / w["legs"]), "L": w["L"]}


def _witness_piece(f, x, accel, until_theta=None, duration=None):
    """One piece at L_c-ddot = accel from x: theta1 integrated (DOP853), L_c a parabola;
    until theta1 = until_theta or for duration. Returns ((solution, accel, L_c, L_c_d at
    its start, its length), x at its end)."""
    import numpy as np
    from scipy.integrate import solve_ivp

    def rhs(t, y):
        return [y[1], f["acc"](y[0], accel)]

    def back(t, y):
        return y[1]
    back.terminal, back.direction = True, -1.0
    events = [back]
    if until_theta is not None:
        def reach(t, y):
            return y[0] - until_theta
        reach.terminal, reach.direction = True, 1.0
        events.append(reach)
    sol = solve_ivp(rhs, (0.0, duration if duration is not None else 10.0), [x[0], x[2]],
                    method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True, events=events)
    if sol.t_events[0].size or (duration is None and not sol.t_events[1].size):
        raise ValueError("the witness drive does not reach its impact")
    T = sol.t[-1]
    end = np.array([sol.y[0, -1], x[1] + x[3] * T + accel * T ** 2 / 2, sol.y[1, -1],
                    x[3] + accel * T])
    return (sol, accel, x[1], x[3], T), end


def _witness_step(f, x, drive):
    """One step of the witness drive from just after an impact: its pieces, x just before
    the next impact and just after it."""
    import numpy as np
    pieces = []

    def run(accel, **how):
        nonlocal x
        p, x = _witness_piece(f, x, accel, **how)
        pieces.append(p)
    if x[3] < 0:
        run(drive["a_stop"], duration=-x[3] / drive["a_stop"])
    distance = drive["L_low"] - x[1]
    if distance > 0:
        tau = float(np.sqrt(distance / drive["a_low"]))
        run(drive["a_low"], duration=tau)
        run(-drive["a_low"], duration=tau)
    run(0.0, until_theta=drive["theta_kick"])
    run(-drive["a_kick"], until_theta=f["alpha"])
    x[0] = f["alpha"]
    return pieces, x.copy(), np.array(f["impact"](*x), dtype=float).ravel()


def witness(entries, walker="Table 1", drive=WITNESS):
    """The push-off drive's period-one gait on level ground, found by iterating its step map
    (it is stable) from the impact posture with the mass at rest at L_low. Within a piece
    v = L_c-ddot is constant, so L_c is a parabola in time and only theta1 is integrated
    (scipy's DOP853), by the zero dynamics (Eqs 10, 24-25) on level ground; lambda2 and u
    come from the record (Section 2.1, Eq 23), the impact from Eqs (16), (20), (21).
    Returns the step's numbers (the extremes over 4001 samples of each piece)."""
    import numpy as np
    f = _witness_model(entries, walker, drive)
    x = np.array([-f["alpha"], drive["L_low"], drive["theta1_d"], 0.0])
    for _ in range(drive["steps"]):
        pieces, x_minus, x_next = _witness_step(f, x, drive)
        change, x = float(np.max(np.abs(x_next - x))), x_next
    out = {"lambda2_min": np.inf, "u_peak": 0.0, "L_c_min": np.inf, "L_c_max": -np.inf,
           "work": 0.0, "period": 0.0}
    for sol, accel, L0, Ld0, T in pieces:
        t = np.linspace(0.0, T, 4001)
        th, thd = sol.sol(t)
        Lc, Lcd = L0 + Ld0 * t + accel * t ** 2 / 2, Ld0 + accel * t
        force = f["u"](th, Lc, thd, Lcd, accel) * np.ones_like(t)
        power = force * Lcd
        out["lambda2_min"] = min(out["lambda2_min"],
                                 float(np.min(f["lambda2"](th, Lc, thd, Lcd, accel))))
        out["u_peak"] = max(out["u_peak"], float(np.max(np.abs(force))))
        out["L_c_min"] = min(out["L_c_min"], float(Lc.min()))
        out["L_c_max"] = max(out["L_c_max"], float(Lc.max()))
        out["work"] += float(np.sum((power[1:] + power[:-1]) * np.diff(t)) / 2)
        out["period"] += float(T)
    out.update({"theta1_d_minus": float(x_minus[2]), "L_c_d_minus": float(x_minus[3]),
                "theta1_d_plus": float(x[2]), "loss": float(f["loss"](*x_minus)),
                "stroke": out["L_c_max"] - out["L_c_min"],
                "speed": 2 * f["L"] * float(np.sin(f["alpha"])) / out["period"]})
    if change > 1e-12:
        raise AssertionError(f"the witness's step map has not converged (change {change})")
    return out


def _g(x, digits=3):
    """A number for the report, to ``digits`` significant digits."""
    if x == float("inf"):
        return "inf"
    return f"{x:.{digits}g}"


def _force(u_limit):
    return "none" if u_limit == float("inf") else f"{_g(u_limit)} N"


def numbers(entries):
    """Everything the report states: per walker and force limit the verdict at the paper's
    stroke and the least stroke; the rough estimate's numbers; the region's boundary; the
    witness gait and the bound at its stroke and peak force."""
    chain, plain = bound_chain(), bound_chain(push_off=False)
    ev, ev_plain = Evaluator(chain), Evaluator(plain)
    out = {"walkers": {}, "region": []}
    wit = witness(entries)
    at = _values("Table 1", wit["stroke"], wit["u_peak"])
    bound_at = ev(at, [wit["theta1_d_minus"]])
    wit.update({"vault_bound": float(bound_at["vault"][0]),
                "returned_bound": float(bound_at["returned"][0]),
                "s_min": least_stroke(ev, "Table 1", wit["u_peak"])})
    out["witness"] = wit
    for walker, w in WALKERS.items():
        alpha_v = float(sp.pi / w["legs"])
        sub = {m_w: w["m_w"], m_c: w["m_c"], L: w["L"], g: w["g"], alpha: sp.pi / w["legs"]}
        rows = {}
        for u_limit in FORCES:
            rows[u_limit] = {
                "at_stroke": verdict(ev, _values(walker, w["stroke"], u_limit)),
                "s_min": least_stroke(ev, walker, u_limit),
            }
        out["walkers"][walker] = {
            "M": w["m_w"] + w["m_c"], "fraction": w["m_c"] / (w["m_w"] + w["m_c"]),
            "alpha": alpha_v, "stroke": w["stroke"],
            "kept": float(kept_fraction().subs(sub)), "rigid_loss": float(rigid_loss().subs(sub)),
            "rigid_impact_loss": float((rigid_loss() * m_w / (m_w + m_c * sp.cos(alpha) ** 2))
                                       .subs(sub)),
            "forces": rows,
            "plain": {"at_stroke": verdict(ev_plain, _values(walker, w["stroke"], math_inf())),
                      "s_min": least_stroke(ev_plain, walker, math_inf())},
        }
    base = WALKERS["Table 1"]
    for f in REGION_FRACTIONS:
        mc = base["m_w"] * f / (1 - f)
        row = {"fraction": f, "m_c": mc}
        for u_limit in REGION_FORCES:
            row[u_limit] = least_stroke(ev, "Table 1", u_limit, mc) / base["L"]
        row["plain"] = least_stroke(ev_plain, "Table 1", math_inf(), mc) / base["L"]
        out["region"].append(row)
    return out


def math_inf():
    return float("inf")


def report_section(claims, nums):
    """DERIVATION.md's section on level ground."""
    lines = ["## Level ground", "",
             "derive/level_ground.py, beyond the paper: can the wobbling mass alone "
             "keep the walker going on level ground (phi = 0)? Over a period gravity does no "
             "work, so the actuator's work per step must equal the impact loss.", "",
             "Proved exactly (zero remainder on the unit circle, from the record's entries):", ""]
    lines += [f"- {text}: {'holds' if ok else '**fails**'}" for text, ok in claims]
    lines += ["", "### The bound", "",
              "A rigorous upper bound, not the supremum: the largest energy the mass can "
              "return in a step that ends at theta1_d- (`returned` of generated/level_ground."
              "json, the chain of closed forms in derive/level_ground.py's bound_chain), "
              "against the impact loss of that step (`loss`), over the steps that can vault "
              "mid-stance (`vault` >= 0). Assumptions: (A1) a period-one gait (the mass's "
              "state repeats every step) walking forward on level ground, lambda2 >= 0 "
              "throughout, its moment arm positive; (A2) the mass within a stroke s = L_rail, "
              "|u| <= u_max; (A3) no run of the mass in one direction spans two impacts; "
              "nothing else (u may be impulsive without a force limit).", "",
              "    returned = push_off + pumping + P2_bar", "",
              "- push_off = mu(alpha) J (V_hat - J/2), J = j theta1_d-: what the mass's motion "
              "up its rail gives up at the impact; a mass thrown up just before the impact "
              "(upward speed V_hat, from V^2/(2 a_up) + (V - J)_+^2/(2 a_down) <= s) keeps "
              "the centre of mass's velocity along the new tangent, p+ = L cos(2 alpha) "
              "theta1_d- + (m_c/M) sin(alpha) V.",
              "- pumping = m_c s (G(0) - G(alpha-)): the mass lifted where the effective "
              "gravity along the rail G = g cos^2 theta1 - L theta1_d^2 cos theta1 is largest "
              "(mid-stance) and lowered where it is smallest (the impact), with theta1_d(0) "
              "bounded below by the second half-stance's energy identity.",
              "- P2_bar: the parametric term (m_c^2/M) integral of L_c_d^2 sin cos dtheta1 over "
              "the second half-stance, with |L_c_d| <= V_bar.", "",
              "A step vaults only if vault = M p+^2/2 + m_c s H(-alpha) - M g L (1 - cos alpha) "
              ">= 0 (the first half-stance's identity, the mass lowered by s where H = g - G is "
              "largest). Walking needs a theta1_d- with vault >= 0 and returned >= loss; the "
              "least loss is the loss at the least theta1_d- that vaults. Every term grows "
              "with the stroke, so the walkable strokes are those above a least stroke s_min. "
              f"theta1_d- is scanned over (0, {_g(THETA1_D_MAX)}] rad/s in {N_SCAN} points. "
              "crw_sym.design.level evaluates the same chain without sympy "
              "(level_ground_bound, level_ground_region).", ""]
    lines += ["### The rough estimate, derived", ""]
    for walker, w in nums["walkers"].items():
        lines.append(
            f"- {walker} (M = {_g(w['M'])} kg, m_c/M = {_g(w['fraction'])}): with the mass at "
            f"rest on its rail the impact keeps {_g(w['kept'])} of T (cos^2(2 alpha) = 1/2 "
            f"only as m_c -> 0). A rigid walker with no pumping vaults at the least speed "
            f"losing M g L (1 - cos alpha) tan^2(2 alpha) = {_g(w['rigid_loss'])} J of the "
            f"centre of mass's tangential energy per step; the model's impact loss at that "
            f"speed is {_g(w['rigid_impact_loss'])} J (the rest goes into the mass's motion "
            f"along its rail, Eq 20).")
    lines += ["", "### Verdicts", "",
              "| walker | u_max | stroke s [m] | least theta1_d- that vaults [rad/s] | least "
              "loss [J] | returned there [J] (push-off + pumping + P2) | largest margin [J] | "
              "walking | s_min [mm] |", "|---|---|---|---|---|---|---|---|---|"]
    for walker, w in nums["walkers"].items():
        for u_limit, r in w["forces"].items():
            v, s = r["at_stroke"], w["stroke"]
            if not v["vaults"]:
                lines.append(f"| {walker} | {_force(u_limit)} | {_g(s)} | no step vaults | - | "
                             f"- | - | ruled out | {_g(r['s_min'] * 1e3)} |")
                continue
            lines.append(
                f"| {walker} | {_force(u_limit)} | {_g(s)} | {_g(v['theta1_d_min'])} | "
                f"{_g(v['least_loss'])} | {_g(v['returned'])} ({_g(v['push_off'])} + "
                f"{_g(v['pumping'])} + {_g(v['P2_bar'])}) | {_g(v['best_margin'])} | "
                f"{'not ruled out' if v['walk'] else 'ruled out'} | {_g(r['s_min'] * 1e3)} |")
    lines += ["", "Without a push-off (the mass at rest on its rail at every impact, V_hat = 0, "
              "no force limit) the bound needs a longer stroke:", ""]
    for walker, w in nums["walkers"].items():
        v = w["plain"]["at_stroke"]
        lines.append(f"- {walker}: s_min = {_g(w['plain']['s_min'] * 1e3)} mm; at s = "
                     f"{_g(w['stroke'])} m the largest margin is "
                     f"{_g(v['best_margin']) if v['vaults'] else '-'} J.")
    wit = nums["witness"]
    lines += ["", "### A gait: the push-off", "",
              "The bound is not the last word: derive/level_ground.py's witness drive (WITNESS: "
              "the mass's acceleration along the rail prescribed piece by piece; after each "
              f"impact a mass still moving up is stopped at {_g(WITNESS['a_stop'])} m/s^2, "
              f"lowered to the rail's lower end bang-bang at {_g(WITNESS['a_low'])} m/s^2, "
              f"held until theta1 = {_g(WITNESS['theta_kick'])} rad and kicked up at "
              f"{_g(WITNESS['a_kick'])} m/s^2 until the impact) walks Table 1's walker on level "
              "ground in a stable period-one gait (its step map, iterated, converges to it): "
              f"theta1_d- = {_g(wit['theta1_d_minus'], 4)} rad/s, the "
              f"mass moving up at {_g(-wit['L_c_d_minus'], 3)} m/s at the impact, a step of "
              f"{_g(wit['period'], 3)} s ({_g(wit['speed'], 3)} m/s), the rail travel "
              f"{_g(wit['stroke'] * 1e3, 3)} mm, the peak force {_g(wit['u_peak'], 3)} N, "
              f"lambda2 >= {_g(wit['lambda2_min'], 3)} N, and the actuator's work per step "
              f"{_g(wit['work'], 4)} J against an impact loss of {_g(wit['loss'], 4)} J. The "
              f"bound at its stroke and peak force: vault = {_g(wit['vault_bound'], 3)} J >= 0, "
              f"returned = {_g(wit['returned_bound'], 3)} J >= its loss, s_min = "
              f"{_g(wit['s_min'] * 1e3, 3)} mm <= its travel. tests/support/push_off.py runs "
              "the same drive on the paper's printed equations. So level walking is possible "
              "for Table 1's walker within the paper's stroke: not by pumping, but by a push-off "
              "timed to the impact, which the paper's sinusoidal tracking does not make.",
              "", "### The region", "",
              "The least stroke s_min / L at which the bound lets Table 1's walker walk on level "
              "ground, against m_c / M (m_w = 3 kg, L = 0.15 m, eight legs held): walking is "
              "ruled out below each column's value and not ruled out above it.", "",
              "| m_c / M | m_c [kg] | " + " | ".join(f"u_max {_force(f)}" for f in REGION_FORCES)
              + " | no push-off |",
              "|---|---|" + "---|" * (len(REGION_FORCES) + 1)]
    for row in nums["region"]:
        lines.append(f"| {_g(row['fraction'])} | {_g(row['m_c'])} | "
                     + " | ".join(_g(row[f]) for f in REGION_FORCES) + f" | {_g(row['plain'])} |")
    lines += ["", "A 0 means any stroke: with no force limit an impulsive kick at the impact "
              "alone returns mu(alpha) J^2 / 2, m_c cos^2(alpha) / m_w times the loss, enough "
              "once m_c cos^2 alpha >= m_w. The no-push-off column holds the mass at rest on "
              "its rail at every impact (no force limit): the rough estimate's mechanism, which "
              "needs a stroke of the order of the leg at Table 1's mass."]
    return "\n".join(lines)


def derive(entries):
    """The level-ground record (generated/level_ground.json: {name: (label, expr)}) and the
    report section, from the pipeline's entries."""
    claims = facts(entries)
    if not all(ok for _, ok in claims):
        raise AssertionError(f"a level-ground fact fails: {[c for c, ok in claims if not ok]}")
    chain, plain = bound_chain(), bound_chain(push_off=False)
    check_chain(chain)
    check_chain(plain)
    record = {f"bound.{k}": ("level", v) for k, v in chain.items()}
    record.update({f"bound_without_push_off.{k}": ("level", v) for k, v in plain.items()})
    record["p"] = ("8, 28-31", p_form())
    record["p_rate"] = ("10", p_rate())
    record["p_plus"] = ("13-21", p_after_impact())
    record["rail_inertia"] = ("8, 28-31", rail_inertia())
    record["kept_fraction"] = ("16, 20, 21", kept_fraction())
    record["rigid_loss"] = ("16, 22", rigid_loss())
    G, H = effective_gravities()
    record["G"], record["H"] = ("10", G), ("10", H)
    nums = numbers(entries)
    for key, value in nums["witness"].items():      # 6 significant digits, as rationals
        record[f"witness.{key}"] = ("level", sp.Rational(f"{value:.6g}"))
    return record, report_section(claims, nums)

