"""What each `crw` command does with its parsed arguments: call its workflow, save what
it computed, and print the result.

Results go to stdout: the text of crw_sym.cli.reports or, with ``--json``, one JSON
document (crw_sym.io.jsonable) and the text on stderr. Messages and progress bars go to
stderr, none with ``--quiet``.

Every expected failure (a bad value, a failed run, a damaged store, a full disk, a lost
scheduler) ends in one line on stderr of at most MESSAGE_LENGTH characters, naming the
file, option or status, and exit status 1 (the whole message and its traceback with
``-v``); a usage error exits 2 (argparse's). A traceback is shown only for a genuine bug,
with a line asking to report it. Every option's value is checked (crw_sym.cli.options)
before any work or output starts.
"""
import os
import shlex
import sys
import traceback
from dataclasses import fields

from ..core.params import Params
from ..core.simulate import simulate
from ..design import export, optimizer
from ..design.front import pareto
from ..gait import basins, continuation, hysteresis, tongues
from ..gait.orbits import AUTONOMOUS, GaitError, find_gait
from ..io import jsonable, results
from ..io.export import sidecar_path, write_csv
from ..io.store import Store, StoreError
from ..sweep import procedures
from ..util import files
from ..util.executors import SchedulerError, scheduler
from ..util.files import OutputError, check_output, published_together
from . import options, parser, pipeline, reports

#: The commands that draw figures (to files: matplotlib's Agg backend, no display needed).
DRAWING = ("sweep", "plot", "continue", "tongue", "hysteresis", "basin", "animate", "optimize",
           "pareto")

#: The longest error line; a longer message is cut there, whole with ``-v``.
MESSAGE_LENGTH = 200


class Failed(RuntimeError):
    """A command that computed its result, and the result is a failure (a run that fell):
    printed, then exit status 1."""


def _params(args):
    """The one parameter builder: Table 1 with every --set."""
    return Params(**dict(args.set))


def _gait(args):
    """The --n:--m gait of --set; an autonomous drive's gait has n steps of a free period,
    so an --m it would ignore is refused."""
    params = _params(args)
    if params.drive in AUTONOMOUS and args.m != 1:
        raise ValueError(f"--m = {args.m}: the {params.drive} drive is autonomous: its gait "
                         "is n steps of a free period, not n:m; give --n only")
    return find_gait(params, args.n, args.m)


def _message(args, text):
    if not args.quiet:
        print(text, file=sys.stderr, flush=True)


def _result(args, text, document):
    """The result: ``text`` on stdout, or ``document`` as JSON on stdout and ``text`` as a
    message with ``--json``."""
    if args.json:
        _message(args, text)
        print(jsonable.dumps(document), flush=True)
    else:
        print(text, flush=True)


def _command_line(args):
    return shlex.join(["crw", *args.argv])


def cmd_sweep(args):
    jobs = [procedures.configure(name, args.set, args.masses, start=args.start, stop=args.stop,
                                 step=args.step, t_transient=args.transient, n_steps=args.steps)
            for name in args.procedures]
    with scheduler(args.scheduler, args.connect_timeout) as executor:
        for line in pipeline.sweep_and_report(
                jobs, args.out, rtol=args.rtol, workers=args.workers, executor=executor,
                progress=not args.quiet, set_aside_stale=args.set_aside_stale,
                figures=not args.no_figures, pdf=args.pdf, psi=args.psi):
            print(line, flush=True)


def cmd_export(args):
    out = args.output or args.store.with_suffix(".csv")
    if results.is_result(args.store):
        saved = results.load(args.store, verify="full")
        rows = results.write_result_csv(saved, args.store, out, command=_command_line(args))
        stale = saved.code_version != results.STORE_VERSION
    else:
        with Store(args.store, verify="full") as store:
            rows = write_csv(store, out, command=_command_line(args))
            stale = store.stale
    if stale:
        _message(args, f"note: {args.store} was made by another code version (stale in "
                 f"{out}.json)")
    print(f"{rows} rows written to {out} (units and provenance in {out}.json)")


def cmd_plot(args):
    from ..plot.paper import draw_everything
    stores = [f"{name}.sqlite" for name in procedures.PROCEDURES]
    if not args.out.is_dir():
        raise FileNotFoundError(f"--out = {str(args.out)!r}: no such folder; run `crw sweep "
                                "--out` first")
    if not any((args.out / name).is_file() for name in stores):
        raise FileNotFoundError(f"--out = {str(args.out)!r}: holds no store "
                                f"({', '.join(stores)}); run `crw sweep --out` first")
    drawn = draw_everything(args.out, args.pdf, psi=args.psi)
    print(f"figures: {', '.join(drawn) or 'none changed'} in {args.out}")


def cmd_simulate(args):
    run = simulate(_params(args), args.t_end, rtol=args.rtol, atol=args.rtol)
    document = jsonable.run(run, None if args.json_steps else args.last)
    _saved(args, reports.run_report(run, args.last), document, lambda: results.save_run(
        run, args.out / f"{results.run_stem(run.params)}.sqlite", args.t_end))
    if not run.success:
        raise Failed(f"the run failed: {run.status} at t = {run.t_final:.6g} s")


def cmd_orbit(args):
    g = _gait(args)
    _saved(args, reports.gait_report(g), jsonable.gait(g), lambda: results.save_gait(
        g, args.out / f"{results.gait_stem(g)}.sqlite"))


def _saved(args, text, document, save):
    """The result of a command that saves only with --out: ``save()`` then, the file
    named in the text and the document."""
    if args.out is None:
        _result(args, text, document)
        return
    data = save()
    _result(args, f"{text}\nwritten to {data}", {**document, "file": str(data)})


def _checked(args, paths):
    """Refuse, before any work, each of ``paths`` in --out (and with --pdf the PDF beside
    a PNG) that writing could destroy: a store or a folder of its name (an earlier saved
    result is replaced; a folder yet to be made holds nothing to destroy)."""
    paths = list(paths)
    every = paths + [p.with_suffix(".pdf") for p in paths if p.suffix == ".png"] * args.pdf
    for path in every if args.out.exists() else ():
        check_output(path, name="--out", replaces_sqlite=results.is_result(path))
    return paths


def _published(args):
    """The staging folder of a command's files in --out, moved in as one unit
    (files.published_together): never the new data beside the old figure."""
    return published_together(args.out, replaces_sqlite=results.is_result)


def cmd_continue(args):
    from ..plot.paper import branch_figure, branch_stem
    g = _gait(args)
    value = getattr(g.params, args.parameter)
    _checked(args, [args.out / f"{branch_stem(args.parameter, g.params, g.n, g.m, value)}"
                    ".sqlite", args.out / f"{branch_stem(args.parameter, g.params, g.n, g.m)}.png"])
    done = continuation.continue_with_doublings(g, args.parameter, stop=args.stop,
                                                max_points=args.max_points, depth=args.switch,
                                                progress=not args.quiet)
    text, branches = [], []
    with _published(args) as stage:
        for item in done:
            name = branch_stem(args.parameter, g.params, item.start.n, item.start.m,
                               getattr(item.start.params, args.parameter)) + ".sqlite"
            continuation.save_branch(item.branch, g.params, stage / name)
            text.append(reports.branch_report(item, args.out / name))
            branches.append(jsonable.branch(item, args.out / name))
        figure = args.out / branch_figure([item.branch for item in done], g, args.parameter,
                                          stage, args.pdf, sweep_folder=args.out).name
    _result(args, "\n".join([*text, f"figure: {figure}"]),
            {"branches": branches, "figure": str(figure)})


def _data_and_figure(args, stem):
    """A command's saved result and figure, OUT/STEM.sqlite and OUT/STEM.png, each refused
    before any work if writing it could destroy data."""
    return _checked(args, [args.out / f"{stem}.sqlite", args.out / f"{stem}.png"])


def cmd_tongue(args):
    from ..plot.paper import tongue_figure, tongue_stem
    tongues.checked(_params(args), args.second, args.range, args.f_c_range, args.grid)
    g = _gait(args)
    data, figure = _data_and_figure(args, tongue_stem(g, args.second))
    t = tongues.tongue(g, args.second, args.range, f_c_range=args.f_c_range, grid=args.grid,
                       max_points=args.max_points, progress=not args.quiet)
    with _published(args) as stage:
        tongues.save_tongue(t, stage / data.name)
        tongue_figure(t, stage, args.pdf)
    _result(args, f"{reports.tongue_report(t)}\nwritten to {data} and {figure}",
            {**jsonable.tongue(t), "file": str(data), "figure": str(figure)})


def cmd_hysteresis(args):
    from ..plot.paper import hysteresis_figure, hysteresis_stem
    p = _params(args)
    data, figure = _data_and_figure(args, hysteresis_stem(p, args.parameter))
    up, down = hysteresis.hysteresis(p, args.parameter, *args.range, args.step,
                                     t_transient=args.transient)
    with _published(args) as stage:
        hysteresis.save_hysteresis(up, down, p, args.parameter, stage / data.name)
        hysteresis_figure(up, down, p, args.parameter, stage, args.pdf)
    _result(args, f"{reports.hysteresis_report(up, down, args.parameter)}\nwritten to {data} "
            f"and {figure}", {**jsonable.hysteresis(up, down, args.parameter),
                              "file": str(data), "figure": str(figure)})


def cmd_basin(args):
    from ..plot.paper import basin_figure, basin_stem
    p = _params(args)
    data, figure = _data_and_figure(args, basin_stem(p))
    with scheduler(args.scheduler, args.connect_timeout) as executor:
        b = basins.basin_over(p, args.theta1_d, args.grid, t_transient=args.transient,
                              n_steps=args.steps, workers=args.workers, executor=executor,
                              progress=not args.quiet)
    with _published(args) as stage:
        basins.save_basin(b, stage / data.name)
        basin_figure(b, stage, args.pdf)
    _result(args, f"{reports.basin_report(b)}; written to {data} and {figure}",
            {**jsonable.basin(b), "file": str(data), "figure": str(figure)})


def cmd_report(args):
    from ..report.findings import find_answers, write_report
    _, left_out = find_answers(args.doc, args.answers)
    print(f"written: {write_report(args.out, args.doc, args.answers)}")
    if left_out:
        print(left_out)


def cmd_questions(args):
    from ..design import answers, questions
    from ..plot.answers import draw
    check_output(args.answers, name="answers")
    files.check_writable(args.answers.parent, "answers")     # minutes of work come first

    def told(number, seconds):
        if not args.quiet:
            print(f"question {number}: {seconds:.1f} s", file=sys.stderr, flush=True)
    # The questions not asked keep their earlier answers where the same code computed them.
    earlier = answers.load_answers(args.answers) if args.answers.is_file() else None
    keep = {} if earlier is None or answers.is_stale(earlier) else earlier
    found = answers.answers(args.questions or tuple(questions.QUESTIONS),
                            workers=args.workers, progress=told)
    found = {**keep, **found, "tables": {**keep.get("tables", {}), **found["tables"]}}
    print(f"written: {answers.save_answers(found, args.answers)}")
    # the figures of the answers, beside them
    print(f"drawn: {', '.join(map(str, draw(found, args.answers.parent)))}")


def cmd_animate(args):
    from ..plot import animate
    params, t_end, shown, stem = animate.request(args.case, args.set, args.t_end, args.shown)
    animate.checked(t_end, shown, args.fps, args.speed, args.dpi, args.snapshots)
    _checked(args, [args.out / name for name in (f"{stem}.gif", f"{stem}.mp4",
                                                 f"{stem}_strip.png")])
    files = animate.animate(params, t_end, args.out, stem=stem, shown=shown, fps=args.fps,
                            speed=args.speed, dpi=args.dpi, snapshots=args.snapshots,
                            pdf=args.pdf)
    print(f"written: {', '.join(map(str, files))}")


def _limits(args):
    """The constraints of --rho, --lambda2-margin, --u-max, --rail, --speed-min, --cost-max
    (those given)."""
    return {f.name: getattr(args, f.name) for f in fields(optimizer.Constraints)
            if getattr(args, f.name, None) is not None}


def _design(args):
    """The arguments of optimizer.optimize and front.pareto from the options; --gait N:M of
    an autonomous drive is its N-step gait (M it would ignore is refused)."""
    base, gait = _params(args), args.gait
    if base.drive in AUTONOMOUS and isinstance(gait, tuple):
        if gait[1] != 1:
            raise ValueError(f"--gait = {gait[0]}:{gait[1]}: the {base.drive} drive is "
                             f"autonomous: its gait is N steps of a free period; give --gait N")
        gait = gait[0]
    return {"constraints": _limits(args), "gait": gait, "base": base,
            "grid": args.grid if len(args.grid) > 1 else args.grid[0],
            "workers": args.workers, "progress": not args.quiet}


def _vary(args):
    """--vary as a dict, each parameter given once."""
    names = [name for name, _ in args.vary]
    for name in names:
        if names.count(name) > 1:
            raise ValueError(f"--vary: {name!r} is given {names.count(name)} times; give each "
                             "parameter once")
    return dict(args.vary)


def _outputs(args, stem):
    """The JSON, CSV and figure of a design command in --out, each refused before any work
    if writing it (or the CSV's sidecar, or the figure's PDF) could destroy data (a folder
    yet to be made holds nothing to destroy)."""
    paths = {kind: args.out / f"{stem}.{kind}" for kind in ("json", "csv", "png")}
    _checked(args, [*paths.values(), sidecar_path(paths["csv"])])
    return paths


def _written(args, paths, document, write_csv, figure, text):
    """Write the design command's files (``_outputs``) as one unit (files.published_together:
    never the new JSON beside the old figure) and print the result."""
    with _published(args) as stage:
        export.write_json(stage / paths["json"].name, document)
        write_csv(stage / paths["csv"].name)
        figure(stage / paths["png"].name, pdf=args.pdf)
    _result(args, f"{text}\nwritten to {paths['json']}, {paths['csv']} and {paths['png']}",
            {**document, "files": {k: str(v) for k, v in paths.items()}})


def cmd_optimize(args):
    from ..plot.design import optimum_figure
    drive = _params(args).drive
    if args.startup and drive in AUTONOMOUS:         # startup() would refuse it after the work
        raise ValueError(f"--startup: the {drive} drive is autonomous: it has no forcing to "
                         "ramp; start it from Eq (27) at its own parameters")
    vary = _vary(args)
    paths = _outputs(args, export.stem("optimum", args.objective, vary))
    start = export.stem("startup", args.objective, vary)
    _checked(args, [args.out / f"{start}.json", args.out / f"{start}.png"] * args.startup)
    with scheduler(args.scheduler, args.connect_timeout) as executor:
        o = optimizer.optimize(args.objective, vary, executor=executor, **_design(args))
    _written(args, paths, export.optimum_document(o),
             lambda path: export.write_optimum_csv(path, o, _command_line(args)),
             lambda path, pdf: optimum_figure(o, path, pdf=pdf),
             export.optimum_report(o))
    if args.startup:
        _startup(args, o, start)


def _startup(args, o, stem):
    """The start-up schedule of the optimum ``o``, its run checked, as OUT/STEM.json and
    .png."""
    from ..design.startup import startup
    from ..plot.design import startup_figure
    schedule = startup(o)
    runs = schedule.simulate()
    settled = schedule.settled(runs) if runs[-1].status == "walking" else None
    path = args.out / f"{stem}.json"
    with _published(args) as stage:
        export.write_json(stage / path.name, {**schedule.record(), "settled_distance": settled})
        startup_figure(schedule, runs, stage / f"{stem}.png", pdf=args.pdf)
    where = "not reached" if settled is None else f"ends {settled:.2g} from the gait"
    _message(args, f"start-up: {len(schedule.params)} stages, {sum(schedule.durations):.0f} "
             f"s, {where}; written to {path} and {path.with_suffix('.png')}")


def cmd_pareto(args):
    from ..plot.design import front_figure
    vary = _vary(args)
    paths = _outputs(args, export.stem("pareto", None, vary))
    with scheduler(args.scheduler, args.connect_timeout) as executor:
        front = pareto(vary, speeds=args.speeds, executor=executor, **_design(args))
    _written(args, paths, export.front_document(front),
             lambda path: export.write_front_csv(path, front, _command_line(args)),
             lambda path, pdf: front_figure(front, path, pdf=pdf),
             export.front_report(front))


COMMANDS = {"sweep": cmd_sweep, "export": cmd_export, "plot": cmd_plot, "orbit": cmd_orbit,
            "continue": cmd_continue, "tongue": cmd_tongue, "hysteresis": cmd_hysteresis,
            "basin": cmd_basin, "simulate": cmd_simulate, "animate": cmd_animate,
            "report": cmd_report, "optimize": cmd_optimize, "pareto": cmd_pareto,
            "questions": cmd_questions}


#: The failures a user can meet, each one line and exit status 1.
EXPECTED = (ValueError, OSError, StoreError, GaitError, SchedulerError, OutputError, Failed)


def _line(command, error, verbose):
    """The one line of an expected failure, cut to MESSAGE_LENGTH unless ``verbose``."""
    text = f"crw {command}: {error}".replace("\n", " ")
    if verbose or len(text) <= MESSAGE_LENGTH:
        return text
    tail = "... (-v: the whole message)"
    return text[:MESSAGE_LENGTH - len(tail)].rstrip() + tail


def main(argv=None) -> int:
    """Run the `crw` command ``argv`` (default sys.argv[1:]); returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse(argv)
    args.argv = argv            # the command line, for the provenance of what is written
    if args.command in DRAWING:
        # Agg, read when matplotlib is first imported: when a figure is drawn, not before.
        os.environ["MPLBACKEND"] = "Agg"
        if "matplotlib" in sys.modules:
            sys.modules["matplotlib"].use("Agg")
    try:
        options.check(args)
        COMMANDS[args.command](args)
    except BrokenPipeError:
        # The reader of stdout left (`crw sweep | head`): stop quietly, as a pipe would.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except KeyboardInterrupt:
        print(f"crw {args.command}: interrupted", file=sys.stderr)
        return 130
    except EXPECTED as e:
        if args.verbose:
            traceback.print_exc()
        print(_line(args.command, e, args.verbose), file=sys.stderr)
        return 1
    except Exception:           # noqa: BLE001 - anything else is a bug: say so, with its trace
        traceback.print_exc()
        print(f"crw {args.command}: this is a bug in crw-sym; please report it with the "
              "command line and the traceback above", file=sys.stderr)
        return 1
    return 0
