"""The figures of the design questions, drawn from their saved tables alone
(answers.load_answers): no computation, so `crw report` draws them in a moment.

- ``force_limits``: questions 1 and 4, the fastest gait's speed and its f_c, A_m against
  the peak force limit u_max, each point marked by what binds there;
- ``front``: question 2, the least cost of transport against speed (the front), with the
  least cost at the natural speed;
- ``boundaries``: question 1's plane (f_c, A_m): the fold curve, the contours of peak
  |u| at each force limit and of lambda2_min = 0, the feasible region of one limit shaded,
  and the nominal and robust optima (design.boundaries' record, ``found["boundaries"]``);
- ``drives``: question 3, speed and total cost of transport of the best spring-damper, the
  best tracking drive and the plain rimless wheel.
"""
from pathlib import Path

from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .drawing import legend_below, new_figure, save

#: What binds at an optimum (the table's "binds" cell, its first match), as a marker and a
#: colour: the force limit, lambda2 >= 0 (where the fold meets lift-off), the gait's fold
#: alone, anything else.
BINDS = (("the force limit", "the force limit binds", "o", "tab:blue"),
         ("lambda2", "lambda2 >= 0 binds (lift-off)", "v", "tab:red"),
         ("the gait's fold", "the gait's fold alone", "s", "tab:purple"),
         ("", "other", "D", "0.4"))
#: The line of each design of questions 1 and 4: nominal, and kept from the boundaries.
DESIGNS = (("nominal", "-", "nominal optimum"), ("robust", "--", "robust optimum"))


def _kind(binds: str) -> tuple[str, str, str]:
    for key, label, marker, colour in BINDS:
        if key in binds:
            return label, marker, colour
    return BINDS[-1][1:]


def force_limits(found: dict, path, pdf=False):
    """Questions 1 (Table 1's walker over f_c, A_m) and 4 (the prototype): the fastest
    gait against the force limit."""
    tables = found["tables"]
    fig = new_figure(9.0, 6.0)
    axes = fig.subplots(2, 2, sharex="col")
    for col, (number, title) in enumerate(((1, "Table 1's walker, phi = 0.07"),
                                           (4, "the prototype, phi = 3.9 deg"))):
        rows = [r for r in tables.get(number, []) if r.get("speed [m/s]") is not None
                and r.get("varied", "f_c, A_m") == "f_c, A_m"]
        axes[0, col].set_title(f"question {number}: {title}", fontsize=10)
        for r in rows:
            label, marker, colour = _kind(r["binds"])
            axes[0, col].plot(r["u_max [N]"], r["speed [m/s]"], marker, color=colour,
                              label=label)
            axes[1, col].plot(r["u_max [N]"], r["f_c"], marker, color=colour)
            axes[1, col].plot(r["u_max [N]"], 100 * r["A_m"], marker, mfc="none",
                              color=colour)
        for design, style, label in DESIGNS:
            these = [r for r in rows if r.get("design", "nominal") == design]
            axes[0, col].plot([r["u_max [N]"] for r in these],
                              [r["speed [m/s]"] for r in these], style, color="0.6",
                              zorder=0, label=label)
        axes[1, col].set_xlabel("peak force limit u_max [N]")
        axes[0, col].set_ylabel("fastest speed [m/s]")
        axes[1, col].set_ylabel("f_c [Hz] (filled), A_m [cm] (open)")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    legend_below(fig, axes.ravel(), ncol=3)
    save(fig, path, pdf)
    return fig


def front(found: dict, path, pdf=False):
    """Question 2: the least cost of transport at each least speed."""
    tables = found["tables"]
    fig = new_figure(6.5, 4.5)
    ax = fig.subplots()
    rows = [r for r in tables.get(2, []) if r.get("speed [m/s]") is not None]
    line = [r for r in rows if r.get("point") == "front"]
    ax.plot([r["speed [m/s]"] for r in line], [r["cost of transport"] for r in line], "o-",
            label="least cost of transport (positive work)")
    ax.plot([r["speed [m/s]"] for r in line], [r["total cost of transport"] for r in line],
            "s--", label="with gravity's share (total)")
    for r in rows:
        if r.get("point") != "front":
            ax.plot(r["speed [m/s]"], r["cost of transport"], "*", ms=14, color="gold",
                    markeredgecolor="k", label="least cost at the natural speed")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("cost [-]")
    ax.set_title("question 2: the Pareto front, Table 1's walker on phi = 0.07", fontsize=10)
    ax.grid(alpha=0.3)
    legend_below(fig, [ax], ncol=2)
    save(fig, path, pdf)
    return fig


def drives(found: dict, path, pdf=False):
    """Question 3: the drives side by side, speed and total cost of transport."""
    tables = found["tables"]
    fig = new_figure(8.0, 4.5)
    axes = fig.subplots(1, 2)
    rows = [r for r in tables.get(3, []) if r.get("speed [m/s]") is not None]
    names = [f"{r['drive']}\n{r['best']}" for r in rows]
    for ax, column in zip(axes, ("speed [m/s]", "total cost of transport")):
        ax.barh(range(len(rows)), [r.get(column) or 0.0 for r in rows], color="tab:blue")
        ax.set_yticks(range(len(rows)), names if ax is axes[0] else [""] * len(rows),
                      fontsize=7)
        ax.set_xlabel(column)
        ax.invert_yaxis()
        ax.grid(alpha=0.3, axis="x")
    fig.suptitle("question 3: active against passive wobbling masses", fontsize=10)
    save(fig, path, pdf)
    return fig


def boundaries(found: dict, path, pdf=False):
    """Question 1 in the plane (f_c, A_m): the 1:1 gait's fold curve (beyond it, at higher
    f_c, no gait) to its end where lambda2 reaches 0, the contours of peak |u| = u_max of
    each force limit over the stable gait of the grid, the region feasible under the fold's
    start limit shaded (|u| and lambda2_min >= 0), and the nominal (stars) and robust
    (diamonds) optima of each limit."""
    import numpy as np

    record = found["boundaries"]
    grid, fold = record["grid"], record["fold"]
    f_c, A_m = np.array(grid["f_c"]), 1000 * np.array(grid["A_m"])

    def field(name):
        return np.array([[np.nan if v is None else v for v in row] for row in grid[name]]).T
    u_peak, lambda2 = field("u_peak"), field("lambda2_min")
    limit = record["start"]["u_max [N]"]
    fig = new_figure(8.0, 6.0)
    ax = fig.subplots()
    exists = np.isfinite(u_peak)
    ax.contourf(f_c, A_m, exists.astype(float), levels=[0.5, 1.5], colors=["0.9"])
    ax.contourf(f_c, A_m, (exists & (u_peak <= limit) & (lambda2 >= 0)).astype(float),
                levels=[0.5, 1.5], colors=["tab:green"], alpha=0.3)
    rows = [r for r in found["tables"].get(1, []) if r.get("speed [m/s]") is not None
            and r.get("varied") == "f_c, A_m"]
    limits = sorted({r["u_max [N]"] for r in found["tables"].get(1, [])
                     if r.get("varied") == "f_c, A_m"})
    lines = ax.contour(f_c, A_m, u_peak, levels=limits, colors="tab:blue", linewidths=0.8)
    ax.clabel(lines, fmt="%g N", fontsize=7)
    ax.plot(fold["f_c"], 1000 * np.array(fold["A_m"]), "k-", lw=2.0)
    if fold["f_c"]:         # where lambda2 reaches 0 along the fold, the gait lifts off
        ax.plot(fold["f_c"][-1], 1000 * fold["A_m"][-1], "x", color="tab:red", ms=12, mew=2)
    for design, marker in (("nominal", "*"), ("robust", "D")):
        chosen = [r for r in rows if r["design"] == design]
        ax.scatter([r["f_c"] for r in chosen], [1000 * r["A_m"] for r in chosen],
                   c=[r["u_max [N]"] for r in chosen], cmap="viridis", vmin=limits[0],
                   vmax=limits[-1], marker=marker, s=140 if marker == "*" else 50,
                   edgecolor="k", zorder=5)
    handles = [Patch(color="0.9", label="stable 1:1 gait (grid)"),
               Patch(color="tab:green", alpha=0.3, label=f"feasible under {limit:g} N"),
               Line2D([], [], color="k", lw=2, label="the gait's fold (|mu| = 1)"),
               Line2D([], [], color="tab:blue", lw=0.8, label="peak |u| = u_max"),
               Line2D([], [], marker="x", ls="", color="tab:red", mew=2,
                      label="the fold's end: lambda2 reaches 0 (lift-off)"),
               Line2D([], [], marker="*", ls="", ms=12, mfc="w", mec="k",
                      label="nominal optimum"),
               Line2D([], [], marker="D", ls="", mfc="w", mec="k", label="robust optimum")]
    ax.legend(handles=handles, fontsize=7, loc="upper left")
    colour = fig.colorbar(ax.collections[-1], ax=ax)
    colour.set_label("the optimum's force limit u_max [N]")
    ax.set_xlabel("f_c [Hz]")
    ax.set_ylabel("A_m [mm]")
    ax.set_title("question 1: the boundaries of Table 1's walker's design, phi = 0.07",
                 fontsize=10)
    ax.grid(alpha=0.3)
    save(fig, path, pdf)
    return fig


#: The figures of the design section: file name, function, the questions it needs (and
#: the record beside the tables it draws, if any).
FIGURES = (("design_force_limits.png", force_limits, (1, 4), None),
           ("design_boundaries.png", boundaries, (1,), "boundaries"),
           ("design_front.png", front, (2,), None),
           ("design_drives.png", drives, (3,), None))


def names(found: dict) -> list[str]:
    """The file names of FIGURES whose questions ``found`` answers."""
    return [name for name, _, needs, record in FIGURES
            if any(n in found["tables"] for n in needs) and (record is None or record in found)]


def draw(found: dict, folder) -> list[Path]:
    """Every figure of ``names(found)`` into ``folder``; returns the paths written."""
    drawn = dict((name, function) for name, function, _, _ in FIGURES)
    written = []
    for name in names(found):
        drawn[name](found, Path(folder) / name)
        written.append(Path(folder) / name)
    return written
