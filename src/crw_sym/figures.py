"""Model figures: Fig 2 (R of Eq 22) and the time series of Section 3, Figs 3, 4, 5 and 8."""

import matplotlib.pyplot as plt
import numpy as np

from . import kernel
from .params import Params
from .simulate import simulate

SAMPLE_DT = 1e-3


def R(alpha, beta):
    """Eq (22), theta1_d+ / theta1_d-, as the compiled impact map (Eq 16) applies it:
    a unit pre-impact theta1_d with L_c = L_c_d = 0, m_w = 1 and m_c = beta."""
    p = Params(m1=0.25, m3=0.5, m_c=float(beta)).kernel_array(alpha=alpha)    # m_w = 1
    return kernel.impact(p, np.array([0.07 + alpha, 0.0, 1.0, 0.0]))[2]


def fig2(path, n=181):
    """Fig 2: R(alpha, beta) over 0 <= alpha <= pi/4 and 1e-3 <= beta <= 1e3 (log beta)."""
    alpha = np.linspace(0.0, np.pi / 4, n)
    log_beta = np.linspace(-3, 3, n)
    grid = np.array([[R(a, 10.0 ** b) for a in alpha] for b in log_beta])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.3))
    cs = a1.contourf(alpha, log_beta, grid, levels=np.linspace(0, 1, 21), cmap="viridis")
    a1.contour(alpha, log_beta, grid, levels=np.linspace(0.1, 0.9, 9), colors="k",
               linewidths=0.4)
    a1.axvline(np.pi / 8, color="w", ls="--", lw=0.8)
    a1.set_xlabel(r"$\alpha$ [rad]")
    a1.set_ylabel(r"$\log_{10}\beta$")
    fig.colorbar(cs, ax=a1, label=r"$R(\alpha, \beta)$")
    for b in (-3, -1, 0, 1, 3):
        a2.plot(alpha, [R(a, 10.0 ** b) for a in alpha], label=rf"$\beta = 10^{{{b}}}$")
    a2.plot(alpha, np.cos(2 * alpha), "k:", lw=0.8, label=r"$\cos 2\alpha$ (rimless wheel)")
    a2.set_xlabel(r"$\alpha$ [rad]")
    a2.set_ylabel(r"$R$")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    fig.suptitle("Eq (22): the ratio of angular velocities at impact (white: alpha = pi/8)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return grid


def _run(params, t_end):
    t = np.arange(0.0, t_end + SAMPLE_DT / 2, SAMPLE_DT)
    return simulate(params, t_end, t_samples=t)


def time_series(f_c, path, t_end=10.0):
    """Figs 3 and 4: theta1, L_c with its tracking error, L_c-dot, u and lambda2 at f_c."""
    run = _run(Params(f_c=f_c), t_end)
    t = run.sample("t")
    rows = [("theta1", r"$\theta_1$ [rad]"), ("L_c", r"$L_c$ [m]"), ("e", r"$L_d - L_c$ [m]"),
            ("L_c_d", r"$\dot L_c$ [m/s]"), ("u", r"$u$ [N]"), ("lambda2", r"$\lambda_2$ [N]")]
    fig, axes = plt.subplots(len(rows), 1, figsize=(7, 11), sharex=True)
    for ax, (name, label) in zip(axes, rows):
        ax.plot(t, run.sample(name), lw=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"f_c = {f_c} Hz (Table 1, Eq 27 start): {run.status}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return run


def fig5(path, t_end=20.0):
    """Fig 5: theta1 for f_c = 1.85, 1.90, 1.95 Hz."""
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    runs = []
    for ax, f_c in zip(axes, (1.85, 1.90, 1.95)):
        run = _run(Params(f_c=f_c), t_end)
        ax.plot(run.sample("t"), run.sample("theta1"), lw=0.8)
        ax.set_ylabel(r"$\theta_1$ [rad]")
        ax.set_title(f"f_c = {f_c} Hz: {run.status}"
                     + (f" at t = {run.t_final:.2f} s" if run.status != "walking" else ""))
        ax.grid(alpha=0.3)
        runs.append(run)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return runs


def fig8(path, m_c=0.1, t_transient=100.0):
    """Fig 8: one steady step (phi = 0.07, f_c = 3.5 Hz, m_c = 0.1 kg) of theta1 and L_c,
    with t_w and the minima t_c of L_c marked."""
    p = Params(m_c=m_c, f_c=3.5)
    run = simulate(p, t_transient + 2.0)
    if run.status != "walking" or len(run.steps) < 2:
        raise RuntimeError(f"Fig 8: the run did not walk ({run.status} at {run.t_final:.2f} s)")
    step = run.steps[-1]
    t = np.linspace(step["t_start"], step["t_impact"], 402)[1:-1]   # inside the stance
    dense = simulate(p, step["t_impact"], t_samples=t)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    t0 = step["t_start"]
    a1.plot(t - t0, dense.sample("theta1"))
    a1.set_ylabel(r"$\theta_1$ [rad]")
    a2.plot(t - t0, dense.sample("L_c"))
    a2.set_ylabel(r"$L_c$ [m]")
    for ax in (a1, a2):
        ax.axvline(step["t_w"] - t0, color="k", ls="--", lw=0.8, label="$t_w$")
        for i, tc in enumerate(step["t_c"][:step["n_tc"]]):
            ax.axvline(tc - t0, color="r", ls=":", lw=0.8, label=f"$t_{{c{i + 1}}}$")
        ax.grid(alpha=0.3)
    a1.legend(loc="best")
    a2.set_xlabel("time within the step [s]")
    fig.suptitle(f"one step at t = {t0:.2f} s, T = {step['t_impact'] - t0:.4f} s "
                 f"(f_c = 3.5 Hz, m_c = {m_c} kg, phi = 0.07)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return step


def draw_all(out):
    """Figs 2, 3, 4, 5 and 8 into the folder ``out``; returns the file names."""
    fig2(out / "fig2_R.png")
    time_series(1.0, out / "fig3.png")
    time_series(3.0, out / "fig4.png")
    fig5(out / "fig5.png")
    fig8(out / "fig8.png")
    return ["fig2_R.png", "fig3.png", "fig4.png", "fig5.png", "fig8.png"]


#: Every figure drawn from the stores: (procedure, drawing function of gait_figures,
#: file stem, title).
STORE_FIGURES = (
    ("A", "frequency", "fig6_fw_vs_fc", "Fig 6: $f_w$ against $f_c$ (procedure A)"),
    ("A", "phase", "fig7_psi_vs_fc", r"Fig 7: $\psi$ against $f_c$ (procedure A)"),
    ("A", "failures", "fig9_failures_vs_fc", "Fig 9: cause of unsteady gait (procedure A)"),
    ("A", "speed", "speed_vs_fc", "walking speed against $f_c$ (procedure A)"),
    ("B", "frequency", "fig10_fw_vs_phi", r"Fig 10: $f_w$ against $\phi$ (procedure B)"),
    ("B", "phase", "fig11_psi_vs_phi", r"Fig 11: $\psi$ against $\phi$ (procedure B)"),
    ("B", "failures", "failures_vs_phi", r"cause of unsteady gait against $\phi$ (procedure B)"),
    ("P", "speed", "fig13_prototype_speed",
     "prototype (Table 2, 3.9 deg): simulated walking speed, cf. Fig 13"),
)


def draw_store_figures(out, pdf=False, procedures=None):
    """Every figure of STORE_FIGURES whose store ``out/NAME.sqlite`` exists (of
    ``procedures`` only, if given) into ``out``; returns the file names."""
    from . import gait_figures
    from .store import Store
    written = []
    for name, kind, file, title in STORE_FIGURES:
        path = out / f"{name}.sqlite"
        if (procedures and name not in procedures) or not path.is_file():
            continue
        with Store(path) as store:
            getattr(gait_figures, kind)(store, out / f"{file}.png", title=title, pdf=pdf)
        written.append(f"{file}.png")
    return written


def draw_everything(out, pdf=False, procedures=None):
    """The store figures (draw_store_figures), then Figs 2, 3, 4, 5 and 8 (draw_all) into
    the folder ``out``; returns the file names. Raises FileNotFoundError if there is no
    folder ``out``."""
    if not out.is_dir():
        raise FileNotFoundError(f"out = {str(out)!r}: no such folder (run `crw sweep` first)")
    return draw_store_figures(out, pdf, procedures) + draw_all(out)


# File names of the other commands' outputs: each writes STEM.sqlite (results.save) and
# STEM.png.

def branch_stem(parameter, params, n, m, start=None):
    """An n:m branch in ``parameter`` continued from ``params``; with ``start``, the one
    branch started at that value (the figure holds them all)."""
    stem = f"branch_{parameter}_{n}to{m}_mc{params.m_c:g}"
    return stem if start is None else f"{stem}_from{start:.6g}"


def tongue_stem(gait, second):
    """The n:m tongue of ``gait`` in (f_c, ``second``)."""
    return f"tongue_{gait.n}to{gait.m}_{second}_mc{gait.params.m_c:g}"


def hysteresis_stem(params, parameter):
    """A quasi-static sweep in ``parameter``."""
    return f"hysteresis_{parameter}_mc{params.m_c:g}"


def basin_stem(params):
    """A basin of attraction."""
    return f"basin_fc{params.f_c:g}_mc{params.m_c:g}_phi{params.phi:g}"


def branch_figure(branches, gait, parameter, out, pdf=False):
    """The branches continued from ``gait`` over procedure A's f_w and psi (out/A.sqlite,
    where ``parameter`` is f_c and the store exists); returns the file written."""
    from .gait_figures import bifurcation
    from .store import Store
    path = out / f"{branch_stem(parameter, gait.params, gait.n, gait.m)}.png"
    sweep_path = out / "A.sqlite"
    sweep = Store(sweep_path) if parameter == "f_c" and sweep_path.is_file() else None
    try:
        bifurcation(branches, gait.params, path, sweep=sweep, pdf=pdf,
                    title=f"{gait.n}:{gait.m} gait continued in {parameter} "
                          f"($m_c$ = {gait.params.m_c:g} kg, $\\phi$ = {gait.params.phi:g})")
    finally:
        if sweep:
            sweep.close()
    return path


def tongue_figure(result, out, pdf=False):
    """A tongues.Tongue: its fold curves over its grid; returns the file written."""
    from .gait_figures import tongue_map
    g = result.gait
    path = out / f"{tongue_stem(g, result.second)}.png"
    tongue_map(result.curves, result.labels, result.f_c, result.q, result.second, path,
               pdf=pdf, title=f"{g.n}:{g.m} entrainment, $m_c$ = {g.params.m_c:g} kg")
    return path


def hysteresis_figure(up, down, params, parameter, out, pdf=False):
    """The two passes of a quasi-static sweep; returns the file written."""
    from .gait_figures import hysteresis_map
    path = out / f"{hysteresis_stem(params, parameter)}.png"
    hysteresis_map(up, down, parameter, path, pdf=pdf,
                   title=f"quasi-static sweep in {parameter}, $m_c$ = {params.m_c:g} kg")
    return path


def basin_figure(b, out, pdf=False):
    """A basins.Basin; returns the file written."""
    from .gait_figures import basin_map
    p = b.params
    path = out / f"{basin_stem(p)}.png"
    basin_map(b, path, pdf=pdf, title=f"basin at $f_c$ = {p.f_c:g} Hz, $m_c$ = {p.m_c:g} kg, "
                                      f"$\\phi$ = {p.phi:g}")
    return path
