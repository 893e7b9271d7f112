"""The walker drawn to scale from the model's own geometry (crw_positions, emitted by
derive/positions.py): the two rimless wheels, the body frame, the wobbling mass on its
rail and the slope; Fig 1, the schematic with the symbols of Table 1, and the Walker the
animation moves."""
import math

import numpy as np

from ..core import kernel
from ..core.params import Params
from .drawing import new_figure, save


def slope_direction(params):
    """The unit vector down the slope, (cos phi, -sin phi)."""
    return np.array([math.cos(params.phi), -math.sin(params.phi)])


def rail_half_length(params):
    """Half the rail drawn: L_rail / 2, or twice the stroke A_m where the rail has no
    end stops (L_rail = inf)."""
    return params.L_rail / 2 if math.isfinite(params.L_rail) else 2 * params.A_m


class Walker:
    """The walker's artists on ``ax``, moved by ``update`` (the state and the stance
    tip's place); every length from crw_positions, none typed here."""

    def __init__(self, ax, params: Params, color="k"):
        self.params, self.p = params, params.kernel_array()
        self.wheels = [ax.plot([], [], "-", color=color, lw=1.2)[0] for _ in range(2)]
        self.hubs = ax.plot([], [], "o", color=color, ms=7, mfc="w", mew=1.2, zorder=4)[0]
        self.frame = ax.plot([], [], "-", color="0.35", lw=3, solid_capstyle="round")[0]
        self.rail = ax.plot([], [], "-", color="0.6", lw=1.5)[0]
        self.body = ax.plot([], [], "o", color="0.35", ms=6, zorder=4)[0]
        self.mass = ax.plot([], [], "s", color="C3", ms=9, zorder=5)[0]

    def points(self, theta1, L_c, origin=(0.0, 0.0)):
        """The points of kernel.POSITIONS at (theta1, L_c), the rear stance tip at
        ``origin``."""
        at = kernel.positions(self.p, np.array([theta1, L_c, 0.0, 0.0]))
        return {name: xz + np.asarray(origin) for name, xz in at.items()}

    def legs(self, hub, theta1):
        """Every leg of a wheel as segments from ``hub`` (NaN between them): leg k at
        theta1 - 2 k alpha from the vertical, leg 0 the stance leg."""
        k = np.arange(self.params.legs)
        angle = theta1 - 2 * k * self.params.alpha
        tips = hub - self.params.L * np.column_stack([np.sin(angle), np.cos(angle)])
        seg = np.full((3 * len(k), 2), np.nan)
        seg[0::3], seg[1::3] = hub, tips
        return seg

    def update(self, theta1, L_c, origin=(0.0, 0.0)):
        """Move every artist to (theta1, L_c); returns the artists and the points."""
        pts = self.points(theta1, L_c, origin)
        for line, hub in zip(self.wheels, (pts["rear hub"], pts["fore hub"])):
            line.set_data(*self.legs(hub, theta1).T)
        hubs = np.array([pts["rear hub"], pts["fore hub"]])
        self.hubs.set_data(*hubs.T)
        self.frame.set_data(*hubs.T)
        normal = (pts["wobbling mass"] - pts["body CoM"]) / L_c if L_c else None
        if normal is None:
            normal = np.array([-math.sin(self.params.phi), -math.cos(self.params.phi)])
        half = rail_half_length(self.params)
        self.rail.set_data(*np.array([pts["body CoM"] - half * normal,
                                      pts["body CoM"] + half * normal]).T)
        self.body.set_data(*pts["body CoM"][:, None])
        self.mass.set_data(*pts["wobbling mass"][:, None])
        return [*self.wheels, self.hubs, self.frame, self.rail, self.body, self.mass], pts


def draw_slope(ax, params, start, stop):
    """The slope from ``start`` to ``stop`` metres along it (from the origin), hatched
    below."""
    s = slope_direction(params)
    a, b = start * s, stop * s
    ax.plot([a[0], b[0]], [a[1], b[1]], "k-", lw=1)
    ax.fill([a[0], b[0], b[0], a[0]], [a[1], b[1], b[1] - 0.03, a[1] - 0.03],
            facecolor="none", edgecolor="0.5", hatch="////", lw=0)


def _arc(ax, centre, radius, start, stop, label, offset=1.35):
    """An angle from ``start`` to ``stop`` (radians, counter-clockwise from +x) at
    ``centre``, labelled at its middle."""
    t = np.linspace(start, stop, 30)
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), "k-", lw=0.7)
    mid = (start + stop) / 2
    ax.text(centre[0] + offset * radius * math.cos(mid), centre[1] + offset * radius
            * math.sin(mid), label, ha="center", va="center", fontsize=10)


def _symbols(ax, params, pts, theta1):
    """Table 1's symbols on the drawing: masses, lengths, angles, coordinates."""
    tip, hub1, hub2 = np.zeros(2), pts["rear hub"], pts["fore hub"]
    com, mass = pts["body CoM"], pts["wobbling mass"]
    note = {"fontsize": 10, "ha": "center", "va": "center",
            "bbox": {"fc": "w", "ec": "none", "pad": 0.5}}
    for xz, text in ((hub1 + [-0.03, 0.03], "$m_1$"), (hub2 + [0.03, 0.03], "$m_2$"),
                     (com + [0.0, 0.04], "$m_3$, $(x_3, z_3)$"), (mass + [0.035, -0.015], "$m_c$"),
                     (tip + [-0.02, -0.05], "$(x_1, z_1)$"),
                     (pts["fore tip"] + [0.02, -0.05], "$(x_2, z_2)$"),
                     ((tip + hub1) / 2 + [0.025, -0.01], "$L$"),
                     ((hub1 + com) / 2 + [0.0, 0.025], "$L_3$"),
                     ((com + mass) / 2 + [0.025, 0.0], "$L_c$")):
        ax.text(*xz, text, **note)
    ax.plot([0, 0], [0, 0.13], "k:", lw=0.7)
    _arc(ax, tip, 0.08, math.pi / 2 - theta1, math.pi / 2, "", 1.0)
    ax.text(-0.025, 0.085, r"$\theta_1$", **note)
    _arc(ax, hub2, 0.05, -math.pi / 2 - theta1, -math.pi / 2 - theta1 + 2 * params.alpha,
         r"$2\alpha$", 1.6)
    foot = -0.22 * slope_direction(params)
    ax.plot([foot[0], foot[0] + 0.15], [foot[1], foot[1]], "k:", lw=0.7)
    _arc(ax, foot, 0.12, -params.phi, 0.0, r"$\phi$", 1.2)
    ax.annotate("", xy=(-0.15, 0.12), xytext=(-0.15, 0.2),
                arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 0.8})
    ax.text(-0.165, 0.16, "$g$", **note)


def fig1(path=None, *, params=None, theta1=0.2, L_c=None, pdf=False, ax=None):
    """Fig 1: the model drawn to scale at (theta1 [rad], L_c [m]; default L_c = A_m),
    with the symbols of Table 1; returns the figure."""
    params = params or Params()
    L_c = params.A_m if L_c is None else L_c
    if ax is None:
        fig = new_figure(7.5, 5)
        ax = fig.subplots()
    else:
        fig = ax.figure
    draw_slope(ax, params, -0.25, 2 * params.L3 + 0.3)
    walker = Walker(ax, params)
    _, pts = walker.update(theta1, L_c)
    _symbols(ax, params, pts, theta1)
    top = max(pts["rear hub"][1], pts["fore hub"][1]) + params.L
    ax.set_xlim(-0.25, 2 * params.L3 + 0.3)
    ax.set_ylim(-2 * params.L3 * math.sin(params.phi) - 0.12, top + 0.02)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(f"Fig 1: the combined rimless wheel with an active wobbling mass "
                 f"({params.legs} legs, $2\\alpha$ = {math.degrees(2 * params.alpha):g} deg, "
                 f"drawn to scale)", fontsize=10)
    if path is not None:
        save(fig, path, pdf)
    return fig
