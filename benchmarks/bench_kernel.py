"""Workload W of issue 3: one 120-s run (Table 1, f_c = 3.0 Hz) and a batch of 100 over f_c.

Times the compiled kernel and, in the same process, the scipy reference of
tests/reference.py (DOP853 on the lambdified record), and prints the ratio.
Run with `make bench`.
"""
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]          # derive/ and the reference
from reference import TABLE1, simulate_reference  # noqa: E402

from crw_sym import Params, simulate, simulate_many  # noqa: E402


def median_time(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main():
    tol = 1e-10
    p = Params(f_c=3.0)
    tight = simulate(p, 120.0, rtol=1e-13, atol=1e-13).steps["t_impact"]
    t_k, run = median_time(lambda: simulate(p, 120.0, rtol=tol, atol=tol), 7)
    err = np.abs(run.steps["t_impact"] - tight)[run.steps["t_impact"] > 100.0].max()
    print(f"kernel  W (120 s, {len(run.steps)} impacts, rtol {tol:g}): {1e3 * t_k:8.2f} ms, "
          f"{run.nfev} RHS evaluations, impact-time error after 100 s {err:.1e} s "
          "(vs the kernel at rtol 1e-13)")
    t_s, ref = median_time(lambda: simulate_reference(dict(TABLE1, f_c=3.0), 120.0, rtol=tol,
                                                      atol=tol), 1)
    err_s = np.abs(ref["impact_times"] - tight)[ref["impact_times"] > 100.0].max()
    print(f"scipy   W (DOP853, lambdified record, rtol {tol:g}):        {1e3 * t_s:8.0f} ms, "
          f"{ref['nfev']} RHS evaluations, impact-time error after 100 s {err_s:.1e} s")
    print(f"ratio scipy / kernel: {t_s / t_k:.0f}")
    batch = [Params(f_c=f) for f in np.linspace(0.05, 5.0, 100)]
    for workers in (1, 2):
        t_b, _ = median_time(lambda: simulate_many(batch, 120.0, workers=workers, rtol=tol,
                                                   atol=tol), 3)
        print(f"kernel  batch of 100 x 120 s over f_c, {workers} worker(s): {1e3 * t_b:8.1f} ms "
              f"({1e3 * t_b / 100:.2f} ms per run)")


if __name__ == "__main__":
    main()
