"""The `crw` command line: it parses, the modules do the work.

Every expected failure (a bad value, a failed run, a store that is not this sweep's)
ends in one line on stderr and exit status 1, a usage error in status 2 (argparse's);
a traceback is shown only for a genuine bug, with a line asking to report it.
"""
import argparse
import os
import sys
import traceback
from dataclasses import fields
from pathlib import Path

from . import basins, continuation, hysteresis, procedures, reports, sweep, tongues
from .executors import SchedulerError, scheduler
from .export import write_csv
from .files import OutputError
from .orbits import GaitError, find_gait
from .params import Params
from .simulate import simulate
from .store import Store, StoreError

PARAM_NAMES = tuple(f.name for f in fields(Params))

#: The commands that draw figures (to files: matplotlib's Agg backend, no display needed).
DRAWING = ("sweep", "plot", "continue", "tongue", "hysteresis", "basin", "animate")


def _assignment(text):
    name, sep, value = text.partition("=")
    if not sep or name not in PARAM_NAMES:
        raise argparse.ArgumentTypeError(
            f"{text!r}: expected NAME=VALUE with NAME one of {', '.join(PARAM_NAMES)}")
    try:
        return name, int(value) if name == "legs" else float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a number") from None


def _positive_int(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: must be an integer >= 1")
    return value


def _command(sub, name, help, description=None, *, gait=False, out=True):
    """A subcommand with --set, and --n/--m with ``gait``, --out/--pdf with ``out``."""
    parser = sub.add_parser(name, help=help, description=description)
    _add_set(parser)
    if gait:
        _add_gait(parser)
    if out:
        _add_out(parser)
    return parser


def _add_set(parser):
    parser.add_argument("--set", type=_assignment, action="append", default=[],
                        metavar="NAME=VALUE",
                        help=f"override a parameter ({', '.join(PARAM_NAMES)})")


def _add_gait(parser):
    parser.add_argument("--n", type=_positive_int, default=1, help="steps per period (1)")
    parser.add_argument("--m", type=_positive_int, default=1, help="forcing periods (1)")


def _add_executor(parser):
    parser.add_argument("--workers", type=_positive_int, help="threads (default: every core)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a dask.distributed scheduler to run on (pip install 'crw-sym[dask]')")


def _add_out(parser):
    parser.add_argument("--out", type=Path, default=Path("out"),
                        help="output folder (default out)")
    parser.add_argument("--pdf", action="store_true", help="also write every figure as PDF")


def _parser():
    ap = argparse.ArgumentParser(prog="crw", description=(
        "Combined rimless wheel with an active wobbling mass: the paper's gait sweeps "
        "(procedures A, B and the prototype P), their stores, CSV and figures."))
    sub = ap.add_subparsers(dest="command", required=True)
    a = procedures.procedure("A")
    masses = "; ".join(f"{', '.join(map(str, m))} for {n}"
                       for n, m in procedures.DEFAULT_MASSES.items())

    sw = _command(sub, "sweep", "run procedures into stores, export CSV, draw figures",
                  "Run procedures A (f_c), B (phi) and P (the prototype) for every m_c, "
                  "resuming whatever the stores in --out already hold.")
    sw.add_argument("--procedures", nargs="+", default=list(procedures.PROCEDURES),
                    choices=list(procedures.PROCEDURES), metavar="NAME",
                    help=f"procedures to run: {', '.join(procedures.PROCEDURES)} (default all)")
    sw.add_argument("--masses", nargs="+", type=float, metavar="M_C",
                    help=f"wobbling masses [kg] (default {masses})")
    for option, what in (("start", "first value"), ("stop", "last value"), ("step", "grid step")):
        sw.add_argument(f"--{option}", type=float, help=f"{what} of the varied parameter")
    sw.add_argument("--transient", type=float,
                    help=f"seconds before recording (default {a.t_transient:g})")
    sw.add_argument("--steps", type=_positive_int,
                    help=f"recorded steps per run (default {a.n_steps})")
    sw.add_argument("--rtol", type=float, default=sweep.RTOL,
                    help="integrator tolerance (%(default)g)")
    _add_executor(sw)
    sw.add_argument("--no-figures", action="store_true", help="stores and CSV only")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.add_argument("--set-aside-stale", action="store_true",
                    help="a store made by another code version is renamed aside "
                    "(NAME.<version>.sqlite) and the sweep starts afresh, instead of refusing")

    ex = sub.add_parser("export", help="write a store as tidy CSV")
    ex.add_argument("store", type=Path)
    ex.add_argument("-o", "--output", type=Path, help="CSV path (default: the store's, .csv)")

    pl = sub.add_parser("plot", help="redraw every figure from the stores in a folder")
    _add_out(pl)

    an = _command(sub, "animate", "a run drawn to scale over time: GIF, MP4 (with ffmpeg), "
                  "a still strip", "One of the paper's cases (--case), or Table 1 with --set.")
    an.add_argument("--case", help="1to1 (f_c = 3 Hz), 1to2 (the gait of Fig 8) or fall "
                    "(a failure point of Fig 9), before --set")
    an.add_argument("--t-end", type=float, help="end of the run [s] (the case's, or 10)")
    an.add_argument("--shown", type=float, help="seconds shown, up to the end (the case's)")
    an.add_argument("--fps", type=_positive_int, default=25, help="frames per second (25)")
    an.add_argument("--speed", type=float, default=1.0, help="run seconds per film second (1)")
    an.add_argument("--dpi", type=_positive_int, default=80, help="the film's dpi (80)")
    an.add_argument("--snapshots", type=_positive_int, default=6, help="panels of the strip")

    _command(sub, "orbit", "find an n:m gait by Newton's method; its multipliers",
             "An n:m entrained gait (n steps in m forcing periods) as a fixed point of the "
             "return map, seeded by a simulation from Eq (27).", gait=True, out=False)

    co = _command(sub, "continue", "continue a gait in one parameter: folds, period doublings, "
                  "tori", "Pseudo-arclength continuation of the n:m gait found as by "
                  "`crw orbit`.", gait=True)
    co.add_argument("--parameter", default="f_c", choices=continuation.CONTINUABLE)
    co.add_argument("--stop", type=float, required=True, help="value to continue towards")
    co.add_argument("--max-points", type=_positive_int, default=continuation.MAX_POINTS)
    co.add_argument("--switch", type=int, default=0, metavar="DEPTH",
                    help="at each period doubling, switch to the doubled gait and continue "
                    "it, DEPTH doublings deep (0)")

    to = _command(sub, "tongue", "edges of n:m entrainment in (f_c, phi) or (f_c, A_m)",
                  "Finds the n:m gait, continues it in f_c to its folds, follows each fold in "
                  "two parameters, and draws the curves over a brute-force grid.", gait=True)
    to.add_argument("--second", default=tongues.SECOND[0], choices=tongues.SECOND)
    to.add_argument("--range", type=float, nargs=2, required=True, metavar=("LO", "HI"),
                    help="range of the second parameter")
    to.add_argument("--f-c-range", type=float, nargs=2, default=list(tongues.F_C_RANGE),
                    metavar=("LO", "HI"), help="(%(default)s Hz)")
    to.add_argument("--grid", type=_positive_int, nargs=2, default=list(tongues.GRID),
                    metavar=("N_F_C", "N_SECOND"), help="brute-force grid (%(default)s)")
    to.add_argument("--max-points", type=_positive_int, default=continuation.MAX_POINTS)

    hy = _command(sub, "hysteresis", "quasi-static sweep up and down, the state carried from "
                  "value to value", "Each value starts from the last impact of the previous "
                  "one; the two passes differ where attractors coexist.")
    hy.add_argument("--parameter", default=hysteresis.SWEPT[0], choices=hysteresis.SWEPT)
    hy.add_argument("--range", type=float, nargs=2, required=True, metavar=("LO", "HI"))
    hy.add_argument("--step", type=float, default=hysteresis.STEP, help="(%(default)g)")
    hy.add_argument("--transient", type=float, default=hysteresis.T_TRANSIENT,
                    help="seconds per value (%(default)g)")

    ba = _command(sub, "basin", "basin of attraction over theta1_d(0) and the forcing phase",
                  "Runs from a grid of starts (the impact posture, the mass on L_d), each "
                  "labelled by where it ends.")
    ba.add_argument("--theta1-d", type=float, nargs=2, default=list(basins.THETA1_D_RANGE),
                    metavar=("LO", "HI"), help="range of theta1_d(0) [rad/s] (%(default)s)")
    ba.add_argument("--grid", type=_positive_int, nargs=2, default=list(basins.GRID),
                    metavar=("N_THETA", "N_PHASE"), help="grid size (%(default)s)")
    ba.add_argument("--transient", type=float, default=a.t_transient, help="(%(default)g s)")
    ba.add_argument("--steps", type=_positive_int, default=a.n_steps, help="(%(default)s)")
    _add_executor(ba)

    si = _command(sub, "simulate", "one run: status, steps and entrainment", out=False)
    si.add_argument("--t-end", type=float, default=20.0, help="seconds to simulate (20)")
    si.add_argument("--last", type=_positive_int, default=5, help="steps to print (5)")
    si.add_argument("--rtol", type=float, default=1e-10)
    return ap


def _params(args):
    """The one parameter builder: Table 1 with every --set."""
    return Params(**dict(args.set))


def _gait(args):
    return find_gait(_params(args), args.n, args.m)


def cmd_sweep(args):
    jobs = [procedures.configure(name, args.set, args.masses, start=args.start, stop=args.stop,
                                 step=args.step, t_transient=args.transient, n_steps=args.steps)
            for name in args.procedures]
    with scheduler(args.scheduler) as executor:
        for line in sweep.sweep_and_report(
                jobs, args.out, rtol=args.rtol, workers=args.workers, executor=executor,
                progress=not args.quiet, set_aside_stale=args.set_aside_stale,
                figures=not args.no_figures, pdf=args.pdf):
            print(line, flush=True)


def cmd_export(args):
    with Store(args.store) as store:
        out = args.output or args.store.with_suffix(".csv")
        print(f"{write_csv(store, out)} rows written to {out}")


def cmd_plot(args):
    from .figures import draw_everything
    drawn = draw_everything(args.out, args.pdf)
    print(f"figures: {', '.join(drawn) or 'none changed'} in {args.out}")


def cmd_animate(args):
    from . import animate
    params, t_end, shown, stem = animate.request(args.case, args.set, args.t_end, args.shown)
    files = animate.animate(params, t_end, args.out, stem=stem, shown=shown, fps=args.fps,
                            speed=args.speed, dpi=args.dpi, snapshots=args.snapshots,
                            pdf=args.pdf)
    print(f"written: {', '.join(map(str, files))}")


def cmd_simulate(args):
    print(reports.run_report(simulate(_params(args), args.t_end, rtol=args.rtol,
                                      atol=args.rtol), args.last))


def cmd_orbit(args):
    print(reports.gait_report(_gait(args)))


def cmd_continue(args):
    from .figures import branch_figure, branch_stem
    g = _gait(args)
    done = continuation.continue_with_doublings(g, args.parameter, stop=args.stop,
                                                max_points=args.max_points, depth=args.switch)
    for item in done:
        stem = branch_stem(args.parameter, g.params, item.start.n, item.start.m,
                           getattr(item.start.params, args.parameter))
        path = continuation.save_branch(item.branch, g.params, args.out / f"{stem}.sqlite")
        print(reports.branch_report(item, path))
    path = branch_figure([item.branch for item in done], g, args.parameter, args.out, args.pdf)
    print(f"figure: {path}")


def cmd_tongue(args):
    from .figures import tongue_figure, tongue_stem
    g = _gait(args)
    t = tongues.tongue(g, args.second, args.range, f_c_range=args.f_c_range, grid=args.grid,
                       max_points=args.max_points)
    data = tongues.save_tongue(t, args.out / f"{tongue_stem(g, args.second)}.sqlite")
    print(f"{reports.tongue_report(t)}\nwritten to {data} and "
          f"{tongue_figure(t, args.out, args.pdf)}")


def cmd_hysteresis(args):
    from .figures import hysteresis_figure, hysteresis_stem
    p = _params(args)
    up, down = hysteresis.hysteresis(p, args.parameter, *args.range, args.step,
                                     t_transient=args.transient)
    data = hysteresis.save_hysteresis(up, down, p, args.parameter, args.out / (
        hysteresis_stem(p, args.parameter) + ".sqlite"))
    print(f"{reports.hysteresis_report(up, down, args.parameter)}\nwritten to {data} and "
          f"{hysteresis_figure(up, down, p, args.parameter, args.out, args.pdf)}")


def cmd_basin(args):
    from .figures import basin_figure, basin_stem
    p = _params(args)
    with scheduler(args.scheduler) as executor:
        b = basins.basin_over(p, args.theta1_d, args.grid, t_transient=args.transient,
                              n_steps=args.steps, workers=args.workers, executor=executor)
    data = basins.save_basin(b, args.out / f"{basin_stem(p)}.sqlite")
    print(f"{reports.basin_report(b)}; written to {data} and "
          f"{basin_figure(b, args.out, args.pdf)}")


COMMANDS = {"sweep": cmd_sweep, "export": cmd_export, "plot": cmd_plot, "orbit": cmd_orbit,
            "continue": cmd_continue, "tongue": cmd_tongue, "hysteresis": cmd_hysteresis,
            "basin": cmd_basin, "simulate": cmd_simulate, "animate": cmd_animate}


def main(argv=None) -> int:
    """Run the `crw` command ``argv`` (default sys.argv[1:]); returns the exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    if (args.command == "sweep" and len(args.procedures) != 1
            and any(v is not None for v in (args.start, args.stop, args.step))):
        parser.error("--start/--stop/--step need exactly one procedure "
                     f"(got --procedures {' '.join(args.procedures)})")
    if args.command in DRAWING:
        import matplotlib
        matplotlib.use("Agg")
    expected = (ValueError, OSError, StoreError, GaitError, SchedulerError, OutputError)
    try:
        COMMANDS[args.command](args)
    except BrokenPipeError:
        # The reader of stdout left (`crw sweep | head`): stop quietly, as a pipe would.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except KeyboardInterrupt:
        print(f"crw {args.command}: interrupted", file=sys.stderr)
        return 130
    except expected as e:
        print(f"crw {args.command}: {e}", file=sys.stderr)
        return 1
    except Exception:           # noqa: BLE001 - anything else is a bug: say so, with its trace
        traceback.print_exc()
        print(f"crw {args.command}: this is a bug in crw-sym; please report it with the "
              "command line and the traceback above", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
