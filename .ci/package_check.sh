#!/usr/bin/env bash
# The release as a user gets it: the sdist, a wheel built from that sdist (so a file missing
# from MANIFEST.in fails here), installed into a fresh venv of the runtime dependencies only,
# and used from a folder outside the tree: `crw --version`, every command's --help, a short
# `crw simulate`, crw_sym.simulate from Python, every module imported.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
PYTHON=${PYTHON:-python3}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

"$PYTHON" -m venv "$WORK/tools"
"$WORK/tools/bin/python" -m pip install --quiet build cffi
# What the installed kernel must report: the hash of the tree's generated/ and C.
CODE_VERSION=$("$WORK/tools/bin/python" -c 'import build_ext; print(build_ext.code_version())')
# The sdist from the files git knows (tracked, or new and not ignored) alone: an egg-info left
# by `pip install -e .` lists every file in its SOURCES.txt, which setuptools would add.
mkdir "$WORK/tree"
git ls-files -z --cached --others --exclude-standard | tar --null -T - -cf - | tar -xf - -C "$WORK/tree"
"$WORK/tools/bin/python" -m build --sdist --outdir "$WORK/dist" "$WORK/tree"
SDIST=$(ls "$WORK"/dist/crw_sym-*.tar.gz)
"$WORK/tools/bin/python" -m build --wheel --outdir "$WORK/dist" "$SDIST"
WHEEL=$(ls "$WORK"/dist/crw_sym-*.whl)
case "$WHEEL" in
    *-cp310-abi3-*) ;;
    *) echo "package check: $WHEEL is not an abi3 wheel for CPython >= 3.10" >&2; exit 1 ;;
esac

START=$SECONDS
"$PYTHON" -m venv "$WORK/runtime"
"$WORK/runtime/bin/python" -m pip install --quiet "$WHEEL"
RUNTIME="the runtime-only venv: $((SECONDS - START)) s to create and install, $(du -sh "$WORK/runtime" | cut -f1)"

mkdir "$WORK/elsewhere"
cd "$WORK/elsewhere"
export PATH="$WORK/runtime/bin:$PATH" MPLBACKEND=Agg
VERSION=$(python -c "import importlib.metadata as m; print(m.version('crw-sym'))")
crw --version | grep -qxF -e "crw $VERSION" -e "$VERSION" \
    || { echo "package check: crw --version does not print $VERSION" >&2; exit 1; }
for command in $(crw --help | grep -o '{[a-z,]*}' | head -1 | tr -d '{}' | tr ',' ' '); do
    crw "$command" --help > /dev/null
done
crw simulate --t-end 2
python -c "
from crw_sym import Params, simulate
run = simulate(Params(f_c=3.0), 5.0)
assert run.success and len(run.steps) > 0, run
print(run)"
python "$ROOT/.ci/runtime_imports.py" "$CODE_VERSION"
echo "package check: $(basename "$SDIST") -> $(basename "$WHEEL"), installed and run ($RUNTIME)"
echo "package check: $SECONDS s in all"
