"""What the commands print: plain text from the results of the workflows."""
from ..core.descriptors import MID_STANCE_MEANING, PSI_READING, classify, describe, psi_field
from ..gait.hysteresis import differences


def run_report(run, last):
    """One run (simulate.Run): its status, entrainment, and its ``last`` steps as a table."""
    d = describe(run)
    psi = [psi_field(i) for i in (1, 2)]
    lines = [(f"{run.params}\nstatus: {run.status} at t = {run.t_final:.6f} s after "
              f"{len(run.steps)} steps; entrainment of the last 20: "
              f"{classify(d['t_impact'][-20:], run.params.f_c).kind}"),
             (f"psi [rad] in [-pi, pi), t_w under the {PSI_READING} reading "
              f"({MID_STANCE_MEANING[PSI_READING]})"),
             (f"{'t_impact':>12} {'T':>9} {'f_w':>7} {psi[0]:>14} {psi[1]:>14} {'speed':>7} "
              f"{'lambda2_min':>11}")]
    for k in range(max(0, len(run.steps) - last), len(run.steps)):
        lines.append(f"{d['t_impact'][k]:12.6f} {d['T'][k]:9.6f} {d['f_w'][k]:7.4f} "
                     f"{d[psi[0]][k]:14.4f} {d[psi[1]][k]:14.4f} {d['speed'][k]:7.4f} "
                     f"{d['lambda2_min'][k]:11.4f}")
    return "\n".join(lines)


def multipliers(mu):
    """Floquet multipliers with their moduli."""
    return ", ".join(f"{c.real:+.6f}{c.imag:+.6f}j (|mu| {abs(c):.6f})" for c in mu)


def gait_report(g):
    """An orbits.Gait: Newton's history, z, period, f_w, speed, psi, multipliers, stability."""
    return "\n".join([
        f"{g.params}\n{g.n}:{g.m} gait, Newton |F| {', '.join(f'{r:.1e}' for r in g.residuals)}",
        f"z = (L_c, theta1_d, L_c_d, t) = ({', '.join(f'{v:.12g}' for v in g.z)})",
        (f"period {g.period:.9f} s, f_w {g.f_w:.6f} Hz, speed {g.speed:.6f} m/s, "
         f"psi_{PSI_READING} {', '.join(f'{v:.6f}' for v in g.psi())} rad"),
        f"Floquet multipliers: {multipliers(g.multipliers)}",
        "stable" if g.stable else "unstable"])


def branch_report(item, path):
    """A continuation.Continued saved at ``path``: its points and bifurcations."""
    b = item.branch
    lines = [(f"{item.start.n}:{item.start.m}: {len(b.points)} points, "
              f"{sum(q.stable for q in b.points)} stable; written to {path}")]
    lines += [f"  {q.kind} at {b.parameter} = {q.value:.9f}: {multipliers(q.multipliers)}"
              for q in b.bifurcations()]
    lines += [f"  no branch switch: {reason}" for reason in item.no_switch]
    return "\n".join(lines)


def tongue_report(t):
    """A tongues.Tongue: the extent of each fold curve."""
    return "\n".join(f"fold curve {k}: {len(c.f_c)} points, {t.second} in [{min(c.q):.5g}, "
                     f"{max(c.q):.5g}], f_c in [{min(c.f_c):.5g}, {max(c.f_c):.5g}]"
                     for k, c in enumerate(t.curves))


def hysteresis_report(up, down, parameter):
    """Both passes value by value, marking where they differ."""
    return "\n".join(f"{parameter} = {v:g}: up {a}, down {b}" + ("   <- differs" if a != b else "")
                     for v, a, b in differences(up, down))


def basin_report(b):
    """A basins.Basin: the share of the grid ending in each label."""
    return ", ".join(f"{k}: {100 * v:.1f}%" for k, v in b.fractions().items())
