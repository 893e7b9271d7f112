"""Run in the runtime-only venv of .ci/package_check.sh, outside the tree: every module of
the installed crw_sym imports and a small design optimisation runs (the optimiser imports
scipy only where it calls it), the declared runtime dependencies are exactly the installed
distributions those reach (nothing declared goes unused), and the kernel is the one the
tree's generated/ and C describe (argv[1], build_ext.code_version())."""
import importlib
import importlib.metadata as metadata
import io
import pkgutil
import re
import sys
import tempfile
from pathlib import Path

import crw_sym
from crw_sym import read_sweep
from crw_sym.core.kernel import CODE_VERSION
from crw_sym.plot.animate import ffmpeg
from crw_sym.sweep.engine import run_sweep
from crw_sym.sweep.procedures import procedure
from crw_sym.util.progress import Progress

# Every module of every subpackage; a __main__ runs the command, so it is not imported.
modules = [m.name for m in pkgutil.walk_packages(crw_sym.__path__, "crw_sym.")
           if not m.name.endswith(".__main__")]
for name in modules:
    importlib.import_module(name)

best = crw_sym.optimize("speed", {"f_c": (2.0, 3.2)}, constraints={"u_max": 56.0}, grid=3,
                        workers=1)
if "force" not in best.active:
    sys.exit(f"package check: the small optimisation ended with {best.active}, not the force")

# The lazily imported dependencies, each on the path that needs it: a small sweep read back
# as a DataFrame (pandas), the ffmpeg that imageio-ffmpeg ships for the MP4 films, and a
# progress bar on a terminal (tqdm).
with tempfile.TemporaryDirectory() as folder:
    store = Path(folder) / "A.sqlite"
    run_sweep(procedure("A", start=2.9, stop=3.0, step=0.1, t_transient=10.0, n_steps=3), store,
              masses=(1.0,), progress=False)
    if len(read_sweep(store).index) != 6:
        sys.exit("package check: read_sweep of a 2-run, 3-step sweep is not 6 rows")
if not Path(ffmpeg()).is_file():
    sys.exit("package check: imageio-ffmpeg's ffmpeg is missing")


class Terminal(io.StringIO):
    """A stream that says it is a terminal: the progress bar is tqdm's there."""

    def isatty(self):
        return True


# tqdm, imported only where a bar is drawn on a terminal
screen = Terminal()
bar = Progress(3, "package check", stream=screen)
bar.update(3)
bar.close()
if "3/3" not in screen.getvalue():
    sys.exit(f"package check: the terminal's progress bar drew {screen.getvalue()!r}")

declared = {re.match(r"[A-Za-z0-9_.-]+", r)[0].lower()
            for r in metadata.requires("crw-sym") if "extra ==" not in r}
owners = metadata.packages_distributions()
reached = {d.lower() for name in list(sys.modules) for d in owners.get(name.partition(".")[0], ())}
unused = sorted(declared - reached)
problems = [f"declared but never imported: {unused}"] if unused else []
if not crw_sym.__file__.startswith(sys.prefix):
    problems.append(f"crw_sym imported from {crw_sym.__file__}, not from the venv {sys.prefix}")
if CODE_VERSION != sys.argv[1]:
    problems.append(f"the installed kernel is code version {CODE_VERSION}, the tree {sys.argv[1]}")
if problems:
    sys.exit("package check: " + "; ".join(problems))
print(f"package check: {len(modules)} modules of crw_sym {crw_sym.__version__} import with "
      f"{sorted(declared)} alone; code version {CODE_VERSION}")
