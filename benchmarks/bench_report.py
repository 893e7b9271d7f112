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
