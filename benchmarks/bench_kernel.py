"""Benchmarks of issues 3 and 4, measured side by side in one process (`make bench`).

Workload W: one 120-s run (Table 1, f_c = 3.0 Hz, 360 impacts) and a batch of 100
over f_c. Timed: the kernel (fast path and general path), the scipy reference of
tests/reference.py, and heyoka (benchmarks/heyoka_w.py, optional). The impact-time
error after 100 s is taken against heyoka in long double at tol 1e-18 (or, without
heyoka, the kernel's general path at rtol 1e-13).

Sweep: the full `make sweep` workload of procedures A and B (four masses, 888 runs)
on every core, and a slice of it through the scipy reference (--slice runs, spread
over the workload), in runs per second.

Gaits: a Newton solve, a continuation of 200 points and a 100 x 100 basin, each beside
the brute-force simulation that would give the same information.
"""
import argparse
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict
from functools import partial
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests"), str(ROOT / "benchmarks")]
from reference import TABLE1, simulate_reference  # noqa: E402

from crw_sym import Params, simulate, simulate_many  # noqa: E402
from crw_sym.procedures import M_C, procedure  # noqa: E402
from crw_sym.recorded import MAX_STEP_TIME  # noqa: E402
from crw_sym.sweep import run_batch  # noqa: E402

try:
    import heyoka_w
except ImportError:
    heyoka_w = None

TOL = 1e-10
BATCH_FC = np.linspace(0.05, 5.0, 100)


def median_time(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def after_100(times, tight):
    times = np.asarray(times, dtype=float)
    n = min(len(times), len(tight))
    late = tight[:n] > 100.0
    return np.max(np.abs(times[:n] - tight[:n])[late]) if late.any() else float("nan")


def line(name, seconds, work, err, base=None):
    ratio = f"  {seconds / base:7.1f} x kernel" if base else ""
    print(f"{name:<44} {1e3 * seconds:9.2f} ms  {work:<28} err@100s {err:8.1e} s{ratio}")


def workload_w():
    p = Params(f_c=3.0)
    if heyoka_w:
        heyoka_w.prepare(1e-18, long_double=True)
        tight = np.asarray(heyoka_w.run(3.0, 120.0, 1e-18, long_double=True)["impact_times"],
                           dtype=float)
        ref_name = "heyoka long double, tol 1e-18"
    else:
        tight = simulate(p, 120.0, rtol=1e-13, atol=1e-13, exact_tracking=False).steps["t_impact"]
        ref_name = "the kernel's general path at rtol 1e-13 (heyoka not installed)"
    print(f"Workload W: 120 s, Table 1, f_c = 3.0 Hz; tolerance {TOL:g}; "
          f"reference impact times: {ref_name}")
    # The fast path (Taylor series) from a loose tolerance down, until the impact-time
    # error after 100 s meets the 1e-10 s: the ratios below are taken against
    # that accuracy-matched run.
    t_k = None
    for tol in (1e-7, 1e-8, 1e-9, 1e-10, 1e-11):
        t_run, run = median_time(lambda: simulate(p, 120.0, rtol=tol, atol=tol), 21)
        err = after_100(run.steps["t_impact"], tight)
        line(f"kernel, fast path, tol {tol:g} ({len(run.steps)} impacts)", t_run,
             f"{run.nfev} Taylor steps", err)
        if err <= 1e-10:
            t_k = t_run
            print("  (ratios below: against this run, the first within 1e-10 s after 100 s)")
            break
    t_k = t_k or t_run
    t_g, gen = median_time(lambda: simulate(p, 120.0, rtol=TOL, atol=TOL,
                                            exact_tracking=False), 7)
    line("kernel, general path (Eq 10 whole)", t_g, f"{gen.nfev} RHS evaluations",
         after_100(gen.steps["t_impact"], tight), t_k)
    t_s, ref = median_time(lambda: simulate_reference(dict(TABLE1, f_c=3.0), 120.0, rtol=TOL,
                                                      atol=TOL), 1)
    line("scipy DOP853 on the lambdified record", t_s, f"{ref['nfev']} RHS evaluations",
         after_100(ref["impact_times"], tight), t_k)
    if heyoka_w:
        compile_s = heyoka_w.prepare(TOL)
        t_h, hy = median_time(lambda: heyoka_w.run(3.0, 120.0, TOL), 21)
        line(f"heyoka scalar, tol {TOL:g} (compiled in {compile_s:.2f} s)", t_h,
             f"{hy['n_steps']} Taylor steps, order {hy['order']}",
             after_100(hy["impact_times"], tight), t_k)
    else:
        print("heyoka: not installed (pip install heyoka) -- skipped")
    batch = [Params(f_c=f) for f in BATCH_FC]
    print("Batch of 100 x 120 s over f_c in [0.05, 5] Hz:")
    for workers in (1, 2):
        t_b, _ = median_time(lambda: simulate_many(batch, 120.0, workers=workers, rtol=TOL,
                                                   atol=TOL, max_steps=2000), 3)
        print(f"  kernel, fast path, {workers} worker(s): {1e3 * t_b:8.1f} ms "
              f"({1e3 * t_b / 100:.2f} ms per run)")
    if heyoka_w:
        heyoka_w.prepare(TOL, batch=True)
        t_hb, _ = median_time(lambda: heyoka_w.batch(BATCH_FC, 120.0, TOL), 3)
        print(f"  heyoka batch mode (SIMD lanes), 1 core: {1e3 * t_hb:8.1f} ms "
              f"({1e3 * t_hb / 100:.2f} ms per run)")


def workload_sweep(n_slice):
    print("Sweep: the `make sweep` workload of procedures A and B, four masses")
    points = [(name, p) for name in "AB" for p in procedure(name).points(M_C)]
    todo = [(p.m_c, 0.0, asdict(p)) for _, p in points]
    size = 16
    batches = [todo[i:i + size] for i in range(0, len(todo), size)]

    def whole():
        with ThreadPoolExecutor() as pool:
            return [r for b in pool.map(lambda b: run_batch(b, 100.0, 20, 1e-9), batches)
                    for r in b]
    t_w, results = median_time(whole, 3)
    print(f"  kernel, every core: {len(todo)} runs in {t_w:.2f} s ({len(todo) / t_w:.0f} runs/s)")
    pick = np.linspace(0, len(points) - 1, n_slice).round().astype(int)
    t0 = time.perf_counter()
    for i in pick:
        p = points[i][1]
        t_end = results[i][2]["t_final"] + 1e-3
        simulate_reference({**TABLE1, **{k: getattr(p, k) for k in ("m_c", "f_c", "phi")},
                            "m_w": p.m_w}, min(t_end, 100.0 + MAX_STEP_TIME * 20),
                           rtol=1e-9, atol=1e-9)
    t_s = time.perf_counter() - t0
    rate_k, rate_s = len(todo) / t_w, n_slice / t_s
    print(f"  scipy reference, 1 core, slice of {n_slice} runs: {t_s:.1f} s "
          f"({rate_s:.2f} runs/s); kernel / scipy in runs per second: {rate_k / rate_s:.0f}")


def workload_orbits():
    from crw_sym.basins import basin
    from crw_sym.continuation import continue_gait
    from crw_sym.orbits import find_gait, seed_from_simulation
    print("Gaits (issue 5):")
    seed = seed_from_simulation(Params(f_c=3.0))
    for exact, path in ((True, "fast path"), (False, "general path, the oracle")):
        t_n, g = median_time(partial(find_gait, Params(f_c=3.0), seed=seed,
                                     exact_tracking=exact), 11)
        print(f"  Newton alone for the 1:1 gait at f_c = 3 Hz from the seed, {path}: "
              f"{1e3 * t_n:.2f} ms ({g.iterations} iterations, |F| {g.residual:.1e})")
    t_n, g = median_time(lambda: find_gait(Params(f_c=3.0)), 3)
    t_s, run = median_time(lambda: simulate(Params(f_c=3.0), 100.0, rtol=1e-12, atol=1e-12), 3)
    drift = abs(np.diff(run.steps["t_impact"][-3:]) - 1 / 3.0).max()
    print(f"  Newton for the 1:1 gait at f_c = 3 Hz, m_c = 1 kg (seed simulation included): "
          f"{1e3 * t_n:.0f} ms, |F| {g.residual:.1e}, multipliers and stability included; "
          f"brute force, 100 s simulated at rtol 1e-12: {1e3 * t_s:.0f} ms, step periods "
          f"still {drift:.0e} s from 1/f_c, no multipliers")
    gait = find_gait(Params(f_c=3.5, m_c=0.1), 1, 2)
    t0 = time.perf_counter()
    branch = continue_gait(gait, "f_c", stop=2.0, max_points=200)
    t_c = time.perf_counter() - t0
    values = np.linspace(min(q.value for q in branch.points), max(q.value for q in branch.points),
                         200)
    t0 = time.perf_counter()
    simulate_many([Params(m_c=0.1, f_c=float(f)) for f in values], 107.0, rtol=1e-9, atol=1e-9)
    t_b = time.perf_counter() - t0
    print(f"  continuation of the 1:2 gait, {len(branch.points)} points with multipliers and "
          f"{len(branch.bifurcations())} bifurcations/end: {t_c:.1f} s; brute force over the "
          f"same f_c range, 200 runs of 107 s on every core: {t_b:.1f} s (stable gaits "
          "reached from Eq 27 only)")
    grid = (np.linspace(2.0, 6.0, 100), np.linspace(0, 2 * np.pi, 100, endpoint=False))
    t0 = time.perf_counter()
    b = basin(Params(f_c=1.9), *grid, progress=False)
    t_bs = time.perf_counter() - t0
    print(f"  100 x 100 basin at f_c = 1.9 Hz, m_c = 1 kg: {t_bs:.1f} s on every core "
          f"({1e4 / t_bs:.0f} runs/s); {b.fractions()}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slice", type=int, default=100,
                    help="runs of the sweep slice through the scipy reference (100)")
    args = ap.parse_args()
    workload_w()
    workload_sweep(args.slice)
    workload_orbits()


if __name__ == "__main__":
    main()
