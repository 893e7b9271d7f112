"""The numbers in docs/ are generated: the committed documents are what the code gives."""
from pathlib import Path

import pytest

from crw_sym.findings import PROCEDURES, document, summaries
from crw_sym.procedures import DEFAULT_BASE, DEFAULT_MASSES, procedure
from crw_sym.sweep import run_sweep

DOCS = Path(__file__).resolve().parent.parent / "docs"


@pytest.fixture(scope="module")
def sweep_stores(tmp_path_factory):
    """The stores of `make sweep` (procedures A, B and P on their defaults)."""
    out = tmp_path_factory.mktemp("sweep")
    for name in PROCEDURES:
        run_sweep(procedure(name), out / f"{name}.sqlite", masses=DEFAULT_MASSES[name],
                  base=DEFAULT_BASE[name], progress=False)
    return out


@pytest.mark.workflow
def test_results_md_is_what_the_sweep_gives_now(sweep_stores):
    """If this fails, run `make report` and commit docs/results.md."""
    assert (DOCS / "results.md").read_text() == document(summaries(sweep_stores))


@pytest.mark.workflow
def test_section_4_3s_ranges_for_the_lightest_mass_are_reproduced(sweep_stores):
    from crw_sym.findings import claims
    verdicts = {c.printed: c.verdict for c in claims(summaries(sweep_stores))}
    assert verdicts["1:1 entrainment appears for 0.097 <= phi <= 0.107 [rad]"] == "reproduced"
    assert verdicts["1:2 entrainment appears in the range of a small slope (phi <= 0.073 "
                    "[rad])"] == "reproduced"


@pytest.mark.workflow
def test_crw_report_writes_the_document(sweep_stores, tmp_path, capsys):
    from crw_sym.cli import main
    doc = tmp_path / "results.md"
    assert main(["report", "--out", str(sweep_stores), "--doc", str(doc)]) == 0
    assert doc.read_text() == document(summaries(sweep_stores))
    assert "written" in capsys.readouterr().out


def test_performance_md_is_what_make_bench_writes():
    """The numbers of docs/performance.md are measured, so only its make is checked: the
    header benchmarks/bench_report.py writes (machine, commit, date) and one section for
    each section benchmarks/bench_kernel.py writes, in its order. If this fails, run
    `make bench` and commit docs/performance.md."""
    import re
    bench = (DOCS.parent / "benchmarks" / "bench_kernel.py").read_text()
    wanted = re.findall(r'^\s+section\("([^"]+)"', bench, flags=re.MULTILINE)
    text = (DOCS / "performance.md").read_text()
    assert text.startswith("# Performance\n\nWritten by `make bench`")
    for field in ("- date: ", "- commit: ", "- machine: ", "- software: "):
        assert field in text
    assert wanted and re.findall(r"^## (.+)$", text, flags=re.MULTILINE) == wanted
