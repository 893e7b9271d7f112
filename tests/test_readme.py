"""Every line of the README works as written: its fenced sh and python blocks run, in
order, in a folder laid out as `make sweep` leaves the repository (out/ with the stores of
procedures A, B and P, docs/questions.json); `make` lines run in the repository with
their output folder (OUT) in that one."""
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()

#: The lines that are not run here, and why.
NOT_RUN = {"make test": "the suite this test is part of"}


def blocks():
    """The README's fenced blocks, as (language, text), in order."""
    return re.findall(r"^```(sh|python)\n(.*?)^```", README, re.S | re.M)


def lines():
    """Every line to run: ("sh", a command without its comment) or ("python", a block)."""
    found = []
    for lang, text in blocks():
        if lang == "python":
            found.append(("python", text))
            continue
        for line in text.splitlines():
            words = shlex.split(line, comments=True)
            if words and " ".join(words) not in NOT_RUN:
                found.append(("sh", " ".join(shlex.quote(w) for w in words)))
    return found


@pytest.fixture(scope="module")
def folder(sweep_stores, tmp_path_factory):
    """A fresh folder as `make sweep` leaves the repository: out/ and docs/questions.json."""
    root = tmp_path_factory.mktemp("readme")
    shutil.copytree(sweep_stores, root / "out")
    (root / "docs").mkdir()
    shutil.copy(ROOT / "docs" / "questions.json", root / "docs")
    return root


def _run(command, cwd, env):
    return subprocess.run(command, shell=True, cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=600)


@pytest.mark.parametrize("kind, text", lines(), ids=lambda v: str(v).splitlines()[0][:60])
def test_the_readme_line_runs_as_written(kind, text, folder):
    env = {"PATH": f"{Path(sys.executable).parent}:/usr/bin:/bin", "HOME": str(folder),
           "MPLBACKEND": "Agg", "OUT": str(folder / "out")}
    if kind == "python":
        script = folder / "readme.py"
        script.write_text(text)
        done = _run(f"{shlex.quote(sys.executable)} readme.py", folder, env)
    elif text.startswith("pip install"):
        pyproject = (ROOT / "pyproject.toml").read_text()
        for extra in re.findall(r"\[(\w+)\]", text):     # an extra the project declares
            assert re.search(rf"^{extra} = \[", pyproject, re.M), text
        return                                   # installing is what the Makefile does
    elif text.startswith("make "):
        done = _run(text, ROOT, env)
    else:
        done = _run(text, folder, env)
    assert done.returncode == 0, f"{text}\n{done.stdout[-2000:]}\n{done.stderr[-2000:]}"


def test_crw_report_as_the_readme_gives_it_keeps_the_design_section(folder):
    """`crw report --out out` rewrote docs/results.md without its design section once; it
    reads docs/questions.json beside the document by default."""
    doc = folder / "docs" / "results.md"
    if not doc.exists():
        pytest.skip("the README line of crw report has not run")
    assert "## The design questions" in doc.read_text()


def test_the_readme_is_short_and_every_line_is_run_or_said_why_not():
    assert len(README.splitlines()) <= 150
    run = {text for _, text in lines()}
    commands = {" ".join(shlex.split(line, comments=True)) for lang, text in blocks()
                if lang == "sh" for line in text.splitlines()} - {""}
    assert commands - {" ".join(shlex.split(t)) for t in run if not t.startswith("#")} \
        <= set(NOT_RUN)
