"""The variational equations of the zero dynamics: the return map's Jacobian on the fast path.

Under exact tracking (Eqs 24-25) theta1 obeys the zero dynamics theta1'' = F(theta1, v)
(control.zero_dynamics_compact) with v = L_d'' + K_D e' + K_P e of Eq (25), and the
tracking error e = L_d - L_c obeys e'' + K_D e' + K_P e = 0. So v depends on the start
x0 = (theta1, L_c, theta1_d, L_c_d)(t0) only through e, linearly, and not at all through
theta1(t0), theta1_d(t0). The sensitivity w_j = dtheta1/dx0[j] therefore obeys

    w_j'' = F_theta1(theta1, v) w_j + F_v(theta1) dv/dx0[j],   dv/dx0[j] = 0 for
    j = theta1, theta1_d,

with w_j(t0) = 1 for j = theta1, w_j'(t0) = 1 for j = theta1_d, and zero otherwise; and
dv/dL_c(t0), dv/dL_c_d(t0) come from the tracking error's closed form (linear in its
start, src/crw_sym/_c/paths.c). Emitted as one Taylor recurrence for theta1 and its four
sensitivities together (Taylor mode, as derive/taylor.py), so the sin and cos series of
theta1 are shared; the tests prove it against the derivative of theta1's own series.
"""
import sympy as sp

from . import control, taylor
from .symbols import theta1, v, x_reduced

#: The columns of Phi = dx/dx0 (x0 in the order of the reduced state, Eq 10).
COLUMNS = tuple(s.name for s in x_reduced)
#: w_j = dtheta1/dx0[j] and dv_j = dv/dx0[j], one per column.
W = sp.Matrix(sp.symbols(" ".join(f"w_{n}" for n in COLUMNS), real=True))
DV = sp.Matrix(sp.symbols(" ".join(f"dv_{n}" for n in COLUMNS), real=True))


def free_of_v():
    """The columns whose start v does not see: Eq (25) reads only L_c and L_c_d of the
    state, and they follow e alone, whose equation reads no theta1."""
    return tuple(n for n, x in zip(COLUMNS, x_reduced) if sp.diff(control.outer_loop(), x) == 0)


def _dv():
    """dv/dx0[j] for every column: zero where v does not depend on x0[j]."""
    free = free_of_v()
    return [0 if n in free else d for n, d in zip(COLUMNS, DV)]


def sensitivity_equations(F):
    """w_j'' for every column j: F_theta1 w_j + F_v dv_j."""
    return sp.Matrix([sp.diff(F, theta1) * w + sp.diff(F, v) * d for w, d in zip(W, _dv())])


def derive(F):
    """(sensitivity_equations of F, the proof): equal, exactly, to the second route, the
    rate of F along a family of solutions, d/deps F(theta1 + eps w_j, v + eps dv_j) at
    eps = 0. Raises AssertionError if they differ."""
    W_dd = sensitivity_equations(F)
    eps = sp.Symbol("eps")
    for w, d, e in zip(W, _dv(), W_dd):
        along = sp.diff(F.subs({theta1: theta1 + eps * w, v: v + eps * d}), eps).subs(eps, 0)
        if sp.simplify(along - e) != 0:
            raise AssertionError(f"the sensitivity equation of {w} is not F's rate")
    return W_dd, ("not in the paper: the variational equations of the zero dynamics, "
                  "w_j'' = F_theta1 w_j + F_v dv_j for w_j = dtheta1/dx0[j], with dv/dx0 = 0 "
                  f"for {' and '.join(free_of_v())} (Eq 25 reads neither); proved equal "
                  "to the rate of F along a family of solutions, exactly. Emitted as one "
                  "Taylor recurrence with theta1's, for the return map on the fast path")


def taylor_function(F, W_dd, printer, unpack_params):
    """(prototypes with their comments, definitions) of
    ``void crw_zero_dynamics_variational_taylor(const double *V, const double *DV, int order,
    const double *C, double *Y, double *W)``: the coefficients of theta1 (as
    crw_zero_dynamics_taylor) and of its sensitivities to x0, from W_dd (the
    sensitivity_equations of F); and of its constants' function (taylor.constants_function)."""
    n = taylor.MAX_ORDER + 1
    rows = {w: f"W_{c}" for w, c in zip(W, COLUMNS)}
    inputs = {d: f"DV_{c}" for d, c in zip(DV, COLUMNS)}
    em = taylor._Emitter(printer, {theta1: "Y", v: "V", **rows, **inputs})
    outputs = [("Y", em.node(sp.sympify(F)))]
    outputs += [(rows[w], em.node(sp.sympify(e))) for w, e in zip(W, W_dd)]
    if any(kind != "series" for _, (kind, _) in outputs):
        raise ValueError("a second derivative does not depend on the series")
    stores = [f"        {a}[k + 2] = {root}[k] * crw_taylor_recip[k + 1]"
              " * crw_taylor_recip[k + 2];" for a, (_, root) in outputs]
    body = taylor._without_dead(em.body + stores, "Y")
    arrays = [a for a in em.names if any(taylor._mentions(line, a) for line in body)]
    name = "crw_zero_dynamics_variational_taylor"
    c_proto, c_def, reads = taylor.constants_function(name, em, unpack_params)
    aliases = [f"    double *{rows[w]} = W + {i * n};" for i, w in enumerate(W)]
    aliases += [f"    const double *{inputs[d]} = DV + {i * n};" for i, d in enumerate(DV)
                if any(taylor._mentions(line, inputs[d]) for line in body)]
    proto = (f"void {name}(const double *V, const double *DV, int order, const double *C,"
             " double *Y, double *W)")
    rows_doc = ", ".join(COLUMNS)
    comment = (
        "/* Eqs (10), (24)-(25): the Taylor coefficients of theta1 under the zero dynamics\n"
        " * (as crw_zero_dynamics_taylor) and of its sensitivities w_j = dtheta1/dx0[j] to the\n"
        f" * start x0 = ({rows_doc}), from w_j'' = F_theta1 w_j + F_v dv/dx0[j].\n"
        f" * Y[0], Y[1], V as crw_zero_dynamics_taylor; C: {name}_constants; W: 4 rows of"
        f" {n}, row j holding w_j and w_j' in\n * W[{n} j], W[{n} j + 1] (in) and"
        " its coefficients (out); DV: 4 rows of the same length, the\n * Taylor coefficients"
        " of dv/dx0[j] (rows theta1 and theta1_d are not read: v does not depend\n * on them).\n"
        f" * order <= {taylor.MAX_ORDER}.\n */")
    body = reads + aliases + [
        f"    double {taylor.declared(em, arrays)};",
        "    for (int k = 0; k + 2 <= order; k++) {", *body, "    }"]
    return (f"{c_proto}\n\n{comment}\n{proto};",
            f"{c_def}\n\nCRW_SERIES_CLONES\n{proto}\n{{\n" + "\n".join(body) + "\n}")
