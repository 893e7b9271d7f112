"""The map of the tests.

- tests/support/: the independent oracles the tests hold the code against:
  paper_printed.py (the paper's equations typed by hand from the print),
  reference.py (a scipy simulator built from them) and push_off.py (a push-off drive on
  level ground run on them). Importable here as ``paper_printed``, ``reference`` and
  ``push_off``.
- test_paper_equations, test_derivation, test_generated, test_full_model: derive/ and
  generated/ against the print, a second derivation route and sympy; test_provenance:
  generated/ against the hashes `make derive` recorded of it and of derive/ (fast tier).
- test_dop853, test_taylor, test_kernel, test_reference, test_exact_tracking,
  test_limits, test_simulate, test_fast_gaits: the kernel against the oracles, by
  convergence, on both integration paths; test_sensitivity: the parameter sensitivities
  of gaits against central differences.
- test_energy_balance: each step's kinetic energy against gravity's work, the actuator's
  work and the impact loss (derive/energy.py) on both paths, and the efficiency fields of
  the step record against the dense samples; test_efficiency: a gait's and a run's
  efficiency (crw_sym.core.efficiency) and the sweep's records of it; test_drives: the
  spring-damper and phase-reset drives, each with an exact check; test_autonomous: their
  gaits of free period, the return map's block structure, the multipliers;
  test_level_ground: level ground's impact loss and work split against the kernel, the
  bound's building blocks against simulated steps, a push-off gait the bound must admit;
  test_fourier: the Fourier drive (its L_d and u against the formula, the phase reset as
  its special case, its sensitivities) and its level-ground gaits (design.level_gait).
- test_descriptors, test_orbits, test_basins, test_sweep, test_tongues,
  test_hysteresis, test_figures: the paper's procedures and what they show.
- test_design, test_design_cli: the design optimiser on problems with known answers
  (the active limit, its KKT multiplier against a finite difference), its determinism
  and its refusals; `crw optimize` and `crw pareto` end to end (marker ``workflow``).
- test_cli, test_workflows, test_dask, test_docs, test_examples, test_readme: the command
  line, the workflows, the generated docs, the examples and every line of the README end
  to end (marker ``workflow``); test_reprs: the result objects' reprs;
  test_hostile_inputs, test_properties, test_files, test_progress: bad input, random
  input, outputs that are never destroyed; test_faults, test_locks: faults from outside
  (a full tmpfs, byte flips, altered stores and answers, kills) and the store's lock.

Tiers: ``make check`` leaves out the markers ``slow`` (regenerating generated/, the
long derivation and design checks) and ``workflow``; ``make test`` runs everything.
"""
import os
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).with_name("support")))


@pytest.fixture(scope="session")
def sweep_stores(tmp_path_factory):
    """The stores of `make sweep` (procedures A, B and P on their defaults), computed once
    a run for the tests of the documents and of the README, which only read them: the
    workers of pytest-xdist share them (in the run's own temporary folder, the first to
    ask computes them under a lock while the others wait)."""
    from crw_sym.report.findings import PROCEDURES
    from crw_sym.sweep.engine import run_sweep
    from crw_sym.sweep.procedures import DEFAULT_BASE, DEFAULT_MASSES, procedure
    from crw_sym.util.locks import lock
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent                      # the run's folder, beside each worker's
    out, done = root / "sweep", root / "sweep.done"
    with open(root / "sweep.lock", "ab") as held:
        lock(held)
        if not done.exists():
            shutil.rmtree(out, ignore_errors=True)      # of a worker that died half way
            out.mkdir()
            for name in PROCEDURES:
                run_sweep(procedure(name), out / f"{name}.sqlite", masses=DEFAULT_MASSES[name],
                          base=DEFAULT_BASE[name], progress=False)
            done.touch()
    return out

#: Modules whose every test is a command-line workflow end to end, and single tests that
#: run the command line in processes of their own.
WORKFLOW_MODULES = {"test_cli", "test_workflows", "test_dask", "test_tongues", "test_design_cli",
                    "test_readme"}
WORKFLOW_TESTS = {"test_a_sweep_killed_mid_way_resumes_with_every_point_exactly_once",
                  "test_two_sweeps_on_one_store_compute_every_point_once_and_end_cleanly"}
#: Modules of symbolic checks (sympy over the whole model) and of the design method's
#: envelope theorems (a dozen optimisations), and single long tests.
SLOW_MODULES = {"test_derivation", "test_generated", "test_full_model", "test_design_edges"}
SLOW_TESTS = {"test_the_taylor_coefficients_solve_the_zero_dynamics_order_by_order",
              "test_the_taylor_basis_of_v_is_the_series_of_eq_25_along_its_two_odes",
              "test_the_structure_the_sensitivities_rely_on_is_proved_exactly",
              "test_the_prototypes_fastest_gait_is_no_slower_under_a_looser_force_limit"}


#: The modules that take longest (seconds of a whole run), longest first: the workers
#: (pytest-xdist, a module to a worker, in the order of the collection: pyproject's
#: --no-loadscope-reorder) start them first, so that the run does not end on one worker
#: busy with a long module while the other has nothing left.
LONGEST_FIRST = ("test_generated", "test_no_missed_event", "test_readme", "test_figures",
                 "test_design_edges", "test_derivation", "test_cli", "test_taylor",
                 "test_sweep", "test_properties", "test_site", "test_design_cli", "test_dask",
                 "test_docs", "test_faults")


def _module(item):
    return item.module.__name__.rsplit(".", 1)[-1]


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = _module(item)
        if module in WORKFLOW_MODULES or item.originalname in WORKFLOW_TESTS:
            item.add_marker(pytest.mark.workflow)
        if module in SLOW_MODULES or item.originalname in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
    # A stable sort: the tests of a module stay together and in their order.
    rank = {name: k for k, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(_module(item), len(rank)))
