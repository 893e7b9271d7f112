"""Figures of Section 4 from sweep stores: Figs 6, 7, 9 (procedure A), 10, 11 (B), the
walking speed vs f_c, and the prototype's speed (P, the counterpart of Fig 13).

Every function takes an optional ``fig=`` (or ``ax=``) to draw into, writes ``path``
(and its PDF with ``pdf``) when given, and returns the figure."""
import math

import numpy as np

from ..core.descriptors import PSI_READING, PSI_WINDOW, psi_field
from .drawing import drawn, legend_below, new_figure

LABEL = {"f_c": r"$f_c$ [Hz]", "phi": r"$\phi$ [rad]", "A_m": r"$A_m$ [m]", "m_c": r"$m_c$ [kg]"}
PANELS = "abcdefghijklmnopqrstuvwxyz"


def _columns(store):
    """Recorded steps as arrays, and the runs as a list (store order)."""
    steps = store.steps()
    cols = {k: np.array([s[k] for s in steps], dtype=float) for k in steps[0]} if steps else {}
    return cols, store.runs()


def _panels(masses, title, fig=None, below=False):
    """One panel per m_c on a grid of two rows (one for two masses or fewer), sharing
    both axes; every panel keeps its tick labels. With ``below``, a lower panel under
    each, sharing its x axis: returns (fig, panels, lower panels or None)."""
    n = len(masses)
    rows = 2 if n > 2 else 1
    cols = (n + rows - 1) // rows
    fig = fig or new_figure(max(5.2 * cols, 8.0), (5.4 if below else 3.8) * rows + 0.5)
    if below:
        grid = fig.add_gridspec(2 * rows, cols, height_ratios=[3, 1.3] * rows)
        axes, lower = [], []
        for k in range(rows * cols):
            r, c = divmod(k, cols)
            ax = fig.add_subplot(grid[2 * r, c], sharex=axes[0] if axes else None,
                                 sharey=axes[0] if axes else None)
            axes.append(ax)
            lower.append(fig.add_subplot(grid[2 * r + 1, c], sharex=ax))
    else:
        axes = list(fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True).ravel())
        lower = None
    for ax in axes[n:] + (lower[n:] if lower else []):
        ax.set_visible(False)
    for ax in axes:
        ax.tick_params(labelbottom=True, labelleft=True)
    fig.suptitle(title)
    return fig, axes[:n], lower[:n] if lower else None


def _finish(fig, axes, runs, path, pdf):
    """The x range of every panel the procedure's whole grid (as the paper's axes), a
    lone panel without its letter, one legend below the panels, the files written;
    returns ``fig``."""
    if len(axes) == 1:
        axes[0].set_title(axes[0].get_title().removeprefix("(a) "))
    values = [r["value"] for r in runs]
    if values:
        lo, hi = min(values), max(values)
        axes[0].set_xlim(lo - 0.01 * (hi - lo), hi + 0.01 * (hi - lo))
    legend_below(fig, axes)
    return drawn(fig, path, pdf)


def _masses(runs):
    return sorted({r["m_c"] for r in runs})


def _decorate(ax, i, m_c, ylabel, varied, note=""):
    ax.set_title(f"({PANELS[i]}) $m_c$ = {m_c:g} kg{note}")
    ax.set_ylabel(ylabel)
    ax.set_xlabel(LABEL.get(varied, varied))
    ax.grid(alpha=0.3)


def _sensitive(ax, runs, m_c):
    """The runs whose outcome the integration error decides (sweep.confirm: it changes
    at a 100x tighter tolerance), as red ticks along the bottom of the panel."""
    x = [r["value"] for r in runs if r["m_c"] == m_c and r["sensitive"]]
    if x:
        ax.plot(x, np.full(len(x), 0.03), "|", transform=ax.get_xaxis_transform(), ms=14,
                mew=1.5, color="C3", label="outcome sensitive to the tolerance")


#: How each verdict of lyapunov.Exponent.kind is drawn.
GAIT_STYLE = {"quasi-periodic": {"color": "C0", "mfc": "none"}, "chaotic": {"color": "C3"},
              "converging": {"color": "C2", "mfc": "none"}}


def _note(ax, text):
    """A panel with nothing to draw says why, in its middle."""
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=8,
            color="0.3")


def _say_if_no_steps(ax, cols, m_c):
    """A mass whose every run failed before it recorded a step: its panel says so."""
    if not cols or not np.any(cols["m_c"] == m_c):
        _note(ax, "no recorded step: every run of this mass failed")


#: The Lyapunov panels are linear within this of 0 [1/step], logarithmic beyond.
LYAPUNOV_LINEAR = 0.01


def _lyapunov_panel(ax, below, runs, m_c, varied):
    """In ``below``, the panel under ``ax``: the largest Lyapunov exponent of the return
    map along each unlocked run, with its error (lyapunov.py), by its verdict; on a
    symmetric log scale, linear within LYAPUNOV_LINEAR of 0, so that one chaotic run
    does not flatten the rest; a note where no run of the mass is unlocked."""
    reach = []
    for kind, style in GAIT_STYLE.items():
        mine = [r for r in runs if r["m_c"] == m_c and r["gait"] == kind]
        reach += [abs(r["lyapunov"]) + r["lyapunov_error"] for r in mine]
        if mine:
            below.errorbar([r["value"] for r in mine], [r["lyapunov"] for r in mine],
                           yerr=[r["lyapunov_error"] for r in mine], fmt="o", ms=3, lw=0.6,
                           label=f"Lyapunov exponent: {kind}", **style)
    if reach:                      # symmetric, out to the decade above the farthest bar
        lim = 10.0 ** math.ceil(math.log10(max(LYAPUNOV_LINEAR, *reach)))
        below.set_yscale("symlog", linthresh=LYAPUNOV_LINEAR)
        below.set_ylim(-lim, lim)
    else:
        _note(below, "no unlocked run: every run locked or failed")
        below.set_yticks([0.0])
    below.axhline(0, color="k", lw=0.5)
    below.set_ylabel("Lyapunov exp.\n[1/step]", fontsize=8)
    below.set_xlabel(LABEL.get(varied, varied))
    below.grid(alpha=0.3)
    ax.set_xlabel("")
    ax.tick_params(labelbottom=False)


def frequency(store, path=None, *, title, pdf=False, fig=None, lyapunov=True):
    """Figs 6 and 10: f_w of every recorded step against the varied parameter,
    one panel per m_c, with f_w = f_c and f_w = f_c / 2 drawn where f_c varies, the
    runs of sensitive outcome marked; with ``lyapunov``, a panel under each with the
    Lyapunov exponents of the unlocked runs (quasi-periodic or chaotic)."""
    cols, runs = _columns(store)
    varied = store.identity["varied"]
    masses = _masses(runs)
    fig, axes, lower = _panels(masses, title, fig, below=lyapunov)
    f_c_fixed = store.identity["params"].get("f_c")
    for i, (ax, m_c) in enumerate(zip(axes, masses)):
        _say_if_no_steps(ax, cols, m_c)
        sel = cols["m_c"] == m_c if cols else np.zeros(0, bool)
        if cols:
            ax.plot(cols["value"][sel], cols["f_w"][sel], ".", ms=2.5, color="C0",
                    label="$f_w$ of every recorded step")
        x = np.array([r["value"] for r in runs if r["m_c"] == m_c])
        if varied == "f_c":
            ax.plot(x, x, "k--", lw=0.6, label="$f_w = f_c$")
            ax.plot(x, x / 2, "k:", lw=0.6, label="$f_w = f_c/2$")
        elif f_c_fixed is not None:
            ax.axhline(f_c_fixed, color="k", ls="--", lw=0.6, label="$f_w = f_c$")
            ax.axhline(f_c_fixed / 2, color="k", ls=":", lw=0.6, label="$f_w = f_c/2$")
        _sensitive(ax, runs, m_c)
        _decorate(ax, i, m_c, "$f_w$ [Hz]", varied)
        if lower:
            _lyapunov_panel(ax, lower[i], runs, m_c, varied)
    return _finish(fig, axes + (lower or []), runs, path, pdf)


#: The y label of Figs 7 and 11 under each reading of mid-stance (descriptors.MID_STANCE).
PSI_LABEL = {"vertical": r"$\psi$ [rad], $t_w$: $\theta_1 = 0$ (CoM highest)",
             "floor": r"$\psi$ [rad], $t_w$: $\theta_1 = \phi$ (farthest from floor)"}


def phase(store, path=None, *, title, pdf=False, fig=None, psi=PSI_READING):
    """Figs 7 and 11: psi of every minimum of L_c in every recorded step: the first
    minimum of a step as a circle, the second as a cross (Fig 7's two phases); the runs
    of sensitive outcome marked. ``psi`` is the reading of mid-stance t_w
    (descriptors.MID_STANCE): "vertical" (theta1 = 0, the default: it reproduces the
    paper's figures) or "floor" (theta1 = phi, the text's definition); the axis spans
    descriptors.PSI_WINDOW."""
    cols, runs = _columns(store)
    varied = store.identity["varied"]
    masses = _masses(runs)
    fig, axes, _ = _panels(masses, title, fig)
    for i, (ax, m_c) in enumerate(zip(axes, masses)):
        _say_if_no_steps(ax, cols, m_c)
        if cols:
            sel = cols["m_c"] == m_c
            ax.plot(cols["value"][sel], cols[psi_field(1, psi)][sel], "o", mfc="none", ms=3,
                    mew=0.6, color="C0", label=r"$\psi$ of $t_{c1}$")
            ax.plot(cols["value"][sel], cols[psi_field(2, psi)][sel], "x", ms=3, mew=0.6,
                    color="C3", label=r"$\psi$ of $t_{c2}$")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylim(PSI_WINDOW[0] - 0.15, PSI_WINDOW[1] + 0.15)
        ax.set_yticks(np.linspace(*PSI_WINDOW, 5), [r"$-\pi$", r"$-\pi/2$", "0", r"$\pi/2$",
                                                    r"$\pi$"])
        _sensitive(ax, runs, m_c)
        _decorate(ax, i, m_c, PSI_LABEL[psi], varied)
    return _finish(fig, axes, runs, path, pdf)


#: Fig 9's failures: the run's status (the word the command line prints), its marker (the
#: paper's), colour and legend.
FAILURES = (("fell_backward", "x", "C0", "fell backward"),
            ("lift_off", "^", "C3", r"lift off ($\lambda_2 \leq 0$)"))


def failures(store, path=None, *, title, pdf=False, fig=None):
    """Fig 9: the cause of every unsteady gait against the varied parameter, at the
    time it happened: x falling backward, filled triangle lift-off (lambda2 <= 0), as the
    paper's markers; each panel's title counts them."""
    _, runs = _columns(store)
    varied = store.identity["varied"]
    masses = _masses(runs)
    fig, axes, _ = _panels(masses, title, fig)
    for i, (ax, m_c) in enumerate(zip(axes, masses)):
        mine = [r for r in runs if r["m_c"] == m_c]
        counts = []
        for status, marker, color, label in FAILURES:
            x = [r["value"] for r in mine if r["status"] == status]
            y = [r["t_final"] for r in mine if r["status"] == status]
            ax.plot(x, y, marker, color=color, ms=4, label=label)
            counts.append(f"{len(x)} {status.replace('_', ' ')}")
        if not any(r["status"] in dict.fromkeys(f[0] for f in FAILURES) for r in mine):
            _note(ax, "no failure: every run walked")
        _decorate(ax, i, m_c, "time of failure [s]", varied, f": {', '.join(counts)}")
    return _finish(fig, axes, runs, path, pdf)


def speed(store, path=None, *, title, pdf=False, fig=None):
    """Walking speed (step length 2 L sin(alpha) over T) of every recorded step, and
    each run's, distance over time (descriptors.walking_speed), against the varied
    parameter; one panel per m_c."""
    cols, runs = _columns(store)
    varied = store.identity["varied"]
    masses = _masses(runs)
    fig, axes, _ = _panels(masses, title, fig)
    for i, (ax, m_c) in enumerate(zip(axes, masses)):
        _say_if_no_steps(ax, cols, m_c)
        xs = np.array([r["value"] for r in runs if r["m_c"] == m_c])
        if cols:
            sel = cols["m_c"] == m_c
            x, v = cols["value"][sel], cols["speed"][sel]
            ax.plot(x, v, ".", ms=2, color="C0", alpha=0.5, label="every step")
            run_speed = [np.nan if r["walking_speed"] is None else r["walking_speed"]
                         for r in runs if r["m_c"] == m_c]
            ax.plot(xs, run_speed, "-", color="C1", lw=1,
                    label="run: distance over time (gaps: failed runs)")
        _decorate(ax, i, m_c, "walking speed [m/s]", varied)
    return _finish(fig, axes, runs, path, pdf)


def bifurcation(branches, base, path=None, *, sweep=None, title, pdf=False, fig=None):
    """Continued branches against their parameter: theta1_d just after impact, the
    mean f_w and psi (the points' own, continuation.with_phases: the figure only draws);
    stable points solid, unstable dashed, bifurcations marked;
    over the brute-force f_w (Fig 6) and psi (Fig 7) of the sweep store ``sweep``
    for the same m_c."""
    fig = fig or new_figure(7, 10)
    axes = fig.subplots(3, 1, sharex=True)
    if sweep is not None:
        cols, _ = _columns(sweep)
        if cols:
            sel = cols["m_c"] == base.m_c
            for ax, name in ((axes[1], "f_w"), (axes[2], psi_field(1))):
                ax.plot(cols["value"][sel], cols[name][sel], "o", mfc="none", ms=3, mew=0.5,
                        color="0.6", label="brute-force sweep")
    marks = {"fold": "s", "period_doubling": "D", "neimark_sacker": "*"}
    for k, branch in enumerate(branches):
        color = f"C{k}"
        value = np.array([q.value for q in branch.points])
        stable = np.array([q.stable for q in branch.points])
        f_c = value if branch.parameter == "f_c" else np.full(value.size, base.f_c)
        rows = [np.array([q.z[1] for q in branch.points]), f_c * branch.n / branch.m,
                np.array([q.psi for q in branch.points])]       # continuation.with_phases
        for ax, y in zip(axes, rows):
            for mask, style, word in ((stable, "-", "stable"), (~stable, "--", "unstable")):
                ax.plot(value, np.where(mask, y, np.nan), style, color=color, lw=1.2,
                        label=f"{branch.n}:{branch.m} {word}")
            for q, yv in zip(branch.points, y):
                if q.kind in marks:
                    ax.plot(q.value, yv, marks[q.kind], color="C3", ms=6)
    for kind, marker in marks.items():
        axes[0].plot([], [], marker, color="C3", label=kind.replace("_", " "))
    for ax, label in zip(axes, (r"$\dot\theta_1^+$ [rad/s]", "$f_w$ [Hz]", PSI_LABEL[PSI_READING])):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.tick_params(labelbottom=True)
    axes[-1].set_xlabel(LABEL.get(branches[0].parameter, branches[0].parameter))
    fig.suptitle(title)
    legend_below(fig, axes, ncol=3)
    return drawn(fig, path, pdf)


def _axes(ax, width, height):
    """``ax``'s figure and ``ax``, or a new figure of ``width`` x ``height`` inches and its
    one axes."""
    if ax is not None:
        return ax.figure, ax
    fig = new_figure(width, height)
    return fig, fig.subplots()


def _categorical(ax, labels, x, y):
    """Draw labels[i, j] at (x[j], y[i]) as coloured cells with a legend of shares."""
    from matplotlib.colors import ListedColormap
    kinds = sorted(set(labels.ravel()), key=lambda k: (":" not in k, k))
    code = np.vectorize(kinds.index)(labels)
    palette = {"fell_backward": "0.25", "lift_off": "C3", "unlocked": "0.8", "too_slow": "C4"}
    walking = iter(["C0", "C2", "C1", "C9", "C6", "C8", "C5", "C7"])
    colors = [palette.get(k) or next(walking, "C7") for k in kinds]
    dx = np.diff(x).mean() if len(x) > 1 else 1.0
    dy = np.diff(y).mean() if len(y) > 1 else 1.0
    ax.imshow(code, origin="lower", aspect="auto", cmap=ListedColormap(colors),
              extent=[x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2],
              vmin=-0.5, vmax=len(kinds) - 0.5, interpolation="nearest")
    for k, c in zip(kinds, colors):
        share = np.mean(labels == k)
        ax.plot([], [], "s", color=c, ms=8, label=f"{k.replace('_', ' ')} ({100 * share:.0f}%)")


def basin_map(basin, path=None, *, title, pdf=False, ax=None):
    """A basin of attraction: every start of the grid (theta1_d(0), forcing phase)
    coloured by where its run ends."""
    fig, ax = _axes(ax, 7, 5.5)
    _categorical(ax, basin.labels, basin.phase, basin.theta1_d)
    legend_below(fig, [ax])
    ax.set_xlabel(r"forcing phase $2\pi f_c t_0$ at the first impact [rad]")
    ax.set_ylabel(r"$\dot\theta_1(0)$ [rad/s]")
    fig.suptitle(title)
    return drawn(fig, path, pdf)


def tongue_map(curves, labels, f_c, q, second, path=None, *, title, pdf=False, ax=None):
    """Fold curves (the edges of entrainment found by continuation) over the
    brute-force grid of entrainment labels in the (f_c, second) plane."""
    fig, ax = _axes(ax, 7.5, 6)
    _categorical(ax, labels.T, f_c, q)
    for k, c in enumerate(curves):
        ax.plot(c.f_c, c.q, "-", color="k", lw=1.5, label="folds (continuation)" if k == 0
                else None)
    ax.set_xlim(f_c[0], f_c[-1])
    ax.set_ylim(q[0], q[-1])
    legend_below(fig, [ax])
    ax.set_xlabel(LABEL["f_c"])
    ax.set_ylabel(LABEL.get(second, second))
    fig.suptitle(title)
    return drawn(fig, path, pdf)


def hysteresis_map(up, down, parameter, path=None, *, title, pdf=False, ax=None):
    """The two passes of a quasi-static sweep: mean f_w per value (up: triangles up,
    down: triangles down), failures marked on the axis."""
    fig, ax = _axes(ax, 7, 5)
    for p, marker, color, word in ((up, "^", "C0", "up"), (down, "v", "C3", "down")):
        ax.plot(p.values, p.f_w, marker, color=color, ms=5, mfc="none", label=f"{word} pass")
        fell = np.isnan(p.f_w)
        ax.plot(p.values[fell], np.zeros(fell.sum()), marker, color=color, ms=4,
                label=f"{word}: failed, restarted from Eq 27")
    ax.set_xlabel(LABEL.get(parameter, parameter))
    ax.set_ylabel("mean $f_w$ [Hz]")
    ax.grid(alpha=0.3)
    legend_below(fig, [ax], ncol=2)
    fig.suptitle(title)
    return drawn(fig, path, pdf)
