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
