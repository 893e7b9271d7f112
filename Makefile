# The two commands that do everything on a fresh machine: `make sweep`, `make test`.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test derive sweep figures bench clean

# Reinstalling rebuilds the cffi kernel whenever its C or build files change.
$(STAMP): pyproject.toml setup.py build_ext.py $(wildcard generated/*) \
		$(wildcard src/crw_sym/_c/*.c src/crw_sym/_c/*.h)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

test: $(STAMP)
	$(BIN)/python -m pytest -q

derive: $(STAMP)
	$(BIN)/python -m derive

# The main job: procedures A, B (four masses) and P into out/: stores, CSV, every figure.
# Stores of an older code version are renamed aside, not reused and not deleted.
sweep: $(STAMP)
	$(BIN)/crw sweep --out out --set-aside-stale

# Redraw every figure from the stores in out/ without recomputing.
figures: $(STAMP)
	$(BIN)/crw plot --out out

# heyoka is a benchmark-only extra: the bench runs without it if it cannot be installed.
bench: $(STAMP)
	$(BIN)/python -m pip install --quiet 'heyoka>=7' || echo "bench: heyoka not installable, skipped"
	$(BIN)/python benchmarks/bench_kernel.py

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info .pytest_cache
