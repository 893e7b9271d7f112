# The two commands that do everything on a fresh machine: `make sweep`, `make test`.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
# Reinstalling rebuilds the cffi kernel whenever its C or build files change.
SOURCES := pyproject.toml setup.py build_ext.py $(wildcard generated/*) \
	$(wildcard src/crw_sym/_c/*.c src/crw_sym/_c/*.h)
RUNTIME := $(VENV)/.installed-runtime
# The folder of the sweep's stores and figures (tests/test_readme.py runs `make sweep` into
# a folder of its own with OUT=...).
OUT ?= out
TESTING := $(VENV)/.installed-test
C_FILES := $(wildcard src/crw_sym/_c/*.c) generated/crw_model.c generated/crw_sensitivity.c

.PHONY: test check lint derive sweep design report figures bench docs clean

$(VENV)/.created:
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	touch $@

# The package and its runtime dependencies only: what `make sweep` needs.
$(RUNTIME): $(VENV)/.created $(SOURCES)
	$(BIN)/python -m pip install --quiet -e .
	touch $@

# And the test extra (sympy, pytest, hypothesis, dask, mypy, ruff).
$(TESTING): $(RUNTIME)
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

# And the docs extra (sphinx, numpydoc, sphinx-gallery, myst-parser): what `make docs` needs.
DOCUMENTING := $(VENV)/.installed-docs
$(DOCUMENTING): $(TESTING)
	$(BIN)/python -m pip install --quiet -e '.[docs]'
	touch $@

# Debian's chromium, for tests/test_site.py (the site in a headless browser), where apt-get
# works (CI runs as root); elsewhere that test skips and says why.
CHROMIUM := $(VENV)/.chromium
$(CHROMIUM): $(VENV)/.created
	command -v chromium >/dev/null || (apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) || \
		echo "chromium not installable here: tests/test_site.py will skip"
	touch $@

# The tests run on every core (pytest-xdist), a test module's tests on one worker, so that
# its module-scoped fixtures are computed once. PARALLEL= runs them in this process.
PARALLEL ?= -n auto --dist loadfile

# Everything: the derivation, the kernel, the workflows, the README, the documentation
# site in a browser (under 10 minutes on 2 cores).
test: $(DOCUMENTING) $(CHROMIUM)
	$(BIN)/python -m pytest -q $(PARALLEL)

# The fast tier: everything but the regeneration of generated/, the long derivation and design
# checks and the command-line workflows (under a minute).
check: $(TESTING)
	$(BIN)/python -m pytest -q $(PARALLEL) -m "not slow and not workflow"

# ruff over the Python, mypy over the public API's type hints ([tool.mypy] files), the C
# compiler's warnings as errors over every C file.
lint: $(TESTING)
	$(BIN)/ruff check .
	$(BIN)/mypy
	for f in $(C_FILES); do \
		cc -std=c99 -O2 -Wall -Wextra -Werror -Igenerated -Isrc/crw_sym/_c -c $$f -o /dev/null \
			|| exit 1; \
	done

# generated/ from derive/, provenance.json last: the hashes of derive/'s sources and of
# what it wrote, which the fast tier holds generated/ to (tests/test_provenance.py).
# sympy's cache unbounded (DERIVE_ENV): the derivation asks for the same results again
# (a tenth less time, the same bytes; tests/test_generated.py derives likewise).
DERIVE_ENV := SYMPY_CACHE_SIZE=none
derive: $(TESTING)
	$(DERIVE_ENV) $(BIN)/python -m derive

# The main job: procedures A, B (four masses) and P into out/: stores, CSV, every figure
# (PNG at 300 dpi and PDF).
# Stores of an older code version are renamed aside, not reused and not deleted.
sweep: $(RUNTIME)
	$(BIN)/crw sweep --out $(OUT) --set-aside-stale --pdf

# The five design questions answered (minutes): docs/questions.json, which `crw report` reads.
design: $(RUNTIME)
	$(BIN)/crw questions --answers docs/questions.json

# docs/results.md from the stores of `make sweep` and the answers of `make design`
# (tests/test_docs.py holds it).
report: sweep
	$(BIN)/crw report --out $(OUT) --doc docs/results.md --answers docs/questions.json

# Redraw every figure from the stores in out/ without recomputing.
figures: $(RUNTIME)
	$(BIN)/crw plot --out $(OUT) --pdf

# heyoka, the peer the kernel is measured against, is the benchmark-only extra, from a wheel
# only (pyproject's pin): without it the bench fails, never runs without its peer rows.
# Prints the tables and writes them to docs/performance.md (machine, commit, date);
# perf and valgrind, where they work, add W's flat profile and instruction counts.
# A few minutes on 2 cores.
bench: $(TESTING)
	$(BIN)/python -m pip install --quiet --only-binary heyoka -e '.[bench]'
	$(BIN)/python benchmarks/bench_kernel.py

# The documentation site into docs/_build/html: the API reference from the docstrings, the
# gallery of examples/ (run now), the markdown documents; every warning is an error.
docs: $(DOCUMENTING)
	$(BIN)/python -m sphinx -W --keep-going -q -b html docs docs/_build/html

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info .pytest_cache docs/_build docs/generated \
		docs/auto_examples
