"""Benchmarks (`make bench`): printed and written to docs/performance.md.

Workload W: one 120-s run (Table 1, f_c = 3.0 Hz, 360 impacts), its steps recorded from
100 s on, as a sweep run records them (and, in a row of its own, every step). The kernel's
fast path at the loosest tolerance whose impact times after 100 s are within 1e-10 s,
against heyoka at the loosest tolerance that is as accurate (benchmarks/heyoka_lean.py,
the strongest formulation: the ratios are taken against it); heyoka fed the record's
Eq (10) whole (heyoka_record.py), the kernel's general path and scipy on the printed
equations (tests/support/reference.py) as further rows. Impact-time errors against two tight
references: the kernel at tol 1e-14 and heyoka (lean) in long double at tol 1e-18
(where long double is wider than double).
A batch of 100 W runs over f_c: the kernel on 1 and 2 threads, heyoka scalar, in batch
mode (SIMD lanes) and as a threaded ensemble.

Sweep: the `make sweep` workload of procedures A and B (four masses, 888 runs) on every
core, and a slice of it through the scipy reference, in runs per second.
Gaits: a Newton solve, a continuation, a basin and a gait's sensitivities. Design: one
evaluation of what the optimiser asks at a gait, and a three-parameter optimisation; the
design commands against their time targets (benchmarks/bench_design.py). Profile: where
W's time goes in the kernel (benchmarks/profile_w.py).
"""
import argparse
import statistics
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests" / "support"), str(ROOT / "benchmarks")]
import bench_design  # noqa: E402
import bench_report  # noqa: E402
import profile_w  # noqa: E402
from reference import TABLE1, simulate_reference  # noqa: E402

from crw_sym import Params, simulate, simulate_many  # noqa: E402
from crw_sym.gait.recorded import MAX_STEP_TIME  # noqa: E402
from crw_sym.sweep.procedures import M_C, procedure  # noqa: E402

try:
    import heyoka_hybrid as H
    import heyoka_lean
    import heyoka_record
except ImportError as exc:      # W is a comparison: without its peer rows, no bench at all
    raise SystemExit(f"bench: {exc}; make bench installs the pinned wheel") from exc

T_W = 120.0                                   # W's length [s]
T_RECORD = 100.0                              # steps recorded from here, as a sweep run's [s]
TARGET = 1e-10                                # matched accuracy: impact-time error, 100 s on [s]
TOLS = (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)
CONTINUATION_TARGET = 0.5                     # 200 continuation points [s of CPU]
BATCH_FC = np.linspace(0.05, 5.0, 100)

HEYOKA_SETUP = (
    "How heyoka is set up (benchmarks/heyoka_lean.py, heyoka_hybrid.py), as its docs "
    "recommend: `taylor_adaptive` on the lean equations written by hand (4 states: theta1, "
    "L_c and their rates; L_c'' = v of Eq 25, theta1'' from the zero dynamics, every constant "
    "folded into one `par`), explicit time for Eq (26); three terminal `t_event`s: the impact "
    "(theta1 up through phi + alpha), whose callback logs t and applies the reset of Eqs (16), "
    "(20), (21) in place and lets the run go on, falling backward (theta1 down through "
    "phi - alpha) and lift-off (the compact lambda2 down through 0); one `propagate_until` "
    "a run. Compact mode on and off (the faster is the strongest row), batch mode "
    "(`taylor_adaptive_batch`, SIMD lanes refilled as runs end) and `ensemble_propagate_until` "
    "for the batch. (†) Compile time, outside the timing (heyoka's disk cache makes a later "
    "compile a load). heyoka's event detection isolates every root of each event's Taylor "
    "polynomial in a step; the kernel also locates the minima of lambda2 in every step, and "
    "the markers t_w and t_c in the steps it records, which only the row with markers does "
    "too (in every step).")


def race(fns, rounds):
    """Each of ``fns`` (name -> callable) once per round, in an order rotated from round
    to round, so that a load on the machine falls on all alike: name -> (median wall
    seconds, median CPU seconds of the process, all its threads, the last result).
    The CPU time leaves out the time the process waits while other work runs."""
    names, wall, cpu, out = list(fns), {n: [] for n in fns}, {n: [] for n in fns}, {}
    for r in range(rounds):
        for name in names[r % len(names):] + names[:r % len(names)]:
            t0, c0 = time.perf_counter(), time.process_time()
            out[name] = fns[name]()
            cpu[name].append(time.process_time() - c0)
            wall[name].append(time.perf_counter() - t0)
    return {n: (statistics.median(wall[n]), statistics.median(cpu[n]), out[n]) for n in names}


def after_100(times, tight):
    """Largest impact-time error [s] after t = 100 s against ``tight``."""
    times, tight = np.asarray(times, dtype=float), np.asarray(tight, dtype=float)
    n = min(len(times), len(tight))
    late = tight[:n] > 100.0
    return float(np.max(np.abs(times[:n] - tight[:n])[late])) if late.any() else float("nan")


def _row(*cells):
    return "| " + " | ".join(cells) + " |"


def _ms(seconds):
    return f"{1e3 * seconds:.2f} ms"


def _table(header, rows):
    return "\n".join([_row(*header), _row(*["---"] * len(header)), *(_row(*r) for r in rows)])


def references():
    """name -> W's impact times from the tight runs."""
    p = Params(f_c=3.0)
    refs = {"kernel, tol 1e-14": simulate(p, T_W, rtol=1e-14, atol=1e-14).steps["t_impact"]}
    if H.long_double_is_wider():
        ld = H.run(heyoka_lean.formulation(), 3.0, T_W, 1e-18, long_double=True)
        refs["heyoka lean, long double, tol 1e-18"] = np.asarray(ld["impact_times"], dtype=float)
    return refs


def errors(times, refs):
    return " / ".join(f"{after_100(times, r):.1e} s" for r in refs.values())


def _heyoka_w(fns, ref, err_k):
    """Add heyoka's W runs to ``fns``: (its matched tol, the labels of the peer rows ->
    their key in fns, the check against the record)."""
    lean, record = heyoka_lean.formulation(), heyoka_record.formulation()
    discrepancy = heyoka_lean.record_discrepancy()
    if discrepancy > 1e-12:
        raise RuntimeError(f"heyoka_lean disagrees with the record by {discrepancy:.1e}")
    compiled = {tol: H.compile_w(lean, tol).seconds for tol in TOLS}
    lean_err = {tol: after_100(H.run(lean, 3.0, T_W, tol)["impact_times"], ref) for tol in TOLS}
    tol_h = next((t for t in TOLS if lean_err[t] <= err_k), TOLS[-1])
    fns.update({("heyoka", tol): partial(H.run, lean, 3.0, T_W, tol) for tol in TOLS})
    labels = {f"heyoka {H.hy.__version__}, lean (by hand), tol {tol_h:g}, order "
              f"{H.compile_w(lean, tol_h).ta.order}, compiled in {compiled[tol_h]:.2f} s (†)":
              ("heyoka", tol_h)}
    peers = {"lean, compact mode": (lean, {"compact_mode": True}),
             "lean, with the kernel's markers (t_w, t_c, minima of lambda2) as non-terminal "
             "events": (lean, {"markers": True}),
             "fed the record's Eq (10) whole": (record, {})}
    for name, (form, options) in peers.items():
        seconds = H.compile_w(form, tol_h, **options).seconds
        fns[("peer", name)] = partial(H.run, form, 3.0, T_W, tol_h, **options)
        labels[f"heyoka, {name}, tol {tol_h:g}, compiled in {seconds:.2f} s (†)"] = ("peer", name)
    return tol_h, labels, discrepancy


def _w_rows(cpu, refs, kernel, labels, scipy_run, kern):
    """The rows of W's table, and the strongest peer's time; kern: tol -> the kernel's run
    with every step recorded (the same steps as the timed run's: its errors)."""
    t_k, run_k = cpu[kernel][0], kern[kernel[1]]
    t_all = cpu[("kernel, every step", kernel[1])][0]
    peers = {label: cpu[key] for label, key in labels.items()}
    best = min(peers, key=lambda n: peers[n][0])
    t_best = peers[best][0]

    def ratio(seconds):
        return f"{seconds / t_best:.2f}"

    rows = [[f"kernel, fast path (Taylor), tol {kernel[1]:g}, steps recorded from "
             f"{T_RECORD:g} s", f"{run_k.nfev} Taylor steps", _ms(t_k),
             errors(run_k.steps["t_impact"], refs), ratio(t_k)],
            [f"kernel, fast path (Taylor), tol {kernel[1]:g}, every step recorded",
             f"{run_k.nfev} Taylor steps", _ms(t_all), errors(run_k.steps["t_impact"], refs),
             ratio(t_all)]]
    for name, (t, out) in sorted(peers.items(), key=lambda kv: kv[1][0]):
        label = f"**{name}** (strongest peer)" if name == best else name
        rows.append([label, f"{out['n_steps']} Taylor steps", _ms(t),
                     errors(out["impact_times"], refs), ratio(t)])
    t_g, gen = cpu[("general", TARGET)]
    rows.append([f"kernel, general path (DOP853, Eq 10 whole), rtol {TARGET:g}",
                 f"{gen.nfev} field evaluations", _ms(t_g), errors(gen.steps["t_impact"], refs),
                 ratio(t_g)])
    t_sci, sci = scipy_run
    rows.append([("scipy DOP853 on the printed equations (tests/support/reference.py), "
                  f"rtol {TARGET:g}, one run"), f"{sci['nfev']} field evaluations", _ms(t_sci),
                 errors(sci["impact_times"], refs), ratio(t_sci)])
    return rows, t_best


def _w_scan(cpu, refs, kern):
    """Accuracy against time at every tolerance, kernel and heyoka lean."""
    name, ref = list(refs.items())[-1]
    head = ["tol", "kernel fast path", "error", "heyoka lean", "error", "heyoka order"]
    scan = []
    for tol in TOLS:
        t, r = cpu[("kernel", tol)][0], kern[tol]
        cells = [f"{tol:g}", _ms(t), f"{after_100(r.steps['t_impact'], ref):.1e} s"]
        t, r = cpu[("heyoka", tol)]
        cells += [_ms(t), f"{after_100(r['impact_times'], ref):.1e} s", str(r["order"])]
        scan.append(cells)
    return f"Accuracy against time (errors against {name}):\n\n" + _table(head, scan)


def workload_w(rounds):
    """W: (markdown, the matched tolerances of the kernel and of heyoka)."""
    p = Params(f_c=3.0)
    refs = references()
    ref = list(refs.values())[-1]
    kern = {tol: simulate(p, T_W, rtol=tol, atol=tol) for tol in TOLS}
    tol_k = next((t for t in TOLS if after_100(kern[t].steps["t_impact"], ref) <= TARGET),
                 TOLS[-1])
    fns = {("kernel", tol): partial(simulate, p, T_W, rtol=tol, atol=tol, t_record=T_RECORD)
           for tol in TOLS}
    fns[("kernel, every step", tol_k)] = partial(simulate, p, T_W, rtol=tol_k, atol=tol_k)
    fns[("general", TARGET)] = partial(simulate, p, T_W, rtol=TARGET, atol=TARGET,
                                       exact_tracking=False)
    tol_h, labels, discrepancy = _heyoka_w(fns, ref, after_100(kern[tol_k].steps["t_impact"],
                                                               ref))
    res = race(fns, rounds)
    t0 = time.process_time()
    sci = simulate_reference(dict(TABLE1, f_c=3.0), T_W, rtol=TARGET, atol=TARGET)
    scipy_run = (time.process_time() - t0, sci)
    # One thread each: CPU time, which the other load on the machine does not inflate.
    cpu = {key: (c, out) for key, (_, c, out) in res.items()}
    rows, t_best = _w_rows(cpu, refs, ("kernel", tol_k), labels, scipy_run, kern)
    t_k = cpu[("kernel", tol_k)][0]
    ref_names = " / ".join(refs)
    text = [(f"One run of 120 s, Table 1, f_c = 3.0 Hz ({kern[tol_k].n_steps} impacts), from "
             f"Python, its steps recorded from {T_RECORD:g} s on as a sweep run records them "
             "(the markers t_w and t_c are located in those steps only; a row of its own "
             "records every step). The kernel at the loosest tolerance of "
             f"{', '.join(f'{t:g}' for t in TOLS)} "
             f"whose impact times after 100 s are within {TARGET:g} s; heyoka at the loosest "
             "tolerance that is at least as accurate (same error measure), each heyoka "
             "integrator compiled once, outside the timing. Times: the CPU time of one run "
             "(every row runs on one thread; the CPU time leaves out the waits that other load "
             "on the machine causes). Errors: the largest impact-time error after 100 s against "
             f"{ref_names}."), "",
            _table(["W", "work", "CPU time", f"error vs {ref_names}", "time / strongest peer"],
                   rows)]
    text += ["", (f"The kernel runs W in {t_k / t_best:.2f} of the strongest peer's time "
                  f"({t_best / t_k:.1f}x faster). The lean equations agree with the "
                  f"record's to {discrepancy:.1e} (relative, at 50 random states)."
                  + (f" The two references agree to {after_100(*refs.values()):.1e} s."
                     if len(refs) == 2 else "")),
             "", HEYOKA_SETUP]
    return "\n".join([*text, "", _w_scan(cpu, refs, kern)]), tol_k, tol_h


def _agree(kernel_runs, heyoka_runs):
    """How many runs end with the same status and number of impacts on both."""
    return sum(k.status == h["status"] and k.n_steps == len(h["impact_times"])
               for k, h in zip(kernel_runs, heyoka_runs))


def workload_batch(tol_k, tol_h, rounds):
    """100 W runs over f_c in [0.05, 5] Hz."""
    batch = [Params(f_c=float(f)) for f in BATCH_FC]
    fns = {f"kernel, fast path, tol {tol_k:g}, {w} thread(s)":
           (lambda w=w: simulate_many(batch, T_W, workers=w, rtol=tol_k, atol=tol_k,
                                      t_record=T_RECORD, max_steps=2000)) for w in (1, 2)}
    lean = heyoka_lean.formulation()
    H.compile_w(lean, tol_h, batch=True)
    fns.update({
        f"heyoka lean, tol {tol_h:g}, batch mode ({H.hy.recommended_simd_size()} SIMD lanes), "
        "1 thread": lambda: H.batch(lean, BATCH_FC, T_W, tol_h),
        f"heyoka lean, tol {tol_h:g}, scalar, 1 thread":
            lambda: [H.run(lean, f, T_W, tol_h) for f in BATCH_FC],
        f"heyoka lean, tol {tol_h:g}, ensemble_propagate_until, 2 threads":
            lambda: H.ensemble(lean, BATCH_FC, T_W, tol_h, workers=2)})
    res = race(fns, rounds)
    best = min((n for n in res if n.startswith("heyoka")), key=lambda n: res[n][1])
    kernel_runs = res[next(iter(res))][2]
    rows = []
    for name, (t, c, out) in res.items():
        label = f"**{name}** (strongest peer)" if name == best else name
        agree = "" if name.startswith("kernel") else f"{_agree(kernel_runs, out)} / 100"
        rows.append([label, _ms(t), _ms(c), f"{1e3 * c / len(BATCH_FC):.2f} ms", agree,
                     f"{c / res[best][1]:.2f}"])
    return "\n".join([("100 runs of W's 120 s over f_c in [0.05, 5] Hz (some walk, some fall), "
                       f"the kernel's recording their steps from {T_RECORD:g} s: "
                       "wall time, and the CPU time of all threads, which other load on the "
                       "machine does not inflate; the strongest peer is the heyoka row of least "
                       "CPU time, the ratios are of CPU times. 'agree': runs with the kernel's "
                       "status and number of impacts."),
                      "", _table(["batch", "wall time", "CPU time", "CPU per run", "agree",
                                  "CPU / strongest peer's"], rows)])


def workload_sweep(n_slice):
    """The `make sweep` workload of A and B, kernel on every core vs a scipy slice."""
    points = [p for name in "AB" for p in procedure(name).points(M_C)]

    def whole():        # recorded_run's runs, in batches on every core (run_points' way)
        return simulate_many(points, 100.0 + MAX_STEP_TIME * 20, t_record=100.0, max_steps=20,
                             rtol=1e-9, atol=1e-9)
    t_w, _, runs = race({"sweep": whole}, 3)["sweep"]
    pick = np.linspace(0, len(points) - 1, n_slice).round().astype(int)
    t0 = time.perf_counter()
    for i in pick:
        p = points[i]
        simulate_reference({**TABLE1, "m_c": p.m_c, "f_c": p.f_c, "phi": p.phi, "m_w": p.m_w},
                           runs[i].t_final + 1e-3, rtol=1e-9, atol=1e-9)
    t_s = time.perf_counter() - t0
    rate_k, rate_s = len(points) / t_w, n_slice / t_s
    return _table(["sweep (A and B, four masses, rtol 1e-9)", "time", "runs per second"],
                  [[f"kernel, every core, {len(points)} runs", f"{t_w:.2f} s", f"{rate_k:.0f}"],
                   [(f"scipy reference, 1 core, a slice of {n_slice} runs spread over the "
                    "workload"), f"{t_s:.1f} s", f"{rate_s:.2f}"]]) + \
        f"\n\nThe kernel completes {rate_k / rate_s:.0f} times as many runs per second."


def workload_orbits():
    """Gaits: Newton, continuation and a basin, beside brute force."""
    from crw_sym.gait.basins import basin
    from crw_sym.gait.continuation import continue_gait
    from crw_sym.gait.orbits import find_gait, seed_from_simulation
    seed = seed_from_simulation(Params(f_c=3.0))
    res = race({"newton": partial(find_gait, Params(f_c=3.0)),
                "brute": partial(simulate, Params(f_c=3.0), 100.0, rtol=1e-12, atol=1e-12),
                **{path: partial(find_gait, Params(f_c=3.0), seed=seed, exact_tracking=exact)
                   for exact, path in ((True, "fast path"), (False, "general path, the oracle"))}},
               11)
    (t_n, _, g), (t_s, _, run) = res["newton"], res["brute"]
    drift = abs(np.diff(run.steps["t_impact"][-3:]) - 1 / 3.0).max()
    alone = [[(f"Newton alone for that gait from the seed, {path}: {res[path][2].iterations} "
               f"iterations, residual {res[path][2].residual:.1e}"), _ms(res[path][0]), ""]
             for path in ("fast path", "general path, the oracle")]
    gait = find_gait(Params(f_c=3.5, m_c=0.1), 1, 2)
    # One thread: the CPU time, median of three, which other load does not inflate.
    _, t_c, branch = race({"continuation": partial(continue_gait, gait, "f_c", stop=2.0,
                                                   max_points=200)}, 3)["continuation"]
    values = [q.value for q in branch.points]
    t0 = time.perf_counter()
    simulate_many([Params(m_c=0.1, f_c=float(f)) for f in np.linspace(min(values), max(values),
                                                                        200)],
                  107.0, rtol=1e-9, atol=1e-9)
    t_b = time.perf_counter() - t0
    t0 = time.perf_counter()
    b = basin(Params(f_c=1.9), np.linspace(2.0, 6.0, 100),
              np.linspace(0, 2 * np.pi, 100, endpoint=False), progress=False)
    t_bs = time.perf_counter() - t0
    return _table(["gaits", "time", "beside"], [
        [("Newton for the 1:1 gait at f_c = 3 Hz, m_c = 1 kg (seed simulation, multipliers "
         f"included), residual {g.residual:.1e}"), _ms(t_n),
         (f"100 s simulated at rtol 1e-12: {_ms(t_s)}, step periods still {drift:.0e} s from "
         "1/f_c, no multipliers")],
        *alone,
        [(f"continuation of the 1:2 gait, m_c = 0.1 kg: {len(branch.points)} points, "
         f"{len(branch.bifurcations())} bifurcations or ends, CPU time"), f"{t_c:.2f} s",
         (f"target {CONTINUATION_TARGET:g} s; 200 runs of 107 s over the same f_c, every "
          f"core: {t_b:.1f} s (only the gaits reached from Eq 27)")],
        [f"100 x 100 basin at f_c = 1.9 Hz, every core: {b.fractions()}", f"{t_bs:.1f} s",
         f"{1e4 / t_bs:.0f} runs/s"],
        *_sensitivity_rows()])


def _sensitivity_rows():
    """One evaluation of gait_sensitivity (every parameter, every gradient) at the 1:1 gait
    at f_c = 2.5 Hz, found on either path (the targets: 10 ms on the fast path,
    50 ms on the general one), and the multiplier's gradient by central differences."""
    from crw_sym.gait.orbits import find_gait
    from crw_sym.gait.sensitivity import gait_sensitivity
    gaits = {exact: find_gait(Params(f_c=2.5), exact_tracking=exact) for exact in (True, False)}
    res = race({exact: partial(gait_sensitivity, gait, exact_tracking=exact)
                for exact, gait in gaits.items()}, 21)
    rows = [[(f"gait_sensitivity of the 1:1 gait at f_c = 2.5 Hz, {path}: dz*/dp and "
              f"{len(res[exact][2].gradients)} gradients in {len(res[exact][2].parameters)} "
              "parameters (the sensitivity run on the general path)"), _ms(res[exact][0]),
             "target " + ("10 ms" if exact else "50 ms")]
            for exact, path in ((True, "fast path"), (False, "general path"))]
    t0 = time.perf_counter()
    res[True][2].multiplier_gradient()
    rows.append(["its largest multiplier's gradient, central differences of re-solved gaits",
                 _ms(time.perf_counter() - t0), ""])
    return rows


#: The design workload: the three parameters varied, their bounds, the grid and the limit.
DESIGN_VARY = {"f_c": (2.0, 6.0), "A_m": (0.01, 0.04), "m_c": (0.5, 1.5)}
DESIGN_GRID = (4, 3, 3)
DESIGN_U_MAX = 54.0


def _design_evaluation(exact):
    """What the optimiser asks at one point: the gait by Newton from a seed, its
    efficiency (objective and constraints), the exact gradients of all in the three
    parameters of DESIGN_VARY and the multiplier's by central differences."""
    from crw_sym import gait_efficiency
    from crw_sym.gait.orbits import find_gait
    from crw_sym.gait.sensitivity import gait_sensitivity
    params = Params(f_c=2.5)
    seed = find_gait(params, exact_tracking=exact).z

    def once():
        gait = find_gait(params, seed=seed, exact_tracking=exact)
        efficiency = gait_efficiency(gait)
        s = gait_sensitivity(gait, tuple(DESIGN_VARY), exact_tracking=exact)
        return efficiency, s.gradients, s.multiplier_gradient()
    return once


def workload_design():
    """The design layer's targets: one evaluation of objective, constraints and gradients
    at a gait under 10 ms on the fast path and 50 ms on the general path; a
    three-parameter optimisation, multi-start included, under 30 s on 2 cores."""
    from crw_sym import design
    res = race({exact: _design_evaluation(exact) for exact in (True, False)}, 11)
    rows = [[(f"one evaluation at the 1:1 gait, f_c = 2.5 Hz, {path}: Newton from a seed, "
              f"the efficiency, {len(res[exact][2][1])} exact gradients and the multiplier's "
              f"in {', '.join(DESIGN_VARY)}"), _ms(res[exact][0]),
             "target " + ("10 ms" if exact else "50 ms")]
            for exact, path in ((True, "fast path"), (False, "general path"))]
    t0 = time.perf_counter()
    o = design.optimize("speed", DESIGN_VARY, constraints={"u_max": DESIGN_U_MAX},
                        grid=DESIGN_GRID, workers=2)
    t_o = time.perf_counter() - t0
    rows.append([(f"maximise speed over {', '.join(DESIGN_VARY)} with peak |u| <= "
                  f"{DESIGN_U_MAX:g} N: a {'x'.join(map(str, DESIGN_GRID))} grid, "
                  f"{len(o.locals)} local optimisations, 2 workers; optimum "
                  f"{o.value:.4g} m/s"), f"{t_o:.1f} s", "target 30 s"])
    return _table(["design", "time", "beside"], rows)


def workload_profile(tol):
    return profile_w.markdown(profile_w.profile(tol), tol)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slice", type=int, default=5,
                    help="runs of the sweep slice through the scipy reference (5)")
    ap.add_argument("--rounds", type=int, default=21,
                    help="rounds of the W race and of the batch race (21)")
    ap.add_argument("--no-write", action="store_true", help="print only, leave docs/ alone")
    args = ap.parse_args()
    sections = []

    def section(title, body):
        print(f"\n## {title}\n\n{body}", flush=True)
        sections.append((title, body))

    text, tol_k, tol_h = workload_w(args.rounds)
    section("Workload W", text)
    section("A batch of W", workload_batch(tol_k, tol_h, args.rounds))
    section("Where W's time goes", workload_profile(tol_k))
    section("Sweep", workload_sweep(args.slice))
    section("Gaits", workload_orbits())
    section("Design", workload_design())
    section("Design commands", bench_design.workload())
    if not args.no_write:
        print(f"\nwritten: {bench_report.write(sections).relative_to(ROOT)}")


if __name__ == "__main__":
    main()
