"""Every script of examples/ runs to its end, and the notebook's code cells run in order."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.workflow
@pytest.mark.parametrize("script", sorted(p.name for p in EXAMPLES.glob("*.py")))
def test_the_example_runs(script, tmp_path):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), str(tmp_path)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip()


@pytest.mark.workflow
def test_the_notebook_runs(tmp_path, monkeypatch):
    import matplotlib
    matplotlib.use("Agg")                   # the notebook's inline plots, off screen here
    monkeypatch.chdir(tmp_path)
    notebook = json.loads((EXAMPLES / "notebook.ipynb").read_text())
    namespace = {}
    for cell in notebook["cells"]:
        if cell["cell_type"] == "code":
            exec(compile("".join(cell["source"]), "notebook.ipynb", "exec"), namespace)
    assert namespace["run"].success and np_all_inside(namespace["gait"].multipliers)


def np_all_inside(multipliers):
    return all(abs(mu) < 1 for mu in multipliers)


def test_the_notebook_is_kept_with_its_outputs():
    """Every code cell of the notebook carries the outputs of its last run (`jupyter
    execute --inplace examples/notebook.ipynb`, with the [notebook] extra)."""
    notebook = json.loads((EXAMPLES / "notebook.ipynb").read_text())
    code = [c for c in notebook["cells"] if c["cell_type"] == "code"]
    assert code and all(c["outputs"] and c["execution_count"] for c in code)
    assert any(o.get("data", {}).get("image/png") for c in code for o in c["outputs"])
