"""Parameter sensitivities of the hybrid walker: the partial derivatives the forward
variational equations and the saltation need, emitted as C (generated/crw_sensitivity.[ch]).

Between impacts the state x = (theta1, L_c, theta1_d, L_c_d) obeys x' = f(x, t, p) under
each drive of DRIVES: the closed loop of Eq (10) with u of Eqs (24)-(25) and L_d of Eq (26)
written out in t (so that df/dp carries L_d's own dependence on A_m and f_c); Eq (10) with
the spring-damper's u; or the closed loop tracking the phase reset's or the Fourier drive's
L_d, written out in the time since the last impact (its t). The sensitivities Y = dx/d(z0, p) obey
Y' = df/dx Y + df/dt dt/d(z0, p) + [0 | df/dp], df/dt the explicit derivative: for the
phase reset the drive's time t - t_r moves with the last impact's t_r. At an impact,
the guard theta1 - theta1_impact(p) (Eq 21) fixes dt_i, and the reset of Eqs (16), (20),
(21) maps the variation through d(x+)/dx and d(x+)/dp; theta1 just after it, phi - alpha
(Eq 21), depends on phi. The actuator's power P = u L_c_d (Eq 1), u itself and lambda2 of
Section 2.1 under the drive, with their derivatives in x, t and p, give the works and the
gradients of the gait's extrema.

Everything is read from the record (generated/expressions.json), so the C can be
regenerated from it alone; the parameters are those of p[] (codegen.PARAMS) that vary
continuously: alpha follows from the integer number of legs, and L_rail and u_max are
limits checked by events, absent from the flow and the impact.
"""
from dataclasses import dataclass

import sympy as sp

from . import codegen, control
from .symbols import (
    FOURIER_A,
    FOURIER_B,
    K_D,
    K_P,
    L3,
    L_0,
    A_m,
    L,
    L_c_d,
    L_d,
    L_d_d,
    L_d_dd,
    L_rail,
    alpha,
    c,
    f_c,
    g,
    k,
    m_c,
    m_w,
    phase_0,
    phi,
    t,
    tau,
    theta1,
    u,
    u_max,
)

#: The parameters of p[] differentiated by: every one that varies continuously.
FIXED = (alpha, L_rail, u_max)
SENSITIVITY = tuple(s for s in codegen.PARAMS if s not in FIXED)
#: Layout of the state array x[] (Eq 10).
STATE = codegen.STATE
NS = len(SENSITIVITY)


@dataclass(frozen=True)
class Drive:
    """A law driving the wobbling mass: its name (the C functions' infix, Params.drive, and
    its crw_mode's, mode()),
    the record entry of its vector field (with L_d of Eq 26 as inputs, or u), of its force
    u (Eq 1; a matrix's first entry), the record entries that give (L_d, L_d_d, L_d_dd)
    (none for a drive without L_d), whether its time is the time since the last impact
    (tau, the phase reset) rather than t, and the parameters its dynamics read beyond the
    walker's (m_w, m_c, L, L3, g, phi). A new drive is one more entry of DRIVES."""

    name: str
    flow: str
    force: str
    desired: tuple[str, ...]
    resets: bool
    own: tuple[sp.Symbol, ...]


DRIVES = (Drive("tracking", "closed_loop", "u_control", ("L_d", "L_d_d", "L_d_dd"), False,
                (A_m, f_c, K_P, K_D)),
          Drive("spring", "flow", "u_spring", (), False, (k, c, L_0)),
          Drive("phase_reset", "closed_loop", "u_control", ("L_d_phase_reset",), True,
                (A_m, f_c, K_P, K_D, phase_0)),
          Drive("fourier", "closed_loop", "u_control", ("L_d_fourier",), True,
                (f_c, K_P, K_D, L_0, *FOURIER_A, *FOURIER_B)))
#: The walker's own parameters, which every drive's dynamics read.
WALKER = (m_w, m_c, L, L3, g, phi)
#: The functions emitted per drive (crw_sens_<drive>_<quantity>), in crw_sens_drive_t.
QUANTITIES = ("flow", "power", "force", "lambda2")


def _in_time(e, drive, expr):
    """expr under the drive: u by its force, L_d and its derivatives written out in the
    drive's time t (Eq 26, or the phase reset's tau renamed t)."""
    desired = [x for name in drive.desired for x in sp.Matrix([e[name]])]
    force = sp.Matrix([e[drive.force]])[0]
    out = sp.sympify(expr).xreplace({u: force})
    out = out.xreplace(dict(zip((L_d, L_d_d, L_d_dd), desired)))
    return out.xreplace({tau: t})


def _labelled(prefix, exprs, by):
    """[(label, d expr / d symbol)] row-major over exprs and by."""
    return [(f"d({prefix[i]})/d({s.name})", sp.diff(x, s))
            for i, x in enumerate(exprs) for s in by]


def reads(e, drive):
    """The parameters of SENSITIVITY the drive's field and lambda2 depend on, in order."""
    read = [_in_time(e, drive, fi) for fi in e[drive.flow]] + [_in_time(e, drive, e["lambda2"])]
    used = set().union(*(x.free_symbols for x in read))
    return [s for s in SENSITIVITY if s in used]


def drive_outputs(e, drive):
    """The generated groups of one drive: (C name, doc, outputs) with inputs (x, t, p)."""
    names = [s.name for s in STATE]
    rates = [f"d{n}/dt" for n in names]
    f = [_in_time(e, drive, fi) for fi in e[drive.flow]]
    force = _in_time(e, drive, u)
    lambda2 = _in_time(e, drive, e["lambda2"])
    power = force * L_c_d
    return [
        (f"crw_sens_{drive.name}_flow",
         "Eq (10) under the drive: the field f, df/d(x, t) (row-major 4x5, t explicit) and "
         "df/dp (row-major 4 x CRW_NS), L_d written out in the drive's time t.",
         list(zip(rates, f)) + _labelled(rates, f, (*STATE, t))
         + _labelled(rates, f, SENSITIVITY)),
        (f"crw_sens_{drive.name}_power",
         "Eq (1) under the drive: the actuator's power P = u L_c_d on the wobbling mass, "
         "dP/dx, dP/dt (explicit), dP/dp.",
         [("P", power)] + _labelled(["P"], [power], (*STATE, t))
         + _labelled(["P"], [power], SENSITIVITY)),
        (f"crw_sens_{drive.name}_force",
         "The drive's u: u, du/dx, du/dt (explicit, through L_d), du/dp.",
         [("u", force)] + _labelled(["u"], [force], (*STATE, t))
         + _labelled(["u"], [force], SENSITIVITY)),
        (f"crw_sens_{drive.name}_lambda2",
         "Section 2.1: lambda2 under the drive, d/dx, d/dt (explicit), d/dp.",
         [("lambda2", lambda2)] + _labelled(["lambda2"], [lambda2], (*STATE, t))
         + _labelled(["lambda2"], [lambda2], SENSITIVITY)),
    ]


def impact_outputs(e):
    """The impact's groups: the reset of Eqs (16), (20), (21) with its derivatives, and
    the guard and the post-impact posture of Eq (21)."""
    plus = [f"{s.name}+" for s in STATE]
    reset = list(e["impact_map"])
    guard = theta1 - e["theta1_impact"]
    posture = e["theta1_fall"]
    return [
        ("crw_sens_impact",
         "Eqs (16), (20), (21): x+ (x[0] the pre-impact angle phi + alpha), d(x+)/dx "
         "(row-major 4x4), d(x+)/dp (row-major 4 x CRW_NS).",
         [("x", STATE), ("p", codegen.PARAMS)],
         list(zip(plus, reset)) + _labelled(plus, reset, STATE)
         + _labelled(plus, reset, SENSITIVITY)),
        ("crw_sens_guard",
         "Eq (21): the impact guard theta1 - (phi + alpha): d/dx, d/dp; then d(theta1+)/dp, "
         "theta1 just after the impact (phi - alpha).",
         [("p", codegen.PARAMS)],
         _labelled(["guard"], [guard], STATE) + _labelled(["guard"], [guard], SENSITIVITY)
         + _labelled(["theta1+"], [posture], SENSITIVITY)),
    ]


def facts(entries):
    """What the sensitivities' structure owes to the model, proved exactly: (claim, holds)."""
    e = {name: expr for name, (_, expr) in entries.items()}
    claims = []
    for drive in (d for d in DRIVES if d.flow == "closed_loop"):     # Eqs (24)-(26)
        row = _in_time(e, drive, e[drive.flow][3])
        claims.append((f"{drive.name}: the L_c_d row of the closed loop is v of Eq (25) with "
                       "its L_d, so its d/dp vanish in every parameter but "
                       f"{', '.join(s.name for s in drive.own)}",
                       sp.simplify(row - _in_time(e, drive, control.outer_loop())) == 0
                       and not set(WALKER) & row.free_symbols))
    for drive in DRIVES:
        field = [_in_time(e, drive, fi) for fi in e[drive.flow]]
        used = set(reads(e, drive))
        claims.append((f"{drive.name}: its field and lambda2 read the parameters "
                       f"{', '.join(s.name for s in WALKER + drive.own)} and no other",
                       used == set(WALKER + drive.own)))
        if not drive.desired:
            claims.append((f"{drive.name}: its field does not depend on the time, so the "
                           "gait's period is free", not any(fi.has(t) for fi in field)))
    guard = theta1 - e["theta1_impact"]
    only_phi = [sp.diff(guard, q) for q in SENSITIVITY] == [-1 if q == phi else 0
                                                             for q in SENSITIVITY]
    posture = [sp.diff(e["theta1_fall"], q) for q in SENSITIVITY] == [
        1 if q == phi else 0 for q in SENSITIVITY]
    claims.append(("the impact guard theta1 - (phi + alpha) and the posture after it, "
                   "phi - alpha (Eq 21), move with phi alone, by -1 and +1", only_phi and posture))
    return claims


def report_section(entries):
    """The derivation report's section: what is emitted, and facts()."""
    e = {name: expr for name, (_, expr) in entries.items()}
    lines = ["## Sensitivities", "",
             "Emitted into `generated/crw_sensitivity.[ch]` by derive/sensitivity.py for the "
             "forward variational equations in the parameters "
             f"({', '.join(s.name for s in SENSITIVITY)}; alpha follows from the integer "
             "legs, L_rail and u_max are limits outside the dynamics):", "",
             "| C function | outputs |", "| --- | --- |"]
    groups = [(name, outputs) for drive in DRIVES
              for name, _, outputs in drive_outputs(e, drive)] + \
        [(name, outputs) for name, _, _, outputs in impact_outputs(e)]
    lines += [f"| `{name}` | {len(outputs)} |" for name, outputs in groups]
    lines += ["", "Proved exactly:", ""]
    lines += [f"- {claim}: {'holds' if holds else '**fails**'}" for claim, holds in facts(entries)]
    return "\n".join(lines)


def emit(entries):
    """(header, source) of generated/crw_sensitivity.[ch] from the record ``entries``."""
    e = {name: expr for name, (_, expr) in entries.items()}
    signature = [("x", STATE), ("t", None), ("p", codegen.PARAMS)]
    groups = [(name, doc, signature, outputs) for drive in DRIVES
              for name, doc, outputs in drive_outputs(e, drive)]
    groups += impact_outputs(e)
    protos, defs = [], []
    for name, doc, sig, outputs in groups:
        proto, definition = codegen.function(name, doc, sig, outputs)
        protos.append(proto)
        defs.append(definition)
    index = ", ".join(str(codegen.PARAMS.index(s)) for s in SENSITIVITY)
    protos.append(f"/* Index in p[] of each sensitivity parameter, in the order of the d/dp "
                  f"columns. */\nextern const int crw_sens_param_index[{NS}];")
    defs.append(f"const int crw_sens_param_index[{NS}] = {{{index}}};")
    roles = ", ".join(QUANTITIES)
    table = ", ".join(f"[{mode(d)}] = {{"
                      + ", ".join(f"crw_sens_{d.name}_{q}" for q in QUANTITIES)
                      + f", {int(d.resets)}, {{"
                      + ", ".join(str(int(s in reads(e, d))) for s in SENSITIVITY) + "}}"
                      for d in DRIVES)
    protos.append("/* Each drive's functions above, by its crw_mode (mode.h: the one drive enum; "
                  "a mode\n * without sensitivities has NULL functions); resets is 1 when the "
                  "drive's t is the\n * time since the last impact (the phase reset), 0 when "
                  "it is t; reads[j] is 1 when\n * its field or lambda2 depends on the "
                  "parameter of column j. */\n"
                  "typedef void (*crw_sens_fn)(const double *x, double t, const double *p, "
                  "double *out);\n"
                  f"typedef struct {{ crw_sens_fn {roles}; int resets; int reads[{NS}]; }} "
                  "crw_sens_drive_t;\n"
                  "extern const crw_sens_drive_t crw_sens_drives[];")
    defs.append(f"const crw_sens_drive_t crw_sens_drives[CRW_N_MODES] = {{{table}}};")
    preamble = "\n".join([
        "/* Generated by `make derive` (python -m derive); do not edit.",
        " * The partial derivatives of the flow, the impact and the actuator's power in the",
        " * state and in the continuous parameters (derive/sensitivity.py). Arrays x[], p[]",
        " * as in crw_model.h; t the time [s]; d/dp columns in the order of",
        " * crw_sens_param_index:",
        *[f" *   [{i}] {s.name}" for i, s in enumerate(SENSITIVITY)],
        " */"])
    return codegen.c_files("crw_sensitivity", preamble, [f"#define CRW_NS {NS}"], protos, defs,
                           includes=("mode.h",))


def mode(drive):
    """The drive's entry of enum crw_mode (src/crw_sym/_c/mode.h), which indexes the table of
    drives: the mode of its name."""
    return f"CRW_MODE_{drive.name.upper()}"
