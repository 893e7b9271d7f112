"""The `crw` command line: sweep, export, plot, simulate."""
import argparse
import sys
import time
from dataclasses import fields, replace
from pathlib import Path

from .params import Params

PARAM_NAMES = tuple(f.name for f in fields(Params))

#: Every figure drawn from the stores: (procedure, drawing function name, file, title).
STORE_FIGURES = (
    ("A", "frequency", "fig6_fw_vs_fc", "Fig 6: $f_w$ against $f_c$ (procedure A)"),
    ("A", "phase", "fig7_psi_vs_fc", r"Fig 7: $\psi$ against $f_c$ (procedure A)"),
    ("A", "failures", "fig9_failures_vs_fc", "Fig 9: cause of unsteady gait (procedure A)"),
    ("A", "speed", "speed_vs_fc", "walking speed against $f_c$ (procedure A)"),
    ("B", "frequency", "fig10_fw_vs_phi", r"Fig 10: $f_w$ against $\phi$ (procedure B)"),
    ("B", "phase", "fig11_psi_vs_phi", r"Fig 11: $\psi$ against $\phi$ (procedure B)"),
    ("B", "failures", "failures_vs_phi", r"cause of unsteady gait against $\phi$ (procedure B)"),
    ("P", "speed", "fig13_prototype_speed",
     "prototype (Table 2, 3.9 deg): simulated walking speed, cf. Fig 13"),
)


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


def _add_set(parser):
    parser.add_argument("--set", type=_assignment, action="append", default=[],
                        metavar="NAME=VALUE",
                        help=f"override a parameter ({', '.join(PARAM_NAMES)})")


def _add_gait(parser):
    parser.add_argument("--n", type=_positive_int, default=1, help="steps per period (1)")
    parser.add_argument("--m", type=_positive_int, default=1, help="forcing periods (1)")


def _add_out(parser):
    parser.add_argument("--out", type=Path, default=Path("out"),
                        help="output folder (default out)")
    parser.add_argument("--pdf", action="store_true", help="also write every figure as PDF")


def _parser():
    ap = argparse.ArgumentParser(prog="crw", description=(
        "Combined rimless wheel with an active wobbling mass: the paper's gait sweeps "
        "(procedures A, B and the prototype P), their stores, CSV and figures."))
    sub = ap.add_subparsers(dest="command", required=True)

    sw = sub.add_parser("sweep", help="run procedures into stores, export CSV, draw figures",
                        description="Run procedures A (f_c), B (phi) and P (the prototype) "
                        "for every m_c, resuming whatever the stores in --out already hold.")
    sw.add_argument("--procedures", nargs="+", default=["A", "B", "P"], metavar="NAME",
                    help="procedures to run: A, B, P (default: all three)")
    sw.add_argument("--masses", nargs="+", type=float, metavar="M_C",
                    help="wobbling masses [kg] (default: 0.1 0.5 1.0 2.0 for A and B; "
                    "1.508 for P)")
    _add_out(sw)
    sw.add_argument("--start", type=float, help="first value of the varied parameter")
    sw.add_argument("--stop", type=float, help="last value of the varied parameter")
    sw.add_argument("--step", type=float, help="grid step of the varied parameter")
    sw.add_argument("--transient", type=float, help="seconds before recording (default 100)")
    sw.add_argument("--steps", type=_positive_int, help="recorded steps per run (default 20)")
    _add_set(sw)
    sw.add_argument("--rtol", type=float, default=1e-9, help="integrator tolerance (1e-9)")
    sw.add_argument("--workers", type=_positive_int, help="threads (default: every core)")
    sw.add_argument("--scheduler", metavar="ADDRESS",
                    help="a dask.distributed scheduler to run on (pip install 'crw-sym[dask]')")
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

    ob = sub.add_parser("orbit", help="find an n:m gait by Newton's method; its multipliers",
                        description="An n:m entrained gait (n steps in m forcing periods) as "
                        "a fixed point of the return map, seeded by a simulation from Eq (27).")
    _add_set(ob)
    _add_gait(ob)

    co = sub.add_parser("continue", help="continue a gait in one parameter: folds, "
                        "period doublings, tori", description="Pseudo-arclength "
                        "continuation of the n:m gait found as by `crw orbit`.")
    _add_set(co)
    _add_gait(co)
    co.add_argument("--parameter", default="f_c", choices=("f_c", "phi", "m_c", "A_m"))
    co.add_argument("--stop", type=float, required=True, help="value to continue towards")
    co.add_argument("--max-points", type=_positive_int, default=200)
    co.add_argument("--switch", type=int, default=0, metavar="DEPTH",
                    help="at each period doubling, switch to the doubled gait and continue "
                    "it, DEPTH doublings deep (0)")
    _add_out(co)

    to = sub.add_parser("tongue", help="edges of n:m entrainment in (f_c, phi) or (f_c, A_m)",
                        description="Finds the n:m gait, continues it in f_c to its folds, "
                        "follows each fold in two parameters, and draws the curves over a "
                        "brute-force grid.")
    _add_set(to)
    _add_gait(to)
    to.add_argument("--second", default="phi", choices=("phi", "A_m"))
    to.add_argument("--range", type=float, nargs=2, required=True, metavar=("LO", "HI"),
                    help="range of the second parameter")
    to.add_argument("--f-c-range", type=float, nargs=2, default=[0.5, 3.5], metavar=("LO", "HI"))
    to.add_argument("--grid", type=_positive_int, nargs=2, default=[31, 21],
                    metavar=("N_F_C", "N_SECOND"), help="brute-force grid (31 21)")
    to.add_argument("--max-points", type=_positive_int, default=200)
    _add_out(to)

    hy = sub.add_parser("hysteresis", help="quasi-static sweep up and down, the state carried "
                        "from value to value", description="Each value starts from the last "
                        "impact of the previous one; the two passes differ where attractors "
                        "coexist.")
    _add_set(hy)
    hy.add_argument("--parameter", default="f_c", choices=("f_c", "phi", "A_m", "m_c"))
    hy.add_argument("--range", type=float, nargs=2, required=True, metavar=("LO", "HI"))
    hy.add_argument("--step", type=float, default=0.05)
    hy.add_argument("--transient", type=float, default=30.0, help="seconds per value (30)")
    _add_out(hy)

    ba = sub.add_parser("basin", help="basin of attraction over theta1_d(0) and the forcing "
                        "phase", description="Runs from a grid of starts (the impact posture, "
                        "the mass on L_d), each labelled by where it ends.")
    _add_set(ba)
    ba.add_argument("--theta1-d", type=float, nargs=2, default=[2.0, 6.0], metavar=("LO", "HI"),
                    help="range of theta1_d(0) [rad/s] (2 6)")
    ba.add_argument("--grid", type=_positive_int, nargs=2, default=[60, 60],
                    metavar=("N_THETA", "N_PHASE"), help="grid size (60 60)")
    ba.add_argument("--transient", type=float, default=100.0)
    ba.add_argument("--steps", type=_positive_int, default=20)
    ba.add_argument("--workers", type=_positive_int)
    ba.add_argument("--scheduler", metavar="ADDRESS",
                    help="a dask.distributed scheduler to run on (pip install dask distributed)")
    _add_out(ba)

    si = sub.add_parser("simulate", help="one run: status, steps and entrainment")
    _add_set(si)
    si.add_argument("--t-end", type=float, default=20.0, help="seconds to simulate (20)")
    si.add_argument("--last", type=_positive_int, default=5, help="steps to print (5)")
    si.add_argument("--rtol", type=float, default=1e-10)
    return ap


def _procedure_and_base(name, args):
    from .procedures import DEFAULT_BASE, DEFAULT_MASSES, procedure
    proc = procedure(name)
    grid = {k: v for k, v in (("start", args.start), ("stop", args.stop), ("step", args.step),
                              ("t_transient", args.transient), ("n_steps", args.steps))
            if v is not None}
    fixed, base = dict(proc.fixed), {}
    for key, value in args.set:
        if key in (proc.varied, "m_c"):
            raise SystemExit(f"crw sweep: --set {key}=...: {key} is swept by procedure {name}"
                             + (" (use --masses)" if key == "m_c" else
                                " (use --start/--stop/--step)"))
        (fixed if key in fixed else base)[key] = value
    proc = procedure(name, fixed=fixed, **grid)
    return proc, replace(DEFAULT_BASE[name], **base), args.masses or DEFAULT_MASSES[name]


def draw_store_figures(out, pdf, procedures=None):
    """Every figure of STORE_FIGURES whose store exists in ``out``; returns the files."""
    from . import gait_figures
    from .store import Store
    written = []
    for name, kind, file, title in STORE_FIGURES:
        path = out / f"{name}.sqlite"
        if (procedures and name not in procedures) or not path.is_file():
            continue
        with Store(path) as store:
            getattr(gait_figures, kind)(store, out / f"{file}.png", title=title, pdf=pdf)
        written.append(f"{file}.png")
    return written


def _set_aside_if_stale(path):
    """Rename the store at ``path`` (and its WAL files) aside if another code version
    made it; nothing in it is changed."""
    from .store import Store
    from .sweep import STORE_VERSION
    if not path.is_file():
        return
    with Store(path) as store:
        version = store.code_version
    if version == STORE_VERSION:
        return
    aside = path.with_name(f"{path.stem}.{version}.sqlite")
    for suffix in ("", "-wal", "-shm"):
        old = path.with_name(path.name + suffix)
        if old.exists():
            old.rename(aside.with_name(aside.name + suffix))
    print(f"{path} was made by code version {version}: set aside as {aside}")


def cmd_sweep(args):
    from .export import write_csv
    from .figures import draw_all
    from .procedures import ProcedureError
    from .store import StoreError
    from .summary import format_summary, mass_summary
    from .sweep import run_sweep
    grid_given = any(v is not None for v in (args.start, args.stop, args.step))
    if grid_given and len(args.procedures) != 1:
        raise SystemExit("crw sweep: --start/--stop/--step need exactly one procedure "
                         f"(got --procedures {' '.join(args.procedures)})")
    t0 = time.perf_counter()
    client, executor = _executor(args.scheduler)
    try:
        jobs = [(n, *_procedure_and_base(n, args)) for n in args.procedures]
        for name, proc, base, masses in jobs:
            path = args.out / f"{name}.sqlite"
            if args.set_aside_stale:
                _set_aside_if_stale(path)
            computed = run_sweep(proc, path, masses=masses, base=base, rtol=args.rtol,
                                 workers=args.workers, executor=executor,
                                 progress=not args.quiet)
            from .store import Store
            with Store(path) as store:
                rows = write_csv(store, args.out / f"{name}.csv")
                runs, steps = store.runs(), store.steps()
            print(f"procedure {name}: {computed} runs computed, {len(runs)} in {path}, "
                  f"{rows} rows in {args.out / f'{name}.csv'}")
            for m_c in masses:
                print(format_summary(name, proc.varied, mass_summary(runs, steps, m_c)))
    except (ProcedureError, StoreError, ValueError) as e:
        raise SystemExit(f"crw sweep: {e}") from None
    finally:
        if client:
            client.close()
    t_sweep = time.perf_counter() - t0
    if not args.no_figures:
        files = draw_store_figures(args.out, args.pdf, args.procedures) + draw_all(args.out)
        print(f"figures: {', '.join(files)} in {args.out}")
    print(f"sweep {t_sweep:.1f} s, with figures {time.perf_counter() - t0:.1f} s")


def cmd_export(args):
    from .export import write_csv
    from .store import Store, StoreError
    try:
        with Store(args.store) as store:
            out = args.output or args.store.with_suffix(".csv")
            print(f"{write_csv(store, out)} rows written to {out}")
    except StoreError as e:
        raise SystemExit(f"crw export: {e}") from None


def cmd_plot(args):
    from .figures import draw_all
    if not args.out.is_dir():
        raise SystemExit(f"crw plot: --out {args.out}: no such folder (run `crw sweep` first)")
    files = draw_store_figures(args.out, args.pdf) + draw_all(args.out)
    print(f"figures: {', '.join(files)} in {args.out}")


def cmd_simulate(args):
    from .descriptors import classify, describe
    from .simulate import simulate
    try:
        params = Params(**dict(args.set))
        run = simulate(params, args.t_end, rtol=args.rtol, atol=args.rtol)
    except ValueError as e:
        raise SystemExit(f"crw simulate: {e}") from None
    d = describe(run)
    print(f"{params}\nstatus: {run.status} at t = {run.t_final:.6f} s after {len(run.steps)} "
          f"steps; entrainment of the last 20: {classify(d['t_impact'][-20:], params.f_c).kind}")
    print(f"{'t_impact':>12} {'T':>9} {'f_w':>7} {'psi_1':>8} {'psi_2':>8} {'speed':>7} "
          f"{'lambda2_min':>11}")
    for k in range(max(0, len(run.steps) - args.last), len(run.steps)):
        print(f"{d['t_impact'][k]:12.6f} {d['T'][k]:9.6f} {d['f_w'][k]:7.4f} "
              f"{d['psi_1'][k]:8.4f} {d['psi_2'][k]:8.4f} {d['speed'][k]:7.4f} "
              f"{d['lambda2_min'][k]:11.4f}")


def _gait(args, command):
    from .orbits import GaitError, find_gait
    try:
        return find_gait(Params(**dict(args.set)), args.n, args.m)
    except (GaitError, ValueError) as e:
        raise SystemExit(f"crw {command}: {e}") from None


def _multipliers(mu):
    return ", ".join(f"{c.real:+.6f}{c.imag:+.6f}j (|mu| {abs(c):.6f})" for c in mu)


def cmd_orbit(args):
    g = _gait(args, "orbit")
    print(f"{g.params}\n{g.n}:{g.m} gait, Newton |F| {', '.join(f'{r:.1e}' for r in g.residuals)}")
    print(f"z = (L_c, theta1_d, L_c_d, t) = ({', '.join(f'{v:.12g}' for v in g.z)})")
    print(f"period {g.period:.9f} s, f_w {g.f_w:.6f} Hz, speed {g.speed:.6f} m/s, "
          f"psi {', '.join(f'{v:.6f}' for v in g.psi())} rad")
    print(f"Floquet multipliers: {_multipliers(g.multipliers)}")
    print("stable" if g.stable else "unstable")


def cmd_continue(args):
    from .continuation import continue_gait, save_branch, switch_at_period_doubling
    from .gait_figures import bifurcation
    from .orbits import GaitError
    from .progress import Progress
    from .store import Store
    g = _gait(args, "continue")
    todo, branches, switched = [(g, 0)], [], set()
    while todo:
        gait, depth = todo.pop(0)
        bar = Progress(args.max_points, f"{gait.n}:{gait.m} gait in {args.parameter}",
                       unit="points")
        branch = continue_gait(gait, args.parameter, stop=args.stop,
                               max_points=args.max_points, progress=bar)
        if bar.done < bar.total:
            bar.update(bar.total - bar.done)
        branches.append(branch)
        name = (f"branch_{args.parameter}_{gait.n}to{gait.m}_mc{g.params.m_c:g}"
                f"_from{getattr(gait.params, args.parameter):.6g}")
        save_branch(branch, g.params, args.out / f"{name}.sqlite")
        print(f"{gait.n}:{gait.m}: {len(branch.points)} points, "
              f"{sum(q.stable for q in branch.points)} stable; written to "
              f"{args.out / name}.sqlite")
        for q in branch.bifurcations():
            print(f"  {q.kind} at {args.parameter} = {q.value:.9f}: "
                  f"{_multipliers(q.multipliers)}")
            key = (gait.n, round(q.value, 6))
            if q.kind == "period_doubling" and depth < args.switch and key not in switched:
                switched.add(key)
                try:
                    todo.append((switch_at_period_doubling(q, g.params, args.parameter,
                                                           gait.n, gait.m), depth + 1))
                except GaitError as e:
                    print(f"  no branch switch: {e}")
    name = f"branch_{args.parameter}_{g.n}to{g.m}_mc{g.params.m_c:g}"
    sweep_path = args.out / "A.sqlite"
    sweep = Store(sweep_path) if args.parameter == "f_c" and sweep_path.is_file() else None
    bifurcation(branches, g.params, args.out / f"{name}.png", sweep=sweep, pdf=args.pdf,
                title=f"{g.n}:{g.m} gait continued in {args.parameter} "
                      f"($m_c$ = {g.params.m_c:g} kg, $\\phi$ = {g.params.phi:g})")
    if sweep:
        sweep.close()
    print(f"figure: {args.out / name}.png")


def _executor(address):
    """A dask.distributed client and its executor for ``address``; (None, None) for
    the local threads."""
    if not address:
        return None, None
    try:
        from dask.distributed import Client
    except ImportError:
        raise SystemExit("crw: --scheduler needs dask.distributed: "
                         "pip install 'crw-sym[dask]'") from None
    client = Client(address)
    return client, client.get_executor()


def cmd_tongue(args):
    import numpy as np
    from .continuation import continue_gait
    from .gait_figures import tongue_map
    from .tongues import brute_force, follow_fold
    from .progress import Progress
    g = _gait(args, "tongue")
    lo, hi = args.range
    bar = Progress(args.max_points, f"{g.n}:{g.m} gait in f_c", unit="points")
    branch = continue_gait(g, "f_c", stop=args.f_c_range[1], max_points=args.max_points,
                           progress=bar)
    bar.update(bar.total - bar.done)
    folds = [q for q in branch.points if q.kind == "fold"]
    if not folds:
        raise SystemExit(f"crw tongue: no fold on the {g.n}:{g.m} branch from f_c = "
                         f"{g.params.f_c}: {branch.points[-1].kind}")
    curves = []
    for k, q in enumerate(folds):
        bar = Progress(2 * args.max_points, f"fold {k} in (f_c, {args.second})", unit="points")
        try:
            curves.append(follow_fold(q, g.params, args.second, (lo, hi), n=g.n, m=g.m,
                                      max_points=args.max_points, progress=bar))
        except ValueError as e:
            raise SystemExit(f"crw tongue: {e}") from None
        bar.update(bar.total - bar.done)
    f_c = np.linspace(*args.f_c_range, args.grid[0])
    q = np.linspace(lo, hi, args.grid[1])
    labels = brute_force(g.params, args.second, f_c, q,
                         progress=Progress(f_c.size * q.size, "brute-force grid"))
    name = f"tongue_{g.n}to{g.m}_{args.second}_mc{g.params.m_c:g}"
    args.out.mkdir(parents=True, exist_ok=True)
    np.savez(args.out / f"{name}.npz", f_c=f_c, q=q, labels=labels,
             **{f"fold{k}_{axis}": np.array(getattr(c, axis)) for k, c in enumerate(curves)
                for axis in ("f_c", "q")})
    tongue_map(curves, labels, f_c, q, args.second, args.out / f"{name}.png", pdf=args.pdf,
               title=f"{g.n}:{g.m} entrainment, $m_c$ = {g.params.m_c:g} kg")
    for k, c in enumerate(curves):
        print(f"fold curve {k}: {len(c.f_c)} points, {args.second} in [{min(c.q):.5g}, "
              f"{max(c.q):.5g}], f_c in [{min(c.f_c):.5g}, {max(c.f_c):.5g}]")
    print(f"written to {args.out / name}.npz and .png")


def cmd_hysteresis(args):
    from .gait_figures import hysteresis_map
    from .hysteresis import hysteresis
    lo, hi = args.range
    try:
        up, down = hysteresis(Params(**dict(args.set)), args.parameter, lo, hi, args.step,
                              t_transient=args.transient)
    except ValueError as e:
        raise SystemExit(f"crw hysteresis: {e}") from None
    p = Params(**dict(args.set))
    name = f"hysteresis_{args.parameter}_mc{p.m_c:g}"
    args.out.mkdir(parents=True, exist_ok=True)
    hysteresis_map(up, down, args.parameter, args.out / f"{name}.png", pdf=args.pdf,
                   title=f"quasi-static sweep in {args.parameter}, $m_c$ = {p.m_c:g} kg")
    by_value = dict(zip(down.values, down.labels))
    for v, a in zip(up.values, up.labels):
        b = by_value[v]
        print(f"{args.parameter} = {v:g}: up {a}, down {b}" + ("   <- differs" if a != b else ""))
    print(f"figure: {args.out / name}.png")


def cmd_basin(args):
    import numpy as np
    from .basins import basin
    from .gait_figures import basin_map
    try:
        params = Params(**dict(args.set))
    except ValueError as e:
        raise SystemExit(f"crw basin: {e}") from None
    lo, hi = args.theta1_d
    if not 0 < lo <= hi:
        raise SystemExit(f"crw basin: --theta1-d {lo} {hi}: must satisfy 0 < LO <= HI")
    client, executor = _executor(args.scheduler)
    try:
        b = basin(params, np.linspace(lo, hi, args.grid[0]),
                  np.linspace(0, 2 * np.pi, args.grid[1], endpoint=False),
                  t_transient=args.transient, n_steps=args.steps, workers=args.workers,
                  executor=executor)
    finally:
        if client:
            client.close()
    name = f"basin_fc{params.f_c:g}_mc{params.m_c:g}_phi{params.phi:g}"
    args.out.mkdir(parents=True, exist_ok=True)
    np.savez(args.out / f"{name}.npz", theta1_d=b.theta1_d, phase=b.phase, labels=b.labels,
             impact_phase=b.impact_phase)
    basin_map(b, args.out / f"{name}.png", pdf=args.pdf,
              title=f"basin at $f_c$ = {params.f_c:g} Hz, $m_c$ = {params.m_c:g} kg, "
                    f"$\\phi$ = {params.phi:g}")
    print(", ".join(f"{k}: {100 * v:.1f}%" for k, v in b.fractions().items())
          + f"; written to {args.out / name}.npz and .png")


def main(argv=None):
    args = _parser().parse_args(argv)
    {"sweep": cmd_sweep, "export": cmd_export, "plot": cmd_plot, "orbit": cmd_orbit,
     "continue": cmd_continue, "tongue": cmd_tongue, "hysteresis": cmd_hysteresis,
     "basin": cmd_basin, "simulate": cmd_simulate}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
