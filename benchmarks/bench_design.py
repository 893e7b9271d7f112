"""The design commands against their time targets on 2 cores (`make bench`, through
bench_kernel.py, or alone: `python benchmarks/bench_design.py [--no-questions]`).

Each command runs as the user runs it, in a folder of its own, timed on the wall clock; its
progress bars are counted from stderr (off a terminal each bar writes one "LABEL: N ... to
do" line at its start). The targets: `crw optimize` of the question-1 kind (f_c, A_m on a
10 x 6 grid) in 10 s, the README's `crw pareto` in 20 s, each with one progress bar, and
`make design` (`crw questions --answers ...`, all five) in 3 minutes. The table gives the
seconds and their ratio to the target (below 1 meets it); no assertion.
"""
import argparse
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CRW = str(Path(sys.executable).with_name("crw"))

#: The commands: what, its arguments (OUT replaced by the run's folder), target [s], and
#: whether it is held to one progress bar.
COMMANDS = (
    ("crw optimize of question 1's kind: f_c, A_m on a 10 x 6 grid, |u| <= 58 N",
     ["optimize", "--vary", "f_c=1.5:6", "--vary", "A_m=0.005:0.05", "--grid", "10", "6",
      "--u-max", "58", "--out", "OUT"], 10.0, True),
    ("the README's crw pareto: f_c in 2:3.2, 3 speeds, grid 4",
     ["pareto", "--vary", "f_c=2:3.2", "--speeds", "3", "--grid", "4", "--out", "OUT"],
     20.0, True),
    ("make design: crw questions, all five",
     ["questions", "--answers", "OUT/questions.json"], 180.0, False),
)

#: The line a progress bar writes at its start off a terminal (util.progress).
BAR = re.compile(r"^[^:\n]+: \d+ \S+ to do$", re.MULTILINE)


def run(argv: list[str]) -> tuple[float, int]:
    """Seconds of one command and the progress bars it showed."""
    with tempfile.TemporaryDirectory() as folder:
        args = [a.replace("OUT", folder) for a in argv]
        start = time.perf_counter()
        done = subprocess.run([CRW, *args], capture_output=True, text=True)
        seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"bench_design: crw {' '.join(args)} failed: {done.stderr[-400:]}")
    return seconds, len(BAR.findall(done.stderr))


def workload(questions: bool = True) -> str:
    """The markdown table of COMMANDS (the questions left out without ``questions``)."""
    rows = ["| command | time | target | ratio | progress bars |",
            "| --- | --- | --- | --- | --- |"]
    for what, argv, target, one_bar in COMMANDS:
        if argv[0] == "questions" and not questions:
            continue
        seconds, bars = run(argv)
        rows.append(f"| {what} | {seconds:.1f} s | {target:g} s | {seconds / target:.2f} | "
                    f"{bars}{' (one asked)' if one_bar else ''} |")
    return "\n".join(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-questions", action="store_true",
                    help="leave out `crw questions` (minutes)")
    print(workload(not ap.parse_args().no_questions))


if __name__ == "__main__":
    main()
