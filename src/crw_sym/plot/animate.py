"""`crw animate`: a run drawn to scale over time (the wheels rolling and exchanging legs,
the wobbling mass moving on its rail, the slope, a trace of the body's CoM and of
lambda2), its frames rendered once and written as GIF (Pillow) and MP4 (by the ffmpeg
that imageio-ffmpeg ships, a dependency); and a still strip of snapshots for papers. The
paper's cases are CASES."""
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from ..core.descriptors import step_length
from ..core.kernel import SAMPLE_COLUMNS
from ..core.params import Params
from ..core.simulate import simulate
from ..util import checks
from ..util.files import atomic_output, published_together
from .drawing import new_figure, save
from .schematic import Walker, draw_slope, slope_direction

#: The time step of the lambda2 trace [s].
TRACE_DT = 2e-3

#: The film's frame, width and height [in] (its pixels: these times the dpi).
FILM_INCHES = (7, 5.6)


@dataclass(frozen=True)
class Case:
    """A run to animate: its parameters, how long it runs and the part of it shown
    (the last ``shown`` seconds before it ends, or before ``t_end`` when it walks)."""

    params: Params
    t_end: float
    shown: float


#: The paper's cases: the 1:1 gait at f_c = 3 Hz (Fig 4), the steady 1:2 gait of Fig 8,
#: and a failure point of Fig 9 (c): falling backward at f_c = 2.05 Hz (Table 1's m_c).
CASES = {"1to1": Case(Params(f_c=3.0), 12.0, 3.0),
         "1to2": Case(Params(m_c=0.1, f_c=3.5), 102.0, 2.0),
         "fall": Case(Params(f_c=2.05), 20.0, 3.0)}


@dataclass(frozen=True)
class Frames:
    """The run at the frame times t [s]: theta1 [rad], L_c [m] and the stance tip's place
    (x, z) [m]; lambda2 [N] at the finer times t_trace; the run's status and end."""

    t: np.ndarray
    theta1: np.ndarray
    L_c: np.ndarray
    t_trace: np.ndarray
    lambda2: np.ndarray
    origin: np.ndarray
    status: str
    t_final: float


def frames(params, t_end, shown, *, fps=25, speed=1.0):
    """The run of ``params`` to ``t_end`` [s] at ``fps`` frames per second of film,
    ``speed`` seconds of run per second of film, over its last ``shown`` seconds."""
    run = simulate(params, t_end)
    t1 = run.t_final
    t = np.arange(max(0.0, t1 - shown), t1, speed / fps)
    dense = simulate(params, t1, t_samples=t)
    t_trace = np.arange(t[0], t1, TRACE_DT) if len(t) else t
    trace = simulate(params, t1, t_samples=t_trace)
    impacts = np.searchsorted(run.steps["t_impact"], t, side="right") if len(run.steps) \
        else np.zeros(t.size, int)
    origin = np.outer(impacts * step_length(params), slope_direction(params))
    return Frames(t, dense.sample("theta1"), dense.sample("L_c"), t_trace,
                  trace.sample("lambda2"), origin, run.status, t1)


def _figure(params, f, dpi):
    """The film's figure: the walker over the slope, and lambda2 against t below."""
    fig = new_figure(*FILM_INCHES)
    fig.set_dpi(dpi)
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, height_ratios=(3, 1))
    reach = float(np.linalg.norm(f.origin[-1])) if len(f.t) else 0.0
    draw_slope(top, params, float(np.linalg.norm(f.origin[0])) - 1.0, reach + 2 * params.L3 + 1)
    top.set_aspect("equal")
    top.set_ylabel("z [m]")
    bottom.plot(f.t_trace, f.lambda2, color="0.7", lw=0.8)
    bottom.axhline(0, color="k", lw=0.5)
    bottom.set_xlabel("t [s]")
    bottom.set_ylabel(r"$\lambda_2$ [N]")
    bottom.grid(alpha=0.3)
    return fig, top, bottom


def ffmpeg():
    """The ffmpeg executable MP4 is written with: the one imageio-ffmpeg ships (or the
    one its IMAGEIO_FFMPEG_EXE names)."""
    import imageio_ffmpeg
    return imageio_ffmpeg.get_ffmpeg_exe()


def render(params, f, *, dpi=80, title=""):
    """Every frame of ``f`` drawn once, at ``dpi``: a list of RGB arrays (height, width,
    3) of even height and width (what H.264 in yuv420p needs), for films of any format."""
    fig, top, bottom = _figure(params, f, dpi)
    walker = Walker(top, params)
    trace = top.plot([], [], "-", color="C0", lw=0.8, label="body CoM")[0]
    lam = bottom.plot([], [], "-", color="C3", lw=1)[0]
    now = bottom.plot([], [], "o", color="C3", ms=4)[0]
    head = top.set_title("")
    com, frames = [], []
    for i in range(len(f.t)):
        _, pts = walker.update(f.theta1[i], f.L_c[i], f.origin[i])
        com.append(pts["body CoM"])
        trace.set_data(*np.array(com).T)
        centre = pts["body CoM"]
        top.set_xlim(centre[0] - 0.5, centre[0] + 0.5)
        top.set_ylim(centre[1] - 0.3, centre[1] + 0.22)
        k = np.searchsorted(f.t_trace, f.t[i], side="right")
        lam.set_data(f.t_trace[:k], f.lambda2[:k])
        now.set_data(f.t_trace[k - 1:k], f.lambda2[k - 1:k])
        end = f" ({f.status.replace('_', ' ')} at {f.t_final:.2f} s)" if i == len(f.t) - 1 \
            else ""
        head.set_text(f"{title}t = {f.t[i]:.2f} s{end}")
        fig.canvas.draw()
        rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3]
        frames.append(rgb[:rgb.shape[0] // 2 * 2, :rgb.shape[1] // 2 * 2].copy())
    return frames


def film(frames, path, *, fps=25):
    """The rendered ``frames`` (render()) as a film at ``path``, by its suffix: GIF
    (Pillow) or MP4 (H.264 by ffmpeg()), written atomically; returns ``path``."""
    path = Path(path)
    with atomic_output(path, name="animation") as tmp:
        if path.suffix == ".mp4":
            import imageio_ffmpeg
            height, width = frames[0].shape[:2]
            writer = imageio_ffmpeg.write_frames(str(tmp), (width, height), fps=fps,
                                                 codec="libx264", pix_fmt_out="yuv420p",
                                                 macro_block_size=1, ffmpeg_log_level="error")
            writer.send(None)
            for frame in frames:
                writer.send(np.ascontiguousarray(frame))
            writer.close()
        else:
            first, *rest = (Image.fromarray(frame) for frame in frames)
            first.save(tmp, format="GIF", save_all=True, append_images=rest,
                       duration=round(1000 / fps), loop=0)
    return path


def strip(params, f, path, *, snapshots=6, pdf=False, title=""):
    """A still strip: the walker at ``snapshots`` evenly spaced frames of ``f``, side by
    side on one scale, titled ``title`` and how the run ended; returns the figure
    (written to ``path`` with its PDF if asked)."""
    fig = new_figure(2.2 * snapshots, 2.0)
    axes = fig.subplots(1, snapshots)
    for ax, i in zip(np.atleast_1d(axes), np.linspace(0, len(f.t) - 1, snapshots).astype(int)):
        _, pts = Walker(ax, params).update(f.theta1[i], f.L_c[i], f.origin[i])
        centre = pts["body CoM"]
        draw_slope(ax, params, float(np.linalg.norm(f.origin[i])) - 0.5,
                   float(np.linalg.norm(f.origin[i])) + 1.0)
        ax.set_xlim(centre[0] - 0.4, centre[0] + 0.4)
        ax.set_ylim(centre[1] - 0.25, centre[1] + 0.2)
        ax.set_aspect("equal")
        ax.set_title(f"t = {f.t[i]:.2f} s", fontsize=9)
        ax.set_axis_off()
    fig.suptitle(f"{title}{f.status.replace('_', ' ')}, the run ends at {f.t_final:.2f} s")
    save(fig, path, pdf)
    return fig


def animate(params, t_end, out, *, stem="walker", shown=None, fps=25, speed=1.0, dpi=80,
            snapshots=6, mp4=True, pdf=False):
    """`crw animate`: the run of ``params`` to ``t_end`` [s] (its last ``shown`` seconds,
    default all) as ``out/STEM.gif``, ``out/STEM.mp4`` (with ``mp4``, the default) and the
    still strip ``out/STEM_strip.png``, each titled with STEM, f_c and
    m_c.

    Parameters
    ----------
    params : Params
    t_end : float
        End of the run [s] (it may end earlier, by a failure).
    out : Path
        The folder written into.
    stem : str
        The files' name.
    shown : float, optional
        Seconds of run shown, up to its end.

    fps : int
        Frames per second of film.
    speed : float
        Seconds of run per second of film (2: twice as fast as life).
    dpi : int
        The film's resolution.
    snapshots : int
        Panels of the still strip.
    mp4 : bool, optional
        Also write MP4 (default True).
    pdf : bool
        Also write the strip as PDF.

    Returns
    -------
    list of Path
        The files written, moved into ``out`` as one unit (files.published_together:
        never a new film beside an old strip).

    Raises
    ------
    TypeError, ValueError
        As ``checked``, before the run.
    """
    shown = checked(t_end, shown, fps, speed, dpi, snapshots)
    out = Path(out)
    f = frames(params, t_end, shown, fps=fps, speed=speed)
    title = f"{stem}: $f_c$ = {params.f_c:g} Hz, $m_c$ = {params.m_c:g} kg: "
    drawn = render(params, f, dpi=dpi, title=title)
    names = [f"{stem}.gif", *[f"{stem}.mp4"] * mp4, f"{stem}_strip.png"]
    with published_together(out) as stage:
        for name in names[:-1]:
            film(drawn, stage / name, fps=fps)
        strip(params, f, stage / names[-1], snapshots=snapshots, pdf=pdf, title=title)
    return [out / name for name in names]


def checked(t_end, shown, fps, speed, dpi, snapshots):
    """The seconds shown (default all of ``t_end``), the settings of ``animate`` checked
    before the run: t_end [s] and shown finite and > 0, fps, dpi and snapshots integers
    >= 1 (dpi >= 10), speed > 0, and the frames rendered (held in memory for every film
    format) and the trace of lambda2 within checks.limit("bytes").

    Raises
    ------
    TypeError, ValueError
        Naming the setting, its value and what is allowed.
    """
    t_end = checks.real("t_end", t_end, 0.0, unit="s", low_open=True)
    shown = t_end if shown is None else checks.real("shown", shown, 0.0, unit="s",
                                                     low_open=True)
    fps, dpi = checks.integer("fps", fps, 1), checks.integer("dpi", dpi, 10)
    checks.integer("snapshots", snapshots, 1)
    speed = checks.real("speed", speed, 0.0, low_open=True)
    seconds = min(shown, t_end)
    count = seconds * fps / speed + 1
    width, height = (round(inches * dpi) for inches in FILM_INCHES)
    checks.within_limit(f"speed = {speed!r}, fps = {fps}, dpi = {dpi}",
                        count * width * height * 3, "bytes",
                        f"{count:.4g} RGB frames of {width} x {height} pixels over "
                        f"{seconds:g} s")
    checks.within_limit(f"shown = {seconds:g} s", (seconds / TRACE_DT + 1) * 8 *
                        len(SAMPLE_COLUMNS), "bytes", f"the trace of lambda2 every {TRACE_DT} s")
    return shown


def request(case=None, overrides=(), t_end=None, shown=None):
    """What `crw animate` asked for: (params, t_end, shown, stem). A case of CASES gives
    its parameters (``overrides``, (name, value) pairs, on top), its t_end and its shown
    seconds, and its name as the stem; without one, Table 1 with ``overrides``, 10 s, all
    of it, "walker"."""
    from dataclasses import replace
    if case is None:
        return Params(**dict(overrides)), t_end or 10.0, shown, "walker"
    if case not in CASES:
        raise ValueError(f"case = {case!r}: must be one of {', '.join(CASES)}")
    c = CASES[case]
    return (replace(c.params, **dict(overrides)), t_end or c.t_end,
            c.shown if shown is None else shown, case)
