"""docs/performance.md: the sections of `make bench` under a header that says on what
machine, at which commit and when they were measured; written atomically (a temporary
file in docs/, renamed into place)."""
import os
import platform
import subprocess
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

from crw_sym.util.files import atomic_output

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "performance.md"


def _git(*args):
    out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=False)
    return out.stdout.strip() if out.returncode == 0 else ""


def _cpu():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(package):
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "not installed"


#: What each section of benchmarks/bench_kernel.py measures, and how it relates to the
#: times `make sweep` prints ("sweep X s, with figures Y s").
GUIDE = {
    "Workload W": "one 120 s run from Python, the CPU time of the call alone, its steps "
                  "recorded from 100 s on. Every run of `make sweep` is of this kind (100 s "
                  "of transient, then 20 recorded steps), so W is the unit its times are "
                  "made of.",
    "A batch of W": "simulate_many over 100 such runs, in one process, with no store: what "
                    "the sweep's workers do between two commits. Each thread takes batches "
                    "of 16 runs and advances them four at a time, their series computed "
                    "together in the lanes of one vector (kernel.run_batch), as heyoka's "
                    "batch mode advances its SIMD lanes.",
    "Where W's time goes": "W in a C driver with no Python, every step recorded, split into "
                           "the kernel's parts.",
    "Sweep": "procedures A and B (888 runs), each integrated once at rtol 1e-9 on every "
             "core in one process, and nothing else. `make sweep`'s X is more: the process "
             "starting and importing, procedure P, every run confirmed at a 100x tighter "
             "tolerance (tighter still where the two disagree), the Lyapunov exponent of "
             "every unlocked run, one store commit per run and the CSV export; its Y adds "
             "the 14 figures at 300 dpi with their PDFs, most of a first run's time. A second "
             "`make sweep` computes and draws nothing and prints seconds of checking only.",
    "Gaits": "each operation alone, in one process, beside the brute force it replaces; "
             "`make sweep` runs none of them.",
    "Design": "one evaluation of what the optimiser asks at a gait, and one optimisation; "
              "`make design` runs many such optimisations, `make sweep` none.",
    "Design commands": "`crw optimize`, the README's `crw pareto` and `make design` (`crw "
                       "questions`, all five) as a user runs them, each in a process of its "
                       "own, on the wall clock, against its time target, with the progress "
                       "bars it showed.",
}


def guide():
    """The list of what each section measures (GUIDE), for the header."""
    return "\n".join(f"- {title}: {text}" for title, text in GUIDE.items())


def header():
    """Machine, commit and date of this measurement."""
    commit = _git("rev-parse", "--short=12", "HEAD") or "unknown"
    changed = _git("status", "--porcelain", "--untracked-files=no", "--", ".",
                   f":!{DOC.relative_to(ROOT).as_posix()}")
    dirty = " (with uncommitted changes)" if changed else ""
    cc = subprocess.run(["gcc", "--version"], capture_output=True, text=True, check=False)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return "\n".join([
        "# Performance",
        "",
        ("Written by `make bench` (benchmarks/bench_kernel.py); do not edit. Times are medians "
        "over repeats, the rows of one table measured in interleaved rounds, so that a busy "
        "machine slows them alike; ratios are taken against the strongest peer row only."),
        "",
        "What each section measures, and how it relates to what `make sweep` prints:",
        "",
        guide(),
        "",
        f"- date: {datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC",
        f"- commit: {commit}{dirty}",
        (f"- machine: {_cpu()}, {os.cpu_count()} cores, {platform.system()} "
        f"{platform.release()}; load average {load:.2f} at the start"
        + (" (other work was running: these numbers move by tens of percent between runs; "
           "regenerate on a quiet machine)" if load >= 1.0 else "")),
        (f"- software: Python {platform.python_version()}, numpy {_version('numpy')}, "
        f"scipy {_version('scipy')}, heyoka {_version('heyoka')}, "
        f"{(cc.stdout.splitlines() or ['gcc: unknown'])[0]}"),
    ])


def write(sections):
    """docs/performance.md from [(title, markdown)], atomically; its path."""
    text = header() + "".join(f"\n\n## {title}\n\n{body}" for title, body in sections) + "\n"
    DOC.parent.mkdir(exist_ok=True)
    with atomic_output(DOC, name="performance") as tmp:
        tmp.write_text(text)
    return DOC
