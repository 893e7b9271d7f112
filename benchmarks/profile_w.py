"""Where W's time goes in the kernel: benchmarks/profile_w.c, built from the kernel's own
C sources with the package's compiler flags (build_ext.py), run plain and instrumented
(without the link-time optimisation, which would inline the calls the instrument wraps),
and, where they work, perf's flat profile and callgrind's instruction counts of the plain
driver.

The instrumented driver times the Taylor steps (series, step size, dense output at the
step end) and each event location by event (Newton or Brent, their evaluations
included), and counts the lambda2 evaluations; the rest of a run (the events' values at
every step end, the splits' state, samples, impacts, the tracking error's closed form)
is what remains of the plain driver's time. Times are medians over repeats, less the
instrument's own cost.
"""
import re
import shutil
import statistics
import subprocess
import sysconfig
import tempfile
import time
from pathlib import Path

from crw_sym import Params, simulate

ROOT = Path(__file__).resolve().parent.parent
DRIVER = ROOT / "benchmarks" / "profile_w.c"
EVENTS = ROOT / "src" / "crw_sym" / "_c" / "events.h"
WRAPPED = ("crw_taylor_step", "crw_root_newton", "crw_root_brent", "crw_lambda2_zero_dynamics")


def event_names():
    """The event names of events.h, in their row order, and "other" (a root finding
    outside the event table) last."""
    m = re.search(r"enum \{(\s*EV_IMPACT,.*?)^\s*N_EV\b", EVENTS.read_text(),
                  re.DOTALL | re.MULTILINE)
    if not m:
        raise RuntimeError(f"no event enum in {EVENTS}")
    names = re.findall(r"^\s*EV_(\w+),", m.group(1), re.MULTILINE)
    return [*names, "other"]


def build(out_dir, instrumented, lto=True):
    """Compile the driver (instrumented: with the wraps) into out_dir; its path. Without
    ``lto`` (and always when instrumented) the link-time optimisation is left out, so that
    the kernel's cross-file calls stay calls: the wraps need them, and perf and callgrind
    then see each function under its own name."""
    import sys
    sys.path.insert(0, str(ROOT))
    from build_ext import ffibuilder
    kw = ffibuilder._assigned_source[3]       # sources, include dirs, flags of the package
    lto = lto and not instrumented
    exe = Path(out_dir) / ("profile_w_events" if instrumented else
                           "profile_w" if lto else "profile_w_parts")
    cmd = [sysconfig.get_config_var("CC") or "gcc", *sysconfig.get_config_var("CFLAGS").split(),
           *kw["extra_compile_args"], *(f"-I{ROOT / d}" for d in kw["include_dirs"]),
           str(DRIVER), *(str(ROOT / s) for s in kw["sources"]), "-o", str(exe), "-lm"]
    if not lto:
        cmd = [c for c in cmd if c != "-flto"]
    if instrumented:
        cmd[1:1] = ["-DPROFILE_EVENTS"]
        cmd.append("-Wl," + ",".join(f"--wrap={f}" for f in WRAPPED))
    subprocess.run(cmd, check=True, cwd=ROOT)
    return exe


def _args(params, t_end, tol, repeats):
    p = params.kernel_array()
    return [str(repeats), repr(t_end), repr(tol), *(repr(p[i]) for i in range(len(p))),
            *(repr(float(v)) for v in params.initial_state())]


def run(exe, params, t_end, tol, repeats):
    """The driver's "key value" lines as a dict of lists of numbers."""
    out = subprocess.run([str(exe), *_args(params, t_end, tol, repeats)], check=True,
                         capture_output=True, text=True).stdout
    rows = {}
    for line in out.splitlines():
        key, *values = line.split()
        rows.setdefault(key, []).append([float(v) for v in values])
    return rows


def perf_flat(exe, params, t_end, tol, repeats, top=12):
    """perf's flat profile of the plain driver: [(percent of samples, symbol)], or None
    where perf is missing or refuses to sample."""
    if not shutil.which("perf"):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "perf.data"
        rec = subprocess.run(["perf", "record", "-q", "-F", "4999", "-o", str(data), str(exe),
                              *_args(params, t_end, tol, repeats)], capture_output=True,
                             check=False)
        if rec.returncode:
            return None
        rep = subprocess.run(["perf", "report", "-i", str(data), "--stdio", "--sort", "symbol",
                              "--percent-limit", "1"], capture_output=True, text=True,
                             check=False)
    rows = [re.match(r"\s*([\d.]+)%\s+\[\.\]\s+(\S+)", line) for line in rep.stdout.splitlines()]
    return [(float(m.group(1)), m.group(2)) for m in rows if m][:top]


#: The kernel's functions whose inclusive instruction counts callgrind gives (each call
#: included wherever it is made; nested ones overlap); the series by its versions' names
#: (crw_zero_dynamics_taylor.avx2 and .default where GCC clones it, CRW_SERIES_CLONES).
GRIND = (("crw_taylor_step", "Taylor steps"),
         ("crw_zero_dynamics_taylor.*", "the series itself"),
         ("crw_taylor_polynomial", "the Taylor polynomial's value (dense output, step ends)"),
         ("crw_root_newton", "Newton locations"), ("crw_root_brent", "Brent locations"),
         ("crw_lambda2_zero_dynamics", "lambda2, everywhere"),
         ("crw_desired", "L_d of Eq 26, everywhere"))


def _collected(exe, args, function):
    """Instructions executed inside ``function`` (valgrind's callgrind, --toggle-collect);
    None if none are (no such function) or valgrind fails."""
    with tempfile.TemporaryDirectory() as tmp:
        grind = subprocess.run(["valgrind", "--tool=callgrind", f"--toggle-collect={function}",
                                f"--callgrind-out-file={Path(tmp) / 'callgrind.out'}",
                                str(exe), *args], capture_output=True, text=True, check=False)
    m = re.search(r"Collected : (\d+)", grind.stderr)
    return int(m.group(1)) if grind.returncode == 0 and m and int(m.group(1)) else None


def callgrind_inclusive(exe, params, t_end, tol, repeats=1):
    """[(percent, function, what)]: the inclusive instruction counts of GRIND's functions
    in the plain driver as shares of crw_run's (the whole of W) (a count, unmoved by other load), or
    None where valgrind is missing or fails."""
    if not shutil.which("valgrind"):
        return None
    args = _args(params, t_end, tol, repeats)
    total = _collected(exe, args, "crw_run")
    if not total:
        return None
    rows = [(_collected(exe, args, name), name, what) for name, what in GRIND]
    return [(100.0 * n / total, name, what) for n, name, what in rows if n is not None]


def _from_python(params, t_end, tol, repeats):
    """Median CPU seconds of W through crw_sym.core.simulate (the Python face of the same
    kernel)."""
    times = []
    for _ in range(repeats):
        t0 = time.process_time()
        simulate(params, t_end, rtol=tol, atol=tol)
        times.append(time.process_time() - t0)
    return statistics.median(times)


def profile(tol, t_end=120.0, repeats=50, rounds=5, f_c=3.0):
    """W at f_c on the fast path at ``tol``: a dict of the plain and instrumented runs'
    numbers (seconds per run), the breakdown and perf's flat profile. The two drivers
    and crw_sym.core.simulate run in turns, ``rounds`` times ``repeats`` runs each (a round
    gives the median of its runs); each reports its round least disturbed by other load
    (of least wall time), the breakdown included."""
    params = Params(f_c=f_c)
    with tempfile.TemporaryDirectory() as tmp:
        plain, inst, parts = build(tmp, False), build(tmp, True), build(tmp, False, lto=False)
        pairs = [(run(plain, params, t_end, tol, repeats), run(inst, params, t_end, tol, repeats),
                  _from_python(params, t_end, tol, repeats)) for _ in range(rounds)]
        flat = perf_flat(parts, params, t_end, tol, repeats * rounds)
        grind = callgrind_inclusive(parts, params, t_end, tol)
    a = min((x for x, _, _ in pairs), key=lambda x: x["wall"][0][0])
    b = min((y for _, y, _ in pairs), key=lambda y: y["wall"][0][0])
    names = event_names()
    series_t, n_series, n_capped = b["series"][0]
    events = [{"event": names[int(k)], "seconds": t, "located": int(n), "evaluations": int(ne)}
              for k, t, n, ne in b.get("locate", [])]
    l2_in, l2_out = (int(v) for v in b["lambda2_evals"][0])
    return {"wall": a["wall"][0][0], "wall_instrumented": b["wall"][0][0],
            "wall_python": min(s for _, _, s in pairs),
            "impacts": int(a["impacts"][0][0]), "taylor_steps": int(a["taylor_steps"][0][0]),
            "series": series_t, "n_series": int(n_series), "n_capped": int(n_capped),
            "events": events,
            "lambda2_in_locate": l2_in, "lambda2_elsewhere": l2_out,
            "lambda2_cost": b["lambda2_cost"][0][0], "tick_overhead": b["tick_overhead"][0][0],
            "perf": flat, "callgrind": grind,
            "last_impact": a["last_impact"][0][0]}


def _row(*cells):
    return "| " + " | ".join(cells) + " |"


def markdown(prof, tol):
    """The profile as a section of docs/performance.md: shares of the instrumented run,
    whose wall time holds the instrument's own cost in "the rest"."""
    wall = prof["wall_instrumented"]
    located = sum(e["seconds"] for e in prof["events"])
    l2 = prof["lambda2_cost"] * prof["lambda2_elsewhere"]
    rest = wall - prof["series"] - located - l2

    def ms(s):
        return f"{1e3 * s:.3f} ms"

    def share(s):
        return f"{100 * s / wall:.0f}%"

    l2_all = prof["lambda2_cost"] * (prof["lambda2_elsewhere"] + prof["lambda2_in_locate"])
    by_name = {e["event"]: e for e in prof["events"]}
    splits = sum(by_name[k]["seconds"] for k in ("LCD_EXT", "TH_EXT") if k in by_name)
    minima = by_name["L2MIN"]["seconds"] if "L2MIN" in by_name else 0.0
    lines = [(f"W on the fast path at tol {tol:g}, in the C driver `benchmarks/profile_w.c` "
              "(no Python; the kernel's sources and flags; every step recorded): "
              f"{ms(prof['wall'])} of CPU a run ({prof['impacts']} impacts, "
              f"{prof['taylor_steps']} Taylor steps), {ms(wall)} instrumented (built without "
              "link-time optimisation), whose parts follow; through crw_sym.core.simulate, "
              f"{ms(prof['wall_python'])} (each the least disturbed of rounds run in turns, a "
              "round the median of its runs)."), "",
             (f"In short: series {share(prof['series'])}, event location {share(located)}, "
              f"lambda2 evaluations {share(l2_all)} in all (inside and outside the root "
              f"finders, count x unit cost); locating the minima of lambda2 {share(minima)}, "
              f"lambda2 at the step ends and impacts {share(l2)}, locating the extrema of "
              f"theta1 and L_c-dot for the splits {share(splits)}. {prof['n_capped']} of the "
              f"{prof['n_series']} Taylor steps end at the step cap (a quarter forcing period, "
              "or t_end), shorter than the tolerance would allow."), "",
             _row("part of W", "time per run", "share", "count", "per call"),
             _row(*["---"] * 5),
             _row("Taylor steps (series of the zero dynamics, step size, dense output at the end)",
                  ms(prof["series"]), share(prof["series"]), str(prof["n_series"]),
                  f"{1e6 * prof['series'] / prof['n_series']:.2f} us"),
             _row("event location, every event (Newton or Brent on the dense output)",
                  ms(located), share(located), str(sum(e["located"] for e in prof["events"])), "")]
    for e in sorted(prof["events"], key=lambda e: -e["seconds"]):
        lines.append(_row(f"- {e['event']} ({e['evaluations'] / e['located']:.1f} evaluations "
                          "each)", ms(e["seconds"]), share(e["seconds"]), str(e["located"]),
                          f"{1e6 * e['seconds'] / e['located']:.2f} us"))
    lines += [_row("lambda2 outside the root finders (every step end, the minima, the impacts): "
                   "count x unit cost in a loop", ms(l2), share(l2), str(prof["lambda2_elsewhere"]),
                   f"{1e9 * prof['lambda2_cost']:.0f} ns"),
              _row("the rest (guards and rates at step ends, split states, impacts, closed-form "
                   "L_c, the instrument)", ms(rest), share(rest), "", ""), "",
              (f"lambda2 is evaluated {prof['lambda2_in_locate']} times inside the root finders "
               f"(in their rows) and {prof['lambda2_elsewhere']} times elsewhere; the "
               f"instrument's own {1e9 * prof['tick_overhead']:.0f} ns (two reads of the "
               "time-stamp counter) is taken off each timed call.")]
    if prof["perf"]:
        lines += ["", ("perf's flat profile of the plain driver built without link-time "
                       "optimisation, so that each of the kernel's functions keeps its name "
                       "(self time, symbols above 1%; the static functions are inlined into "
                       "their callers):"), "",
                  _row("share", "symbol"), _row("---", "---")]
        lines += [_row(f"{s:.1f}%", f"`{symbol}`") for s, symbol in prof["perf"]]
    else:
        lines += ["", "(perf is not available here: no flat profile.)"]
    if prof["callgrind"]:
        lines += ["", ("callgrind's inclusive instruction counts in that driver, as shares "
                       "of W's (crw_run): a count, unmoved by other load; nested "
                       "functions overlap (the series is inside the Taylor steps, lambda2 and "
                       "the dense output also inside the root finders):"), "",
                  _row("share of W's instructions", "function", "what"),
                  _row("---", "---", "---")]
        lines += [_row(f"{s:.1f}%", f"`{name}`", what) for s, name, what in prof["callgrind"]]
    else:
        lines += ["", "(valgrind is not available here, or failed: no instruction counts.)"]
    return "\n".join(lines)
