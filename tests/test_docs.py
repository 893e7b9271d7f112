"""The numbers in docs/ are generated: the committed documents are what the code gives."""
from pathlib import Path

import pytest

from crw_sym.design import answers
from crw_sym.plot import answers as answer_figures
from crw_sym.report.findings import PROCEDURES, document, summaries
from crw_sym.sweep.engine import run_sweep
from crw_sym.sweep.procedures import DEFAULT_BASE, DEFAULT_MASSES, procedure

DOCS = Path(__file__).resolve().parent.parent / "docs"


@pytest.fixture(scope="module")
def sweep_stores(tmp_path_factory):
    """The stores of `make sweep` (procedures A, B and P on their defaults)."""
    out = tmp_path_factory.mktemp("sweep")
    for name in PROCEDURES:
        run_sweep(procedure(name), out / f"{name}.sqlite", masses=DEFAULT_MASSES[name],
                  base=DEFAULT_BASE[name], progress=False)
    return out


ANSWERS = DOCS / "questions.json"
#: The question test_a_saved_answer_is_what_the_questions_give_now computes again.
RECOMPUTED = 5


@pytest.mark.workflow
def test_results_md_is_what_the_sweep_gives_now(sweep_stores):
    """If this fails, run `make report` and commit docs/results.md."""
    found = answers.load_answers(ANSWERS)
    assert (DOCS / "results.md").read_text() == document(summaries(sweep_stores), found,
                                                         answer_figures.names(found))


def test_the_saved_answers_are_of_the_code_as_it_is():
    """The design section's answers were computed by today's kernel and design code (a
    change to either makes them stale). If this fails, run `make design report` and
    commit docs/questions.json and docs/results.md."""
    assert answers.load_answers(ANSWERS)["fingerprint"] == answers.answers_fingerprint()


@pytest.mark.workflow
def test_a_saved_answer_is_what_the_questions_give_now():
    """One question computed again (the quick one, RECOMPUTED: level ground's search by the
    optimiser's grid and the walk search) gives its saved table as docs/results.md prints
    it (4 significant digits, so that another machine's last bits do not count)."""
    found = answers.as_saved(answers.answers((RECOMPUTED,), workers=2))
    saved = answers.load_answers(ANSWERS)
    assert answers.markdown_table(found["tables"][RECOMPUTED]) == \
        answers.markdown_table(saved["tables"][RECOMPUTED])


@pytest.mark.workflow
def test_section_4_3s_ranges_for_the_lightest_mass_are_reproduced(sweep_stores):
    from crw_sym.report.findings import claims
    verdicts = {c.printed: c.verdict for c in claims(summaries(sweep_stores))}
    assert verdicts["1:1 entrainment appears for 0.097 <= phi <= 0.107 [rad]"] == "reproduced"
    assert verdicts["1:2 entrainment appears in the range of a small slope (phi <= 0.073 "
                    "[rad])"] == "reproduced"


@pytest.mark.workflow
def test_crw_report_writes_the_document(sweep_stores, tmp_path, capsys):
    from crw_sym.cli.parser import main
    doc = tmp_path / "results.md"
    assert main(["report", "--out", str(sweep_stores), "--doc", str(doc)]) == 0
    assert doc.read_text() == document(summaries(sweep_stores))
    assert "written" in capsys.readouterr().out
    assert main(["report", "--out", str(sweep_stores), "--doc", str(doc), "--answers",
                 str(ANSWERS)]) == 0
    found = answers.load_answers(ANSWERS)
    assert doc.read_text() == document(summaries(sweep_stores), found,
                                       answer_figures.names(found))
    assert all((tmp_path / name).stat().st_size > 0 for name in answer_figures.names(found))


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
