# The two commands that do everything on a fresh machine: `make sweep`, `make test`.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test derive sweep figures bench clean

# Reinstalling rebuilds the cffi kernel whenever its C or build files change.
$(STAMP): pyproject.toml setup.py build_ext.py generated/crw_model.c generated/crw_model.h \
		$(wildcard src/crw_sym/_c/*.c src/crw_sym/_c/*.h)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

test: $(STAMP)
	$(BIN)/python -m pytest -q

derive: $(STAMP)
	$(BIN)/python -m derive

figures: $(STAMP)
	$(BIN)/python -m crw_sym.figures out

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_kernel.py

sweep:
	@echo "make sweep: not yet -- the sweeps are issue 4." >&2
	@exit 1

clean:
	rm -rf $(VENV) build *.egg-info src/*.egg-info .pytest_cache
