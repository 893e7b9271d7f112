"""The figures of the design questions, drawn from their saved tables alone
(answers.load_answers): no computation, so `crw report` draws them in a moment.

- ``force_limits``: questions 1 and 4, the fastest gait's speed and its f_c, A_m against
  the peak force limit u_max, each point marked by what binds there;
- ``front``: question 2, the least cost of transport against speed (the front), with the
  least cost at the natural speed;
- ``drives``: question 3, speed and total cost of transport of the best spring-damper, the
  best tracking drive and the plain rimless wheel.
"""
from pathlib import Path

from .drawing import legend_below, new_figure, save

#: What binds at an optimum (the table's "binds" cell), as a marker and a colour.
BINDS = (("lift_off", "lift-off just beyond", "v", "tab:red"),
         ("fell_backward", "falls backward just beyond", "s", "tab:purple"),
         ("force", "the force limit", "o", "tab:blue"),
         ("", "other", "D", "0.4"))


def _kind(binds: str) -> tuple[str, str, str]:
    for key, label, marker, colour in BINDS:
        if key in binds:
            return label, marker, colour
    return BINDS[-1][1:]


def force_limits(tables: dict, path, pdf=False):
    """Questions 1 (Table 1's walker over f_c, A_m) and 4 (the prototype): the fastest
    gait against the force limit."""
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
        axes[0, col].plot([r["u_max [N]"] for r in rows], [r["speed [m/s]"] for r in rows],
                          "-", color="0.7", zorder=0)
        axes[1, col].set_xlabel("peak force limit u_max [N]")
        axes[0, col].set_ylabel("fastest speed [m/s]")
        axes[1, col].set_ylabel("f_c [Hz] (filled), 100 A_m [m] (open)")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    legend_below(fig, axes.ravel(), ncol=3)
    save(fig, path, pdf)
    return fig


def front(tables: dict, path, pdf=False):
    """Question 2: the least cost of transport at each least speed."""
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


def drives(tables: dict, path, pdf=False):
    """Question 3: the drives side by side, speed and total cost of transport."""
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


#: The figures of the design section: file name, function, the questions it needs.
FIGURES = (("design_force_limits.png", force_limits, (1, 4)),
           ("design_front.png", front, (2,)),
           ("design_drives.png", drives, (3,)))


def names(found: dict) -> list[str]:
    """The file names of FIGURES whose questions ``found`` answers."""
    return [name for name, _, needs in FIGURES if any(n in found["tables"] for n in needs)]


def draw(found: dict, folder) -> list[Path]:
    """Every figure of ``names(found)`` into ``folder``; returns the paths written."""
    drawn = dict((name, function) for name, function, _ in FIGURES)
    written = []
    for name in names(found):
        drawn[name](found["tables"], Path(folder) / name)
        written.append(Path(folder) / name)
    return written
