"""The `crw` command line: it only parses (crw_sym.cli.values reads the values as typed);
crw_sym.cli.commands wires, the modules do the work."""
import argparse
from pathlib import Path

from ..core.descriptors import MID_STANCE
from ..design import front, optimizer
from ..design.problem import OBJECTIVES
from ..gait import basins, continuation, hysteresis, tongues
from ..sweep import engine, procedures
from ..util.executors import CONNECT_TIMEOUT
from ..util.version import VERSION as __version__
from . import options, values
from .values import PARAM_NAMES


def _common():
    """The options every command has: -q, -v."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-q", "--quiet", action="store_true",
                        help="no progress bars and no messages on stderr (errors only)")
    common.add_argument("-v", "--verbose", action="store_true",
                        help="with a refusal, also its traceback (for reporting)")
    return common


def _command(sub, name, help, description=None, *, gait=False, pdf=True, json=False,
             folder=None):
    """A subcommand with -q/-v, --set and --out (by default out/``folder``); --n/--m with
    ``gait``, --pdf with ``pdf`` (it draws figures), --json with ``json``."""
    parser = sub.add_parser(name, help=help, description=description, parents=[_common()])
    _add_set(parser)
    if gait:
        _add_gait(parser)
    _add_out(parser, pdf, folder)
    if json:
        parser.add_argument("--json", action="store_true",
                            help="print the result as one JSON document on stdout (the "
                            "text goes to stderr)")
    return parser


def _add_set(parser):
    parser.add_argument("--set", type=values.assignment, action="append", default=[],
                        metavar="NAME=VALUE",
                        help=f"override a parameter ({', '.join(PARAM_NAMES)})")


def _add_gait(parser):
    parser.add_argument("--n", type=values.positive_int, default=1, help="steps per period (1)")
    parser.add_argument("--m", type=values.positive_int, default=1, help="forcing periods (1)")


def _add_executor(parser):
    parser.add_argument("--workers", type=values.positive_int,
                        help="threads to run on (default: every core)")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a dask.distributed scheduler to run on (pip install "
                        "'crw-sym[dask]'); it exchanges pickled data, which can run code: "
                        "use only a scheduler you trust")
    parser.add_argument("--connect-timeout", type=float, default=CONNECT_TIMEOUT,
                        metavar="SECONDS",
                        help="seconds to wait for the scheduler to answer (%(default)g)")


def _add_out(parser, pdf=True, folder=None):
    """--out: a folder the command always saves into (out, or out/``folder`` beside the
    sweep's stores) if it draws figures (``pdf``), else one it saves into only when given."""
    default = Path("out", *[folder] if folder else [])
    parser.add_argument("--out", type=Path, default=default if pdf else None,
                        help=f"output folder of the saved data and figures (default {default})"
                        if pdf else "save the result in this folder too (default: print only)")
    if pdf:
        parser.add_argument("--pdf", action="store_true",
                            help="also write every figure as PDF")


def _add_psi(parser):
    parser.add_argument("--psi", choices=sorted(MID_STANCE), default="vertical",
                        help="the reading of mid-stance t_w that Figs 7 and 11 draw psi with: "
                        "vertical (theta1 = 0, the body CoM highest: the paper's figures; "
                        "default) or floor (theta1 = phi, farthest from the floor: its text)")


def _add_design(parser):
    """The options of optimizer.optimize and front.pareto beside --set and --out."""
    parser.add_argument("--vary", type=values.interval, action="append", required=True,
                        metavar="NAME=LOW:HIGH",
                        help="a parameter to vary and its bounds (repeat for more)")
    parser.add_argument("--gait", type=values.gait_spec, default=(1, 1), metavar="N:M",
                        help="the tracking drive's n:m gait, or N steps of an autonomous "
                        "drive (1:1)")
    parser.add_argument("--grid", type=values.positive_int, nargs="+", default=[optimizer.GRID],
                        metavar="K", help="points of the coarse search per varied parameter, "
                        f"one for all or one each ({optimizer.GRID})")
    for option, what in (("rho", "largest Floquet multiplier modulus (default 1)"),
                         ("lambda2-margin", "least ground reaction lambda2 [N] (default 0)"),
                         ("u-max", "largest peak actuator force |u| [N] (default none; "
                          "--set u_max instead ends a run at that force)"),
                         ("rail", "largest travel of the wobbling mass, L_c max - min [m] "
                          "(default none)"),
                         ("speed-min", "least walking speed [m/s] (default none)"),
                         ("cost-max", "largest cost of transport (default none)"),
                         ("fold-margin", "least distance to the gait's fold, in shares of "
                          "the varied ranges (default 0: the gait exists)")):
        parser.add_argument(f"--{option}", type=float, metavar="VALUE",
                            help=f"constraint: the {what}")
    _add_executor(parser)


def _add_max_points(parser, what):
    parser.add_argument("--max-points", type=values.positive_int, default=continuation.MAX_POINTS,
                        help=f"points of {what} at most (%(default)s)")


def _parser():
    ap = argparse.ArgumentParser(prog="crw", description=(
        "Combined rimless wheel with an active wobbling mass: the paper's gait sweeps "
        "(procedures A, B and the prototype P), their stores, CSV and figures."))
    ap.add_argument("--version", action="version", version=f"crw {__version__}")
    sub = ap.add_subparsers(dest="command", required=True)
    a = procedures.PROCEDURES["A"]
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
    sw.add_argument("--steps", type=values.positive_int,
                    help=f"recorded steps per run (default {a.n_steps})")
    sw.add_argument("--rtol", type=float, default=engine.RTOL,
                    help="integrator tolerance (%(default)g)")
    _add_executor(sw)
    sw.add_argument("--no-figures", action="store_true", help="stores and CSV only")
    sw.add_argument("--set-aside-stale", action="store_true",
                    help="a store made by another code version is renamed aside "
                    "(NAME.<version>.sqlite) and the sweep starts afresh, instead of refusing")
    _add_psi(sw)

    ex = sub.add_parser("export", help="write a store as tidy CSV", parents=[_common()],
                        description="One row per recorded step; beside the CSV, CSV.json "
                        "holds the unit of every column, the fixed parameters, the code "
                        "version and the command.")
    ex.add_argument("store", type=Path, help="the store (a crw sweep's NAME.sqlite)")
    ex.add_argument("-o", "--output", type=Path,
                    help="the CSV to write (default: the store's path, .csv)")

    pl = sub.add_parser("plot", help="redraw every figure from the stores in a folder",
                        parents=[_common()])
    _add_out(pl)
    _add_psi(pl)

    rp = sub.add_parser("report", help="write docs/results.md from the stores in a folder",
                        parents=[_common()],
                        description="The paper's claims against the model and the tables "
                        "of procedures A, B and P, every number computed from the stores.")
    rp.add_argument("--out", type=Path, default=Path("out"),
                    help="the folder of the stores A, B, P.sqlite (default out)")
    rp.add_argument("--doc", type=Path, default=Path("docs") / "results.md",
                    help="the document to write (default docs/results.md)")
    rp.add_argument("--answers", type=Path, default=None,
                    help="the saved answers of `crw questions` to add as the design "
                    "section (default: questions.json beside --doc where it exists; "
                    "without it the design section is left out, and the report says so)")

    qu = sub.add_parser("questions", help="answer the five design questions",
                        parents=[_common()],
                        description="Each question (crw_sym.design.questions) answered by the "
                        "optimiser and the Pareto front with fixed settings; the tables "
                        "saved as JSON for `crw report --answers`.")
    qu.add_argument("questions", nargs="*", type=values.question, metavar="N",
                    help="the questions to answer, 1 to 5 (default all)")
    qu.add_argument("--answers", type=Path, default=Path("docs") / "questions.json",
                    help="the JSON file to write (default docs/questions.json)")
    qu.add_argument("--workers", type=values.positive_int, default=None,
                    help="threads to run on (default: every core)")

    an = _command(sub, "animate", "a run drawn to scale over time: GIF, MP4, "
                  "a still strip", "One of the paper's cases (--case), or Table 1 with --set.",
                  folder="films")
    an.add_argument("--case", help="1to1 (f_c = 3 Hz), 1to2 (the gait of Fig 8) or fall "
                    "(a failure point of Fig 9), before --set")
    an.add_argument("--t-end", type=float, help="end of the run [s] (the case's, or 10)")
    an.add_argument("--shown", type=float, help="seconds shown, up to the end (the case's)")
    an.add_argument("--fps", type=values.positive_int, default=25, help="frames per second (25)")
    an.add_argument("--speed", type=float, default=1.0, help="run seconds per film second (1)")
    an.add_argument("--dpi", type=values.positive_int, default=80, help="the film's dpi (80)")
    an.add_argument("--snapshots", type=values.positive_int, default=6, help="panels of the strip")

    _command(sub, "orbit", "find an n:m gait by Newton's method; its multipliers",
             "An n:m entrained gait (n steps in m forcing periods) as a fixed point of the "
             "return map, seeded by a simulation from Eq (27); with --out, saved as "
             "OUT/gait_....sqlite.", gait=True, pdf=False, json=True)

    co = _command(sub, "continue", "continue a gait in one parameter: folds, period doublings, "
                  "tori", "Pseudo-arclength continuation of the n:m gait found as by "
                  "`crw orbit`.", gait=True, json=True, folder="branches")
    co.add_argument("--parameter", default="f_c", choices=continuation.CONTINUABLE,
                    help="the parameter continued in (%(default)s)")
    co.add_argument("--stop", type=float, required=True,
                    help="value to continue towards (finite, in the parameter's unit)")
    _add_max_points(co, "each branch")
    co.add_argument("--switch", type=int, default=0, metavar="DEPTH",
                    help="at each period doubling, switch to the doubled gait and continue "
                    "it, DEPTH >= 0 doublings deep (0)")

    to = _command(sub, "tongue", "edges of n:m entrainment in (f_c, phi) or (f_c, A_m)",
                  "Finds the n:m gait, continues it in f_c to its folds, follows each fold in "
                  "two parameters, and draws the curves over a brute-force grid.", gait=True,
                  json=True, folder="tongues")
    to.add_argument("--second", default=tongues.SECOND[0], choices=tongues.SECOND,
                    help="the parameter beside f_c (%(default)s)")
    to.add_argument("--range", type=float, nargs=2, required=True, metavar=("LO", "HI"),
                    help="range of the second parameter, LO < HI, containing its value")
    to.add_argument("--f-c-range", type=float, nargs=2, default=list(tongues.F_C_RANGE),
                    metavar=("LO", "HI"), help="range of f_c, LO < HI (%(default)s Hz)")
    to.add_argument("--grid", type=values.positive_int, nargs=2, default=list(tongues.GRID),
                    metavar=("N_F_C", "N_SECOND"), help="brute-force grid (%(default)s)")
    _add_max_points(to, "the branch and of each half of a fold curve")

    hy = _command(sub, "hysteresis", "quasi-static sweep up and down, the state carried from "
                  "value to value", "Each value starts from the last impact of the previous "
                  "one; the two passes differ where attractors coexist.", json=True,
                  folder="hysteresis")
    hy.add_argument("--parameter", default=hysteresis.SWEPT[0], choices=hysteresis.SWEPT,
                    help="the parameter swept (%(default)s)")
    hy.add_argument("--range", type=float, nargs=2, required=True, metavar=("LO", "HI"),
                    help="range of the swept parameter, LO < HI")
    hy.add_argument("--step", type=float, default=hysteresis.STEP,
                    help="grid step of the swept parameter (%(default)g)")
    hy.add_argument("--transient", type=float, default=hysteresis.T_TRANSIENT,
                    help="seconds walked at each value (%(default)g)")

    ba = _command(sub, "basin", "basin of attraction over theta1_d(0) and the forcing phase",
                  "Runs from a grid of starts (the impact posture, the mass on L_d), each "
                  "labelled by where it ends.", json=True, folder="basins")
    ba.add_argument("--theta1-d", type=float, nargs=2, default=list(basins.THETA1_D_RANGE),
                    metavar=("LO", "HI"), help="range of theta1_d(0) [rad/s] (%(default)s)")
    ba.add_argument("--grid", type=values.positive_int, nargs=2, default=list(basins.GRID),
                    metavar=("N_THETA", "N_PHASE"), help="grid size (%(default)s)")
    ba.add_argument("--transient", type=float, default=a.t_transient,
                    help="seconds before recording (%(default)g)")
    ba.add_argument("--steps", type=values.positive_int, default=a.n_steps,
                    help="recorded steps per run (%(default)s)")
    _add_executor(ba)

    op = _command(sub, "optimize", "the best gait over varied parameters under limits",
                  "Finds the gait over a coarse grid of --vary, runs SLSQP with exact "
                  "gradients from the best feasible points, and reports the optimum, the "
                  "active constraints with their Lagrange multipliers and its reach; writes "
                  "OUT/optimum_....json, .csv (+ .csv.json) and .png.", json=True, folder="optima")
    op.add_argument("--objective", default="speed", choices=list(OBJECTIVES),
                    help="the quantity maximised (speed) or minimised (a cost) (%(default)s)")
    op.add_argument("--startup", action="store_true",
                    help="also the start-up schedule from Eq (27) onto the optimum "
                    "(design.startup): OUT/startup_....json and .png")
    _add_design(op)

    pa = _command(sub, "pareto", "least cost of transport against speed: the Pareto front",
                  "The epsilon-constraint method over a grid of speeds from the cheapest "
                  "gait's to the fastest's; writes OUT/pareto_....json, .csv (+ .csv.json) "
                  "and .png.", json=True, folder="fronts")
    pa.add_argument("--speeds", type=values.positive_int, default=front.N_SPEEDS,
                    help="speeds of the front, both ends included (%(default)s)")
    _add_design(pa)

    si = _command(sub, "simulate", "one run: status, steps and entrainment",
                  "One run from Eq (27); with --out, its steps saved as OUT/run_....sqlite.",
                  pdf=False, json=True)
    si.add_argument("--t-end", type=float, default=options.T_END,
                    help="seconds to simulate (%(default)g: procedure A's transient, then "
                    "about 20 steps)")
    si.add_argument("--last", type=values.positive_int, default=5,
                    help="steps to print, and to give with --json (5)")
    si.add_argument("--json-steps", action="store_true",
                    help="with --json, every recorded step instead of the last ones")
    si.add_argument("--rtol", type=float, default=1e-10,
                    help="integrator tolerance, relative and absolute (%(default)g)")
    return ap


def parse(argv):
    """The parsed arguments of the `crw` command line ``argv``; a usage error, or options
    that do not go together (options.combination), exits 2."""
    parser = _parser()
    args = parser.parse_args(argv)
    if refusal := options.combination(args):
        parser.error(refusal)
    return args
