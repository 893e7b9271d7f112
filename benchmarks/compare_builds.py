"""W on two builds of the package in one process: the ratio of a change's time to its
baseline's, which no load on the machine moves more than it moves both.

    python benchmarks/compare_builds.py BASELINE/src/crw_sym NEW/src/crw_sym [--rounds N]

Each argument is an installed, built package directory (a worktree of the commit after
`make .venv/.installed-runtime`: its crw_sym with the compiled _kernel in it). Both are
copied under names of their own and imported side by side; W (one 120-s run, Table 1,
f_c = 3.0 Hz, the fast path at tol 1e-9, as bench_kernel.py's kernel row) runs through
each one's simulate() in rounds whose order rotates, as bench_kernel.race does. Prints each
one's median CPU time, the ratio to the baseline, and whether the two give the same
impacts.
"""
import argparse
import importlib
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

T_W, TOL = 120.0, 1e-9


def load(package, name, into):
    """The package directory ``package`` imported as ``name`` (copied into ``into``)."""
    shutil.copytree(package, Path(into) / name, ignore=shutil.ignore_patterns("__pycache__"))
    return importlib.import_module(name)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("baseline", type=Path, help="the baseline's built crw_sym directory")
    ap.add_argument("new", type=Path, help="the changed build's crw_sym directory")
    ap.add_argument("--rounds", type=int, default=41, help="rounds of the race (41)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        sys.path.insert(0, tmp)
        builds = {"baseline": load(args.baseline, "crw_baseline", tmp),
                  "new": load(args.new, "crw_new", tmp)}
        runs = {name: (lambda m=m: m.simulate(m.Params(f_c=3.0), T_W, rtol=TOL, atol=TOL))
                for name, m in builds.items()}
        impacts = {name: run().steps["t_impact"] for name, run in runs.items()}
        cpu = {name: [] for name in runs}
        names = list(runs)
        for r in range(args.rounds):
            for name in names[r % len(names):] + names[:r % len(names)]:
                t0 = time.process_time()
                runs[name]()
                cpu[name].append(time.process_time() - t0)
    median = {name: statistics.median(times) for name, times in cpu.items()}
    for name in names:
        print(f"{name}: W {1e3 * median[name]:.3f} ms of CPU, "
              f"{median[name] / median['baseline']:.3f} of the baseline's")
    same = np.array_equal(impacts["baseline"], impacts["new"])
    print(f"impacts: {len(impacts['new'])}, {'the same' if same else 'DIFFERENT'} in both")


if __name__ == "__main__":
    main()
