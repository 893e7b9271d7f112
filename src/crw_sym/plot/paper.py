"""The catalogue of figures and the model figures: Fig 1 (the schematic, schematic.py),
Fig 2 (R of Eq 22) and the time series of Section 3, Figs 3, 4, 5 and 8, drawn from
what model_series computed once. Every figure is drawn only when its inputs changed
(redraw.py)."""
import dataclasses

import numpy as np

from ..core.descriptors import PSI_READING
from ..core.params import PROTOTYPE, Params
from ..sweep import model_series
from . import redraw
from .drawing import drawn, legend_below, new_figure

PANELS = "abcdefghijklmnopqrstuvwxyz"


def _letter(ax, i):
    """The paper's panel letter, "(a)", at the panel's upper left, outside the data."""
    ax.set_title(f"({PANELS[i]})", loc="left", fontsize=10, fontweight="bold")


def setting(params, *, shown=("f_c", "m_c")):
    """The parameters of a model figure in words: the ``shown`` ones with their units,
    then "Table 1" and whatever else differs from it ("Table 1, A_m = 0.04")."""
    table_1 = model_series.TABLE_1
    named = {"f_c": ("$f_c$", "Hz"), "m_c": ("$m_c$", "kg"), "phi": (r"$\phi$", "rad")}
    words = [f"{named[n][0]} = {getattr(params, n):g} {named[n][1]}" for n in shown]
    other = [f"{f.name} = {getattr(params, f.name):g}" if isinstance(getattr(params, f.name),
             float) else f"{f.name} = {getattr(params, f.name)}"
             for f in dataclasses.fields(params)
             if f.name not in shown and getattr(params, f.name) != getattr(table_1, f.name)]
    return ", ".join(words + ["Table 1" + (" with " + ", ".join(other) if other else "")])


def fig2(table, path=None, *, pdf=False, fig=None):
    """Fig 2: R(alpha, beta) of Eq (22) over 0 <= alpha <= pi/4 and 1e-3 <= beta <= 1e3
    (log beta), from model_series.r_grid's ``table``: (a) the map, (b) cuts at five beta."""
    n = int(round(np.sqrt(table["R"].size)))
    alpha = table["alpha"].reshape(n, n)[0]
    log_beta = table["log_beta"].reshape(n, n)[:, 0]
    grid = table["R"].reshape(n, n)
    fig = fig or new_figure(11, 4.6)
    a1, a2 = fig.subplots(1, 2)
    cs = a1.contourf(alpha, log_beta, grid, levels=np.linspace(0, 1, 21), cmap="viridis")
    a1.contour(alpha, log_beta, grid, levels=np.linspace(0.1, 0.9, 9), colors="k",
               linewidths=0.4)
    a1.axvline(np.pi / 8, color="w", ls="--", lw=0.8)
    a1.set_xlabel(r"$\alpha$ [rad]")
    a1.set_ylabel(r"$\log_{10}\beta$")
    fig.colorbar(cs, ax=a1, label=r"$R(\alpha, \beta)$")
    for b in (-3, -1, 0, 1, 3):
        a2.plot(alpha, grid[np.argmin(abs(log_beta - b))], label=rf"$\beta = 10^{{{b}}}$")
    a2.plot(alpha, np.cos(2 * alpha), "k:", lw=0.8, label=r"$\cos 2\alpha$ (rimless wheel)")
    a2.set_xlabel(r"$\alpha$ [rad]")
    a2.set_ylabel(r"$R$")
    a2.grid(alpha=0.3)
    for i, ax in enumerate((a1, a2)):
        _letter(ax, i)
    legend_below(fig, [a2], ncol=6)
    fig.suptitle(r"Fig 2: Eq (22), the ratio of angular velocities at impact "
                 r"(white: $\alpha = \pi/8$)")
    return drawn(fig, path, pdf)


#: Figs 3 and 4's panels (a)-(f): model_series.SERIES with their axis labels.
ROWS = {"theta1": r"$\theta_1$ [rad]", "L_c": r"$L_c$ [m]", "e": r"$L_d - L_c$ [m]",
        "L_c_d": r"$\dot L_c$ [m/s]", "u": r"$u$ [N]", "lambda2": r"$\lambda_2$ [N]"}


def time_series(table, params, path=None, *, number, pdf=False, fig=None):
    """Figs 3 and 4 (``number``): (a) theta1, (b) L_c, (c) the tracking error, (d) L_c-dot,
    (e) u, (f) lambda2 against t at ``params``, from model_series.series's ``table``."""
    fig = fig or new_figure(7, 11)
    axes = fig.subplots(len(ROWS), 1, sharex=True)
    for i, (ax, (name, label)) in enumerate(zip(axes, ROWS.items())):
        ax.plot(table["t"], table[name], lw=0.8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        _letter(ax, i)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"Fig {number}: from Eq (27)'s start, {setting(params)}")
    return drawn(fig, path, pdf)


def fig5(table, runs, params=model_series.TABLE_1, path=None, *, pdf=False, fig=None):
    """Fig 5: theta1 against t at the three f_c of model_series.F_C_FIG5 (``params``
    otherwise), panels (a)-(c), each titled with how its run ended."""
    fig = fig or new_figure(7, 7.5)
    axes = fig.subplots(len(runs["f_c"]), 1, sharex=True, sharey=True)
    for i, (ax, f_c, status, t_final) in enumerate(zip(axes, runs["f_c"], runs["status"],
                                                       runs["t_final"])):
        sel = table["f_c"] == f_c
        ax.plot(table["t"][sel], table["theta1"][sel], lw=0.8)
        ax.set_ylabel(r"$\theta_1$ [rad]")
        end = "" if status == "walking" else f" at t = {t_final:.2f} s"
        ax.set_title(f"$f_c$ = {f_c:.2f} Hz: {status.replace('_', ' ')}{end}")
        ax.grid(alpha=0.3)
        _letter(ax, i)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"Fig 5: three consecutive values of $f_c$; {setting(params, shown=('m_c',))}")
    return drawn(fig, path, pdf)


#: Fig 8's mid-stance, in the reading of Fig 7 (descriptors.PSI_READING).
T_W_LABEL = {"vertical": r"$t_w$ ($\theta_1 = 0$)",
             "floor": r"$t_w$ ($\theta_1 = \phi$)"}[PSI_READING]

#: Fig 8's markers of the two minima of L_c: as Fig 7's circle and cross.
TC_STYLE = {"t_c1": ("o", ":", "C0"), "t_c2": ("x", "-.", "C3")}


def fig8(table, marks, params=None, path=None, *, pdf=False, fig=None):
    """Fig 8: one steady step of theta1 and L_c (model_series.fig8_step), with t_w and the
    minima of L_c marked: t_c1 by a circle, t_c2 by a cross (Fig 7's two phases)."""
    when = dict(zip(marks["name"], marks["time"]))
    fig = fig or new_figure(7, 5.8)
    a1, a2 = fig.subplots(2, 1, sharex=True)
    a1.plot(table["t"], table["theta1"], color="k", lw=1)
    a1.set_ylabel(r"$\theta_1$ [rad]")
    a2.plot(table["t"], table["L_c"], color="k", lw=1)
    a2.set_ylabel(r"$L_c$ [m]")
    for i, ax in enumerate((a1, a2)):
        ax.axvline(when["t_w"], color="0.4", ls="--", lw=0.8, label=T_W_LABEL)
        for name, (_, style, color) in TC_STYLE.items():
            if name in when:
                ax.axvline(when[name], color=color, ls=style, lw=0.8)
        ax.grid(alpha=0.3)
        _letter(ax, i)
    for name, (marker, _, color) in TC_STYLE.items():
        if name in when:
            a2.plot(when[name], np.interp(when[name], table["t"], table["L_c"]), marker,
                    color=color, ms=8, mfc="none", mew=1.5,
                    label=f"$t_{{c{name[-1]}}}$ (minimum of $L_c$)")
    a2.set_xlabel("time within the step [s]")
    p = params or Params(m_c=model_series.FIG8["m_c"], f_c=model_series.FIG8["f_c"])
    fig.suptitle(f"Fig 8: one steady step, T = {when['T']:.4f} s\n"
                 f"{setting(p, shown=('f_c', 'm_c', 'phi'))}")
    legend_below(fig, [a1, a2], ncol=3)
    return drawn(fig, path, pdf)


def note_figure(text, path=None, *, pdf=False):
    """A figure that could not be drawn at the parameters asked for, saying why."""
    fig = new_figure(7, 2)
    ax = fig.add_subplot()
    ax.text(0.5, 0.5, text, ha="center", va="center", wrap=True)
    ax.set_axis_off()
    return drawn(fig, path, pdf)


def draw_model_figures(out, pdf=False, base=model_series.TABLE_1):
    """Figs 1, 2, 3, 4, 5 and 8 into the folder ``out`` at the parameters ``base`` (but
    for each figure's f_c and m_c), each only if its inputs changed (the tables of
    model_series.load_or_compute, known by the digest saved with them: they are read only
    when a figure is drawn); returns the file names drawn now."""
    from . import schematic
    loaded = {}
    digest = model_series.saved_digest(out, base)
    if digest is None:                  # computed now (or read and checked), then known
        loaded.update(model_series.load_or_compute(out, base)[0])
        digest = model_series.saved_digest(out, base)

    def tables():
        if not loaded:
            loaded.update(model_series.load_or_compute(out, base)[0])
        return loaded
    fig8_params = dataclasses.replace(base, m_c=model_series.FIG8["m_c"],
                                      f_c=model_series.FIG8["f_c"])
    jobs = {                            # file: (drawing, whether it reads the tables)
        "fig1_model.png": (lambda p: schematic.fig1(p, pdf=pdf), False),
        "fig2_R.png": (lambda p: fig2(tables()["fig2"], p, pdf=pdf), True),
        **{f"{name}.png": (lambda p, name=name, f_c=f_c: time_series(
            tables()[name], dataclasses.replace(base, f_c=f_c), p, number=int(name[-1]),
            pdf=pdf), True) for name, f_c in model_series.F_C_SERIES.items()},
        "fig5.png": (lambda p: fig5(tables()["fig5"], tables()["fig5_runs"], base, p, pdf=pdf),
                     True),
        "fig8.png": (lambda p: _fig8_or_note(tables(), fig8_params, p, pdf), True),
    }
    drawn = []
    for file, (draw, reads) in jobs.items():
        key = redraw.digest(file, pdf, base.record(), digest if reads else [])
        if not redraw.fresh(out / file, key, pdf):
            draw(out / file)
            redraw.mark(out / file, key)
            drawn.append(file)
    return drawn


def _fig8_or_note(tables, params, path, pdf):
    """Fig 8, or where its run does not walk at these parameters the note saying why."""
    if "fig8" in tables:
        return fig8(tables["fig8"], tables["fig8_marks"], params, path, pdf=pdf)
    return note_figure(str(tables["fig8_failed"]["message"][0]), path, pdf=pdf)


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
     f"prototype (Table 2, $\\phi$ = {PROTOTYPE.phi:.4f} rad): simulated walking speed, "
     "cf. Fig 13"),
)


def draw_store_figures(out, pdf=False, procedures=None, psi=PSI_READING):
    """Every figure of STORE_FIGURES whose store ``out/NAME.sqlite`` exists (of
    ``procedures`` only, if given) into ``out``, each only if its store's content, its
    title or the drawing code changed; Figs 7 and 11 with psi of the reading ``psi``
    of mid-stance (descriptors.MID_STANCE); returns the file names drawn now."""
    from ..io.store import Store
    from . import gaits
    written = []
    for name, kind, file, title in STORE_FIGURES:
        path = out / f"{name}.sqlite"
        if (procedures and name not in procedures) or not path.is_file():
            continue
        with Store(path) as store:
            options = {"psi": psi} if kind == "phase" else {}
            key = redraw.digest(file, kind, title, pdf, store.content_digest(), options)
            target = out / f"{file}.png"
            if not redraw.fresh(target, key, pdf):
                getattr(gaits, kind)(store, target, title=title, pdf=pdf, **options)
                redraw.mark(target, key)
                written.append(target.name)
    return written


def model_base(out):
    """The parameters of the model figures: procedure A's (Table 1 at phi = 0.07 rad with
    the sweep's --set), from the identity of ``out``/A.sqlite; None without that store."""
    from ..io.store import Store
    path = out / "A.sqlite"
    if not path.is_file():
        return None
    with Store(path) as store:
        return Params(**store.identity["params"])


def draw_everything(out, pdf=False, procedures=None, psi=PSI_READING):
    """The store figures (draw_store_figures) of ``procedures`` (default all), then, with
    procedure A among them and its store in ``out``, Figs 1, 2, 3, 4, 5 and 8 at its
    parameters (draw_model_figures, model_base) into the folder ``out``: a sweep of B
    alone draws B's figures alone. Returns the file names drawn now. Raises
    FileNotFoundError if there is no folder ``out``."""
    if not out.is_dir():
        raise FileNotFoundError(f"out = {str(out)!r}: no such folder (run `crw sweep` first)")
    drawn = draw_store_figures(out, pdf, procedures, psi)
    base = model_base(out) if procedures is None or "A" in procedures else None
    return drawn + ([] if base is None else draw_model_figures(out, pdf, base))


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


def branch_figure(branches, gait, parameter, out, pdf=False, *, sweep_folder=None):
    """The branches continued from ``gait``, drawn into the folder ``out``, over procedure
    A's f_w and psi (A.sqlite in ``sweep_folder``, by default ``out``, or, for
    out/branches, its parent; where ``parameter`` is f_c and the store exists); returns
    the file written."""
    from ..io.store import Store
    from .gaits import bifurcation
    path = out / f"{branch_stem(parameter, gait.params, gait.n, gait.m)}.png"
    near = out if sweep_folder is None else sweep_folder
    sweep_path = next((f / "A.sqlite" for f in (near, near.parent)
                       if (f / "A.sqlite").is_file()), near / "A.sqlite")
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
    from .gaits import tongue_map
    g = result.gait
    path = out / f"{tongue_stem(g, result.second)}.png"
    tongue_map(result.curves, result.labels, result.f_c, result.q, result.second, path,
               pdf=pdf, title=f"{g.n}:{g.m} entrainment, $m_c$ = {g.params.m_c:g} kg")
    return path


def hysteresis_figure(up, down, params, parameter, out, pdf=False):
    """The two passes of a quasi-static sweep; returns the file written."""
    from .gaits import hysteresis_map
    path = out / f"{hysteresis_stem(params, parameter)}.png"
    hysteresis_map(up, down, parameter, path, pdf=pdf,
                   title=f"quasi-static sweep in {parameter}, $m_c$ = {params.m_c:g} kg")
    return path


def basin_figure(b, out, pdf=False):
    """A basins.Basin; returns the file written."""
    from .gaits import basin_map
    p = b.params
    path = out / f"{basin_stem(p)}.png"
    basin_map(b, path, pdf=pdf, title=f"basin at $f_c$ = {p.f_c:g} Hz, $m_c$ = {p.m_c:g} kg, "
                                      f"$\\phi$ = {p.phi:g}")
    return path
