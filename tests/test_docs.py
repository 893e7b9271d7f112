"""The numbers in docs/ are generated: the committed documents are what the code gives."""
from pathlib import Path

import pytest

from crw_sym.design import answers
from crw_sym.plot import answers as answer_figures
from crw_sym.report.findings import document, summaries

DOCS = Path(__file__).resolve().parent.parent / "docs"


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
    from crw_sym.cli import main
    doc = tmp_path / "results.md"
    assert main(["report", "--out", str(sweep_stores), "--doc", str(doc)]) == 0
    assert doc.read_text() == document(summaries(sweep_stores))
    printed = capsys.readouterr().out
    assert "written" in printed and "left out: the design section" in printed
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


def test_performance_md_says_what_every_section_measures_beside_make_sweep():
    """benchmarks/bench_report.py's header explains every section bench_kernel.py
    writes, and how the sweep's time relates to the two times `make sweep` prints."""
    import re
    import sys
    sys.path.insert(0, str(DOCS.parent / "benchmarks"))
    import bench_report
    bench = (DOCS.parent / "benchmarks" / "bench_kernel.py").read_text()
    wanted = re.findall(r'^\s+section\("([^"]+)"', bench, flags=re.MULTILINE)
    assert list(bench_report.GUIDE) == wanted
    assert "make sweep" in bench_report.GUIDE["Sweep"] and "figures" in bench_report.GUIDE["Sweep"]
    assert bench_report.guide() in bench_report.header()


@pytest.mark.workflow
def test_results_md_opens_with_prose_and_its_tables_fit_a_page(sweep_stores):
    """A summary in prose before any table; tables of at most 10 columns, none of them
    all "-"; no issue numbers in the document's own headings; ratios with a shared factor
    explained."""
    text = document(summaries(sweep_stores))
    lines = text.splitlines()
    first_table = next(i for i, line in enumerate(lines) if line.startswith("|"))
    assert lines.index("## Summary") < first_table
    assert all(w in text for w in ("What the paper claims", "What the model reproduces",
                                   "What differs, and why", "Beyond the paper"))
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in lines
            if line.startswith("|") and not line.startswith("|---")]
    assert max(len(r) for r in rows) <= 10
    tables, current = [], []
    for line in lines + [""]:
        if line.startswith("|") and not line.startswith("|---"):
            current.append([c.strip() for c in line.strip("|").split("|")])
        elif current and not line.startswith("|"):
            tables.append(current)
            current = []
    for table in tables:
        for column in zip(*table[1:]):
            assert set(column) != {"-"}, table[0]
    assert not any(line.startswith("#") and "issue" in line for line in lines)
    assert "4:8 (a 1:2 lock of period 4 steps)" in text or "4:8" not in text


def test_crw_report_reads_the_answers_beside_the_document_by_default(tmp_path):
    from crw_sym.report.findings import find_answers
    doc = tmp_path / "results.md"
    assert find_answers(doc) == (None, find_answers(doc)[1]) and "left out" in \
        find_answers(doc)[1]
    (tmp_path / "questions.json").write_text("{}")
    assert find_answers(doc) == (tmp_path / "questions.json", "")
    assert find_answers(doc, ANSWERS) == (ANSWERS, "")
