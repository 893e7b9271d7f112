"""Figures of the design method: the optimal gait over one period and its place in the
coarse search, and the Pareto front of speed against cost of transport.

Each function writes ``path`` (and its PDF with ``pdf``) through drawing.save and returns
the figure."""
import numpy as np

from ..core import quantities
from ..core.params import RANGES
from ..core.simulate import simulate
from ..design import edge
from .drawing import legend_below, new_figure, save

#: The time series of the optimal gait: sample column, axis label.
SERIES = {"theta1": r"$\theta_1$ [rad]", "L_c": r"$L_c$ [m]", "u": r"$u$ [N]",
          "lambda2": r"$\lambda_2$ [N]"}
LABEL = {"f_c": r"$f_c$ [Hz]", "A_m": r"$A_m$ [m]", "m_c": r"$m_c$ [kg]",
         "K_P": r"$K_P$ [1/s$^2$]", "K_D": r"$K_D$ [1/s]", "phi": r"$\phi$ [rad]"}

#: Samples of the time series over one period.
SAMPLES = 801


def gait_samples(optimum) -> dict[str, np.ndarray]:
    """The optimal gait over one period from its z: t - t0 [s] and SERIES, with L_d = L_c +
    e [m], from simulate's dense samples (the general path for an autonomous gait, whose
    drives run on no other)."""
    g = optimum.gait
    x0, t0 = g.params.state_after_impact(g.z)
    period = optimum.efficiency.period
    ts = np.linspace(t0, t0 + period, SAMPLES)
    run = simulate(g.params, t0 + period * (1 + 1e-9), x0=x0, t0=t0, max_steps=g.n,
                   t_samples=ts, exact_tracking=not optimum.problem.autonomous)
    out = {name: run.sample(name) for name in SERIES}
    out["L_d"] = out["L_c"] + run.sample("e")
    out["t"] = ts - t0
    return out


#: The search's points by kind, drawn in this order (a feasible point on top where a
#: projection of more than two parameters puts several on one spot).
KINDS = {"no gait": (".", "0.6"), "gait, infeasible": ("x", "tab:orange"),
         "feasible": ("o", "tab:green")}


def plane(names) -> tuple[str, ...]:
    """The plane the search is drawn in: (f_c, A_m) when both vary, else the first two
    varied parameters (or the one)."""
    return ("f_c", "A_m") if {"f_c", "A_m"} <= set(names) else tuple(names[:2])


def _kind(prob, q) -> str:
    if q.gait is None:
        return "no gait"
    return "feasible" if prob.feasible(q) else "gait, infeasible"


def _search(ax, optimum):
    """The coarse search projected on ``plane`` (or the objective over the one varied
    parameter): feasible, a gait outside the constraints, no gait; the optimum marked."""
    names = optimum.grid.names
    shown = [names.index(n) for n in plane(names)]
    for label, (marker, colour) in KINDS.items():
        chosen = [q for q in optimum.grid.points if _kind(optimum.problem, q) == label]
        if not chosen:
            continue
        xs = np.array([q.x[shown] for q in chosen])
        ys = (xs[:, 1] if len(shown) > 1 else
              np.array([q.quantities.get(optimum.objective, np.nan) for q in chosen]))
        ax.scatter(xs[:, 0], ys, marker=marker, color=colour, label=label, s=28)
    x, y = (optimum.x[names[i]] for i in shown) if len(shown) > 1 else \
        (optimum.x[names[0]], optimum.value)
    ax.scatter([x], [y], marker="*", s=220, color="tab:red", edgecolor="k", zorder=5,
               label="optimum")
    ax.set_xlabel(LABEL.get(names[shown[0]], names[shown[0]]))
    ax.set_ylabel(LABEL.get(names[shown[1]], names[shown[1]]) if len(shown) > 1
                  else optimum.objective)
    ax.grid(alpha=0.3)


def optimum_figure(optimum, path=None, *, pdf=False, fig=None):
    """The optimal gait: theta1, L_c with L_d, u and lambda2 over one period, and the
    coarse search with the optimum marked."""
    s = gait_samples(optimum)
    fig = fig or new_figure(12, 6.4)
    grid = fig.add_gridspec(2, 3)
    series = [fig.add_subplot(grid[r, c]) for r in range(2) for c in range(2)]
    for ax, (name, label) in zip(series, SERIES.items()):
        ax.plot(s["t"], s[name], color="tab:blue", label=r"$L_c$" if name == "L_c" else None)
        if name == "L_c" and not optimum.problem.autonomous:     # Eq (26)'s L_d only
            ax.plot(s["t"], s["L_d"], "k--", lw=0.8, label=r"$L_d$")
            ax.legend(fontsize=8)
        ax.set_xlabel("t - t$_0$ [s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    search = fig.add_subplot(grid[:, 2])
    _search(search, optimum)
    legend_below(fig, [search], ncol=4)
    x = ", ".join(f"{k} = {v:.4g} {RANGES[k][2]}".rstrip() for k, v in optimum.x.items())
    binds = [*optimum.active, *[edge.describe(optimum.edge)] * optimum.at_edge]
    unit = quantities.unit(optimum.objective)
    fig.suptitle(f"{optimum.objective.replace('_', ' ')} = {optimum.value:.4g} {unit}".rstrip()
                 + f" at {x}; binds: {', '.join(binds) or 'none'}")
    if path is not None:
        save(fig, path, pdf)
    return fig


def front_figure(front, path=None, *, pdf=False, fig=None):
    """Cost of transport and specific resistance against speed along the front, the
    cheapest and fastest gaits marked."""
    t = front.table()
    fig = fig or new_figure(7, 4.8)
    ax = fig.subplots()
    ax.plot(t["speed"], t["cost_of_transport"], "o-", label="cost of transport (positive work)")
    ax.plot(t["speed"], t["specific_resistance"], "s--", label="specific resistance (|work|)")
    for o, name, colour in ((front.cheapest, "cheapest gait", "gold"),
                            (front.fastest, "fastest gait (speed maximised, cost not)",
                             "tab:red")):
        ax.scatter([o.efficiency.speed], [o.efficiency.cost_of_transport], marker="*", s=160,
                   color=colour, edgecolor="k", zorder=5, label=name)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("cost [-]")
    ax.grid(alpha=0.3)
    legend_below(fig, [ax], ncol=2)
    fig.suptitle("Pareto front: least cost of transport at each least speed")
    if path is not None:
        save(fig, path, pdf)
    return fig


def startup_figure(schedule, runs, path, pdf: bool = False):
    """The start-up schedule (design.startup) and its run: each varied parameter held
    stage by stage, over its optimal value, against the time since the start [s] (top),
    and theta1_d just after each impact [rad/s] with the optimal gait's (bottom)."""
    fig = new_figure(8, 5.6)
    top, bottom = fig.subplots(2, 1, sharex=True)
    varied = [name for name in LABEL
              if len({getattr(p, name) for p in schedule.params}) > 1]
    start = 0.0
    for run, params, duration in zip(runs, schedule.params, schedule.durations):
        for name in varied:
            top.plot([start, start + duration],
                     [getattr(params, name) / getattr(schedule.params[-1], name)] * 2,
                     color=f"C{varied.index(name)}")
        t = start + run.steps["t_impact"] - run.steps["t_start"][0] if len(run.steps) else []
        bottom.plot(t, run.steps["theta1_d_plus"], ".", ms=2, color="tab:blue")
        start += duration
    for name in varied:
        top.plot([], [], color=f"C{varied.index(name)}", label=LABEL[name])
    top.set_ylabel("over its optimal value")
    bottom.axhline(schedule.gaits[-1].z[1], color="tab:red", lw=0.8,
                   label="the optimal gait")
    bottom.set_xlabel("time since the start [s]")
    bottom.set_ylabel(r"$\dot\theta_1^+$ [rad/s]")
    legend_below(fig, [top, bottom])
    save(fig, path, pdf)
    return fig
