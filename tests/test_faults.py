"""Faults from outside: a full disk, damaged and foreign stores and answers, results of
several files interrupted half way, a kill that leaves temporary files. Each ends in one
line naming the file and what is wrong, exit status 1, and leaves what was there whole."""
import json
import os
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from crw_sym.cli import main
from crw_sym.io import results
from crw_sym.io.store import Store, StoreError
from crw_sym.sweep.engine import run_sweep
from crw_sym.sweep.procedures import procedure
from crw_sym.util import files

SMALL = procedure("A", start=2.9, stop=3.1, step=0.1, t_transient=5.0, n_steps=3)


def status_and_error(argv, capsys):
    """main(argv)'s exit status and the last line it printed on stderr."""
    status = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    return status, err[-1] if err else ""


def one_line(line, *words):
    """An expected failure: one line of at most 200 characters, no traceback, saying
    ``words``."""
    assert len(line) <= 200 and "Traceback" not in line and "bug" not in line, line
    assert all(w in line for w in words), line


@pytest.fixture
def small_disk(tmp_path):
    """A 1 MB tmpfs (root only; skipped where it cannot be mounted), unmounted after."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs",
                                            str(disk)], capture_output=True).returncode:
        pytest.skip("no tmpfs can be mounted here (needs root)")
    yield disk
    subprocess.run(["umount", "-l", str(disk)], check=False)


def fill(disk):
    """Fill ``disk`` to the last byte."""
    for name, chunk in (("filler", 4096), ("filler2", 1)):
        try:
            with open(disk / name, "wb", buffering=0) as f:
                while True:
                    f.write(b"\0" * chunk)
        except OSError:
            pass


def test_a_full_disk_leaves_the_earlier_result_whole_and_says_which_file(small_disk, capsys):
    """`crw orbit --out` once, the disk filled, then the same again: the first file stays."""
    argv = ["orbit", "-q", "--set", "f_c=3", "--out", str(small_disk)]
    assert main(argv) == 0
    capsys.readouterr()
    saved = next(small_disk.glob("gait_*.sqlite"))
    before = saved.read_bytes()
    fill(small_disk)
    status, line = status_and_error(argv, capsys)
    assert status == 1
    one_line(line, str(saved), "cannot be written")
    assert saved.read_bytes() == before and results.load(saved).kind == "gait"
    assert not list(small_disk.glob(".*tmp*"))


def test_a_full_disk_mid_sweep_ends_in_one_line_and_the_store_resumes(small_disk, tmp_path,
                                                                      capsys):
    store = small_disk / "A.sqlite"
    run_sweep(SMALL, store, masses=(1.0,), progress=False)
    fill(small_disk)
    argv = ["sweep", "-q", "--no-figures", "--procedures", "A", "--start", "2.9", "--stop",
            "3.3", "--step", "0.1", "--transient", "5", "--steps", "3", "--masses", "1.0",
            "0.5", "--out", str(small_disk)]
    status, line = status_and_error(argv, capsys)
    assert status == 1
    one_line(line, "A.sqlite")
    with Store(store, verify="full") as s:
        assert len(s.runs()) >= 3                   # every run committed before is kept
    (small_disk / "filler").unlink()
    assert main(argv) == 0                          # and the sweep resumes
    with Store(store, verify="full") as s:
        assert len(s.runs()) == 10


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    path = tmp_path_factory.mktemp("stores") / "A.sqlite"
    run_sweep(SMALL, path, masses=(0.5, 1.0), progress=False)
    return path


def damaged(store, tmp_path):
    """A copy of ``store`` with 8 bytes flipped, from 300 B before its end (the first
    damage reported) back to the first offset where the flip changes what the store
    holds."""
    size = store.stat().st_size
    for back in range(300, size, 97):
        copy = tmp_path / "A.sqlite"
        shutil.copy(store, copy)
        with open(copy, "r+b") as f:
            f.seek(size - back)
            chunk = f.read(8)
            f.seek(size - back)
            f.write(bytes(b ^ 0xFF for b in chunk))
        try:
            Store(copy, verify="full").close()
        except StoreError:
            return copy
    pytest.fail("no offset damages the store")


def test_a_damaged_store_is_refused_by_export_and_a_resumed_sweep(store, tmp_path, capsys):
    copy = damaged(store, tmp_path)
    before = copy.read_bytes()
    status, line = status_and_error(["export", str(copy), "-o", str(tmp_path / "A.csv")],
                                    capsys)
    assert status == 1
    one_line(line, str(copy))
    assert "damaged" in line or "altered" in line or "malformed" in line, line
    assert not (tmp_path / "A.csv").exists()
    with pytest.raises(StoreError, match="damaged|altered|malformed"):
        run_sweep(SMALL, copy, masses=(0.5, 1.0, 2.0), progress=False)
    assert copy.read_bytes() == before


@pytest.mark.parametrize("offset", [1024, 2048 + 100, 4096 + 8,
                                    0, 16, 28, 96, 100, 8192 + 4, 3 * 4096 + 40, 10**9])
def test_a_damaged_page_anywhere_is_one_line_in_every_reader(store, tmp_path, offset, capsys):
    """Export and report check in full, plot (which opens the stores often) quickly."""
    copy = tmp_path / "A.sqlite"
    shutil.copy(store, copy)
    with open(copy, "r+b") as f:
        f.seek(min(offset, store.stat().st_size - 16))
        f.write(os.urandom(16))
    status, line = status_and_error(["export", str(copy)], capsys)
    assert status in (0, 1), line                   # a flip in free space reads as before
    if status == 0:
        return
    one_line(line, str(copy))
    status, line = status_and_error(["report", "--out", str(tmp_path), "--doc",
                                     str(tmp_path / "r.md")], capsys)
    assert status == 1 and not (tmp_path / "r.md").exists()
    one_line(line)


def altered(store, tmp_path, statement):
    copy = tmp_path / "A.sqlite"
    shutil.copy(store, copy)
    with sqlite3.connect(copy) as db:
        db.execute(statement)
    db.close()
    return copy


@pytest.mark.parametrize("statement, words", [
    ("ALTER TABLE steps RENAME COLUMN psi_vertical_1 TO psi_one", "psi_vertical_1"),
    ("UPDATE meta SET value = '[1, 2]' WHERE name = 'identity'", "varied"),
    ("UPDATE meta SET value = 'not json' WHERE name = 'identity'", "varied"),
    # fourth round: JSON nested past Python's stack was a RecursionError, a traceback
    (f"UPDATE meta SET value = '{'[' * 100000}' WHERE name = 'identity'", "varied"),
    ("DROP TABLE steps", "not a crw store"),
])
def test_an_altered_store_is_not_a_crw_store(store, tmp_path, statement, words, capsys):
    copy = altered(store, tmp_path, statement)
    status, line = status_and_error(["export", str(copy)], capsys)
    assert status == 1
    one_line(line, str(copy), words)


@pytest.mark.parametrize("text, words", [
    ("[1, 2]", "not the answers"),
    ('{"fingerprint": "x"}', "not the answers"),
    ('{"fingerprint": "x", "tables": {"3": "rows"}}', "not the answers"),
    ('{"fingerprint": "x", "tables": {"9": []}}', "not the answers"),
    ('{"fingerprint": "x", "tables": {"3": ["a"]}}', "not the answers"),
    ('{"fingerprint": ', "is not JSON"),
    ("\udcff", "is not JSON"),
    ("[" * 100000, "is not JSON (maximum recursion depth"),       # fourth round: a traceback
])
def test_foreign_answers_are_one_line_naming_the_file(store, tmp_path, text, words, capsys):
    answers = tmp_path / "q.json"
    answers.write_bytes(text.encode("utf-8", "surrogateescape"))
    status, line = status_and_error(["report", "--out", str(store.parent), "--doc",
                                     str(tmp_path / "r.md"), "--answers", str(answers)],
                                    capsys)
    assert status == 1
    one_line(line, str(answers), words)
    assert not (tmp_path / "r.md").exists()


def test_the_report_never_writes_over_its_answers(store, tmp_path, capsys):
    answers = tmp_path / "q.json"
    answers.write_text('{"fingerprint": "x", "tables": {}}')
    status, line = status_and_error(["report", "--out", str(store.parent), "--doc",
                                     str(answers), "--answers", str(answers)], capsys)
    assert status == 1
    one_line(line, "is the input")
    assert answers.read_text() == '{"fingerprint": "x", "tables": {}}'


def test_stale_answers_and_missing_questions_are_marked_in_the_design_section():
    from crw_sym.design.answers import design_report
    text = design_report({"fingerprint": "0123", "tables": {3: [{"a": 1.0}]}})
    assert "**Stale:** these answers were computed by other code (fingerprint 0123" in text
    assert "Not answered in these answers: question 1, 2, 4, 5" in text


def test_a_store_of_another_code_version_is_marked_stale_in_the_report(store, tmp_path):
    from crw_sym.report.findings import marked_stale, stale_stores
    for name in ("A", "B", "P"):
        shutil.copy(store, tmp_path / f"{name}.sqlite")
    assert marked_stale("# T\nbody", stale_stores(tmp_path)) == "# T\nbody"
    with sqlite3.connect(tmp_path / "B.sqlite") as db:
        db.execute("UPDATE meta SET value = 'old+0.0' WHERE name = 'code_version'")
    db.close()
    text = marked_stale("# T\nbody", stale_stores(tmp_path))
    assert text.startswith("# T\n\n**Stale:**") and "B.sqlite (old+0.0)" in text
    assert "A.sqlite" not in text


def test_the_files_of_a_design_command_are_published_as_one_unit(tmp_path, monkeypatch):
    """An interruption while the files are written leaves every old one, none new."""
    out = tmp_path / "out"
    out.mkdir()
    for name in ("r.json", "r.csv", "r.png"):
        (out / name).write_text("old")
    with pytest.raises(KeyboardInterrupt), files.published_together(out) as stage:
        (stage / "r.json").write_text("new")
        (stage / "r.csv").write_text("new")
        raise KeyboardInterrupt                     # before the figure
    assert sorted(p.read_text() for p in out.iterdir()) == ["old"] * 3
    with files.published_together(out) as stage:
        for name in ("r.json", "r.csv", "r.png"):
            (stage / name).write_text("new")
    assert sorted(p.read_text() for p in out.iterdir()) == ["new"] * 3


def dead_pid():
    """The id of a process that has ended."""
    p = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                       capture_output=True, text=True, check=True)
    return int(p.stdout)


def test_a_killed_run_s_leftovers_are_finished_or_removed_by_the_next(tmp_path):
    pid = dead_pid()
    sealed = tmp_path / f"{files.STAGE_PREFIX}{pid}-abc123"
    sealed.mkdir()
    (sealed / "r.json").write_text("new")
    (sealed / files.SEAL).touch()
    unsealed = tmp_path / f"{files.STAGE_PREFIX}{pid}-def456"
    unsealed.mkdir()
    (unsealed / "r.csv").write_text("half")
    (tmp_path / "r.csv").write_text("old")
    (tmp_path / f".optimum_speed_f_c.{pid}.x1y2z3ab.tmp.png").write_text("half")
    live = tmp_path / f".optimum_speed_f_c.{os.getpid()}.x1y2z3ab.tmp.png"
    live.write_text("being written")
    with files.atomic_output(tmp_path / "other.txt") as tmp:
        tmp.write_text("x")
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(["r.json", "r.csv", "other.txt", live.name])
    assert (tmp_path / "r.json").read_text() == "new" and (tmp_path / "r.csv").read_text() == "old"


def test_a_saved_result_is_replaced_by_rename_and_other_sqlite_files_are_refused(store,
                                                                                  tmp_path):
    from crw_sym import Params
    path = tmp_path / "r.sqlite"
    results.save(path, "run", Params(), {"t": {"x": [1.0]}})
    inode = path.stat().st_ino
    results.save(path, "run", Params(), {"t": {"x": [2.0]}})
    assert path.stat().st_ino != inode               # a new file renamed over the old
    assert results.load(path).tables["t"]["x"].tolist() == [2.0]
    shutil.copy(store, tmp_path / "s.sqlite")
    with pytest.raises(files.OutputError, match="SQLite store"):
        results.save(tmp_path / "s.sqlite", "run", Params(), {"t": {"x": [1.0]}})


def test_export_reads_every_store_crw_writes(tmp_path, capsys):
    """A branch of `crw continue` as CSV, with its sidecar."""
    assert main(["continue", "-q", "--set", "f_c=3", "--stop", "3.05", "--max-points", "4",
                 "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    branch = next(tmp_path.glob("branch_*.sqlite"))
    assert main(["export", str(branch), "-o", str(tmp_path / "b.csv")]) == 0
    lines = (tmp_path / "b.csv").read_text().splitlines()
    assert lines[0].startswith("table,value,") and len(lines) >= 3
    side = json.loads(Path(f"{tmp_path / 'b.csv'}.json").read_text())
    assert side["kind"] == "branch" and side["params"]["f_c"] == 3.0


def test_a_value_altered_inside_a_store_is_refused_by_its_digest(store, tmp_path, capsys):
    """An edit SQLite's checks cannot see (the store stays well-formed)."""
    copy = altered(store, tmp_path, "UPDATE steps SET speed = speed + 1e-9 WHERE k = 1")
    status, line = status_and_error(["export", str(copy)], capsys)
    assert status == 1
    one_line(line, str(copy), "is altered: the run at m_c, f_c = (", "does not match")


def test_a_saved_result_with_parameters_nested_past_the_stack_is_not_a_result(tmp_path):
    """Fourth round of probes: a RecursionError from json, a traceback."""
    from crw_sym import Params
    path = results.save(tmp_path / "r.sqlite", "run", Params(), {"t": {"x": [1.0]}})
    with sqlite3.connect(path) as db:
        db.execute(f"UPDATE meta SET value = '{'[' * 100000}' WHERE name = 'params'")
    db.close()
    with pytest.raises(StoreError, match="is not a saved result|is altered"):
        results.load(path)


def test_a_value_altered_inside_a_saved_result_is_refused_by_its_digest(tmp_path):
    from crw_sym import Params
    path = results.save(tmp_path / "r.sqlite", "run", Params(), {"t": {"x": [1.0, 2.0]}})
    with sqlite3.connect(path) as db:
        db.execute("UPDATE t SET x = 3.0 WHERE x = 2.0")
    db.close()
    with pytest.raises(StoreError, match="is altered"):
        results.load(path)


@pytest.mark.parametrize("kind", ["store", "result"])
def test_no_flipped_byte_anywhere_is_read_as_good_data(store, tmp_path, kind):
    """8 bytes flipped at offsets all through the file: either refused (one StoreError)
    or read back exactly as before (the flip fell in free space)."""
    from crw_sym import Params

    if kind == "store":
        source = store

        def read(path):
            with Store(path, verify="full") as s:
                return repr((s.runs(), s.steps()))
    else:
        source = results.save(tmp_path / "r.sqlite", "run", Params(f_c=3.0),
                              {"t": {"x": [0.1 * k for k in range(300)], "label": ["a"] * 300}})

        def read(path):
            saved = results.load(path, verify="full")
            return repr((saved.params, saved.settings,
                         {t: {c: v.tolist() for c, v in cols.items()}
                          for t, cols in saved.tables.items()}))
    good = read(source)
    copy = tmp_path / "flipped.sqlite"
    size = source.stat().st_size
    for offset in range(0, size - 8, 61):
        shutil.copy(source, copy)
        with open(copy, "r+b") as f:
            f.seek(offset)
            chunk = f.read(8)
            f.seek(offset)
            f.write(bytes(b ^ 0xFF for b in chunk))
        try:
            assert read(copy) == good, offset
        except StoreError as e:       # one line, short but for the file's own name
            assert "\n" not in str(e) and str(copy) in str(e)
            assert len(str(e).replace(str(copy), "F")) <= 120, str(e)


@pytest.mark.parametrize("argv, words", [
    (["simulate", "--t-end", "1", "--out", "{file}"], "is a file, not a folder"),
    (["continue", "--set", "f_c=3", "--stop", "3.1", "--out", "{file}"], "is a file"),
    (["optimize", "--vary", "f_c=2:3", "--out", "/proc"], "'/proc': cannot be written"),
    (["questions", "3", "--answers", "/proc/q.json"], "'/proc': cannot be written"),
    (["report", "--answers", "/dev/zero", "--doc", "{file}.md"], "'/dev/zero': is not a file"),
    (["animate", "--shown", "-1"], "--shown = -1.0: must lie in (0, inf) s"),
    (["animate", "--dpi", "100000"], "--dpi = 100000: must be an integer in [10, 1200]"),
    (["animate", "--snapshots", "100000000"], "--snapshots = 100000000: must be an integer"),
    # the fourth round: an --out that cannot be made was refused by mkdir after the work
    (["simulate", "--t-end", "1", "--out", "{file}/sub"], "cannot be made (Not a directory)"),
    (["orbit", "--set", "f_c=3", "--out", "/proc/x"], "--out = '/proc/x': cannot be made"),
])
def test_refusals_found_by_the_second_round_of_probes_come_first(argv, words, tmp_path,
                                                                 capsys):
    """Each of these was a traceback, a hang, or a refusal after minutes of work."""
    afile = tmp_path / "afile"
    afile.write_text("x")
    argv = [a.replace("{file}", str(afile)) for a in argv]
    if "--out" not in argv and argv[0] == "animate":
        argv += ["--out", str(tmp_path / "films")]
    status, line = status_and_error([*argv, "-q"], capsys)
    assert status == 1
    one_line(line, words)


@pytest.mark.parametrize("what", ["store", "result"])
def test_an_export_where_no_file_can_be_made_is_refused_before_the_rows(what, store, tmp_path,
                                                                        capsys):
    """Fourth round of probes: `-o /proc/x.csv` read every row, then ended in the staging
    folder's raw OSError (`[Errno 2] ... '/proc/.crw-stage-...'`)."""
    from crw_sym import Params
    source = store if what == "store" else results.save(tmp_path / "r.sqlite", "run",
                                                        Params(), {"t": {"x": [1.0]}})
    status, line = status_and_error(["export", str(source), "-o", "/proc/x.csv"], capsys)
    assert status == 1
    one_line(line, "csv = '/proc': cannot be written")


def test_a_store_of_another_code_version_is_exported_marked_stale(store, tmp_path, capsys):
    copy = altered(store, tmp_path, "UPDATE meta SET value = 'old+0.0' WHERE name = "
                   "'code_version'")
    assert main(["export", str(copy), "-o", str(tmp_path / "A.csv")]) == 0
    assert "made by another code version" in capsys.readouterr().err
    side = json.loads(Path(f"{tmp_path / 'A.csv'}.json").read_text())
    assert side["stale"] is True and side["code_version"] == "old+0.0"


@pytest.mark.parametrize("command", [["optimize"], ["pareto", "--speeds", "2"]])
def test_an_autonomous_drive_s_design_has_no_division_by_f_c(command, tmp_path, capsys):
    """f_c is 0 for the spring drive: the reach once divided by it (ZeroDivisionError)."""
    spring = ["--set", "drive=spring", "--set", "k=300", "--set", "c=3", "--vary", "k=100:500",
              "--grid", "3", "-q", "--out", str(tmp_path)]
    assert main([*command, *spring, "--gait", "1:1"]) == 0
    status, line = status_and_error([*command, *spring, "--gait", "1:2"], capsys)
    assert status == 1
    one_line(line, "--gait = 1:2: the spring drive is autonomous")
    if command == ["optimize"]:     # fourth round of probes: refused after the optimum
        for name in ("optimum", "startup"):
            for p in tmp_path.glob(f"{name}_*"):
                p.unlink()
        status, line = status_and_error([*command, *spring, "--startup"], capsys)
        assert status == 1 and not list(tmp_path.glob("optimum_*"))
        one_line(line, "--startup: the spring drive is autonomous")


def test_samples_of_any_iterable_are_sized_before_they_are_made():
    import time

    from crw_sym import Params, simulate
    start = time.perf_counter()
    with pytest.raises(ValueError, match="t_samples: 100000000 samples"):
        simulate(Params(f_c=3.0), 10.0, t_samples=range(10**8))
    assert time.perf_counter() - start < 1.0
    run = simulate(Params(f_c=3.0), 1.0, t_samples=(0.1 * k for k in range(10)))
    assert run.samples.shape[0] == 10


def test_the_report_is_never_written_from_an_altered_store(store, tmp_path, capsys):
    copy = altered(store, tmp_path, "UPDATE steps SET speed = speed + 1e-9 WHERE k = 1")
    for name in ("B", "P"):
        shutil.copy(store, tmp_path / f"{name}.sqlite")
    status, line = status_and_error(["report", "--out", str(tmp_path), "--doc",
                                     str(tmp_path / "r.md")], capsys)
    assert status == 1 and not (tmp_path / "r.md").exists()
    one_line(line, str(copy), "is altered")


def test_crw_questions_keeps_the_answers_it_is_not_asked_for(tmp_path, monkeypatch):
    """`crw questions 3` once dropped questions 1, 2, 4 and 5 from the file it rewrote."""
    from crw_sym.design import answers
    path = tmp_path / "q.json"
    fresh = answers.answers_fingerprint()
    answers.save_answers({"fingerprint": fresh, "tables": {1: [{"a": 1.0}]}}, path)
    monkeypatch.setattr(answers, "answers", lambda numbers, **_: {
        "fingerprint": fresh, "tables": {n: [{"b": 2.0}] for n in numbers}})
    assert main(["questions", "3", "--answers", str(path), "-q"]) == 0
    assert sorted(answers.load_answers(path)["tables"]) == [1, 3]
    answers.save_answers({"fingerprint": "stale", "tables": {1: [{"a": 1.0}]}}, path)
    assert main(["questions", "3", "--answers", str(path), "-q"]) == 0
    assert sorted(answers.load_answers(path)["tables"]) == [3]     # other code's: dropped


#: The commands that save a result beside its figure: their fast settings and the
#: figure's function in plot.paper.
DATA_AND_FIGURE = [
    (["continue", "--set", "f_c=3", "--stop", "3.05", "--max-points", "3"], "branch_figure"),
    (["hysteresis", "--range", "2.9", "3.0", "--step", "0.1", "--transient", "2"],
     "hysteresis_figure"),
    (["basin", "--grid", "2", "1", "--transient", "2", "--steps", "1"], "basin_figure"),
    (["tongue", "--set", "f_c=1.6", "--set", "m_c=0.1", "--range", "0.0695", "0.0705",
      "--f-c-range", "1.4", "1.9", "--grid", "2", "2", "--max-points", "20"],
     "tongue_figure"),
]


def kept_whole(argv, out, module, name, monkeypatch, capsys):
    """`crw argv` once; then again with ``module.name`` failing on a full disk, after
    the unit's first files are written: one line naming ``out``, and every file in it
    the one of the first run (no new file beside an old one, no staging folder).
    Returns the names of the files."""
    import errno
    assert main(argv) == 0
    before = {p.name: p.stat().st_ino for p in out.iterdir()}

    def full_disk(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")
    monkeypatch.setattr(module, name, full_disk)
    status, line = status_and_error(argv, capsys)
    assert status == 1
    one_line(line, str(out), "No space left on device")
    assert {p.name: p.stat().st_ino for p in out.iterdir()} == before
    return sorted(before)


@pytest.mark.parametrize("command, figure", DATA_AND_FIGURE)
def test_a_command_s_data_and_figure_are_published_as_one_unit(command, figure, tmp_path,
                                                               monkeypatch, capsys):
    """A figure that cannot be written (a full disk) leaves the earlier data and figure
    as they were, never the new data beside the old figure, and no staging folder."""
    from crw_sym.plot import paper
    out = tmp_path / "out"
    names = kept_whole([*command, "-q", "--out", str(out)], out, paper, figure, monkeypatch,
                       capsys)
    assert sorted(Path(name).suffix for name in names) == [".png", ".sqlite"]


@pytest.mark.parametrize("command, figure", DATA_AND_FIGURE[1:3])
def test_a_store_where_a_command_saves_is_refused_before_any_work(command, figure, store,
                                                                  tmp_path, monkeypatch,
                                                                  capsys):
    from crw_sym.gait import basins, hysteresis
    out = tmp_path / "out"
    assert main([*command, "-q", "--out", str(out)]) == 0
    data = next(out.glob("*.sqlite"))
    shutil.copy(store, data)
    before = data.read_bytes()
    for module, name in ((hysteresis, "hysteresis"), (basins, "basin_over")):
        monkeypatch.setattr(module, name, lambda *a, **k: pytest.fail("work began"))
    status, line = status_and_error([*command, "-q", "--out", str(out)], capsys)
    assert status == 1
    one_line(line, str(data), "holds an SQLite store")
    assert data.read_bytes() == before


@pytest.mark.parametrize("name, words", [("A.csv", "csv = "), ("A.csv.json", "csv sidecar = "),
                                         ("fig6_fw_vs_fc.png", "figure = ")])
def test_a_sweep_whose_outputs_cannot_be_written_is_refused_before_its_first_run(name, words,
                                                                                 tmp_path,
                                                                                 capsys):
    """Fourth round of probes: a folder at the CSV's or a figure's name was refused after
    every run was computed."""
    (tmp_path / name).mkdir()
    status, line = status_and_error(["sweep", "-q", "--procedures", "A", "--start", "2.9",
                                     "--stop", "3.0", "--step", "0.1", "--transient", "1",
                                     "--steps", "1", "--masses", "1", "--out", str(tmp_path)],
                                    capsys)
    assert status == 1
    one_line(line, words, str(tmp_path / name), "is a folder")
    assert not (tmp_path / "A.sqlite").exists()


def test_a_unit_with_a_store_at_one_of_its_names_is_refused_whole(store, tmp_path):
    """The names found only at the end (a doubled branch's) are checked before the seal."""
    from crw_sym import Params
    shutil.copy(store, tmp_path / "b.sqlite")
    (tmp_path / "a.png").write_text("old")
    with pytest.raises(files.OutputError, match="b.sqlite' holds an SQLite store"), \
            files.published_together(tmp_path, replaces_sqlite=results.is_result) as stage:
        (stage / "a.png").write_text("new")
        results.save(stage / "b.sqlite", "run", Params(), {"t": {"x": [1.0]}})
    assert (tmp_path / "a.png").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png", "b.sqlite"]


def test_a_branch_figure_in_out_branches_draws_the_sweep_of_out(store, tmp_path, monkeypatch):
    """`crw continue --out out/branches` draws procedure A's out/A.sqlite under the branch
    (its figure is drawn in a staging folder one level further down)."""
    from crw_sym.plot import gaits
    shutil.copy(store, tmp_path / "A.sqlite")
    drawn = []
    monkeypatch.setattr(gaits, "bifurcation", lambda *a, sweep=None, **k: drawn.append(
        sweep and sweep.path))
    assert main([*DATA_AND_FIGURE[0][0], "-q", "--out", str(tmp_path / "branches")]) == 0
    assert drawn == [tmp_path / "A.sqlite"]


@pytest.fixture
def read_only(tmp_path, store):
    """A read-only tmpfs holding procedure A's store as A, B and P (root only)."""
    folder = tmp_path / "ro"
    folder.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs",
                                            str(folder)], capture_output=True).returncode:
        pytest.skip("no tmpfs can be mounted here (needs root)")
    for name in ("A", "B", "P"):
        shutil.copy(store, folder / f"{name}.sqlite")
    subprocess.run(["mount", "-o", "remount,ro", str(folder)], check=True)
    yield folder
    subprocess.run(["umount", "-l", str(folder)], check=False)


def test_the_report_reads_stores_from_a_folder_it_cannot_write(read_only, tmp_path, capsys):
    """The report's --out is its input: it was refused as an output folder."""
    doc = tmp_path / "r.md"
    assert main(["report", "--out", str(read_only), "--doc", str(doc)]) == 0
    assert "no run at f_c = 0" in doc.read_text()          # the small store has none
    capsys.readouterr()


def test_an_out_to_be_made_in_a_read_only_folder_is_refused_before_any_work(read_only,
                                                                           capsys):
    """It was refused by mkdir after the work, with the OSError's own words."""
    out = read_only / "new" / "deeper"
    status, line = status_and_error(["optimize", "--vary", "f_c=2:3", "--grid", "3", "-q",
                                     "--out", str(out)], capsys)
    assert status == 1
    one_line(line, f"--out = {str(out)!r}: cannot be made (Read-only file system)")


def test_the_report_from_a_sweep_without_an_unforced_run_says_so(store, tmp_path):
    """A grid without f_c = 0 has no natural f_w: the report once ended in a TypeError."""
    for name in ("A", "B", "P"):
        shutil.copy(store, tmp_path / f"{name}.sqlite")
    assert main(["report", "-q", "--out", str(tmp_path), "--doc", str(tmp_path / "r.md")]) == 0
    assert "no run at f_c = 0 at m_c = 1 kg" in (tmp_path / "r.md").read_text()


def test_the_report_and_its_tables_are_published_as_one_unit(store, tmp_path, monkeypatch,
                                                             capsys):
    from crw_sym.report import findings
    for name in ("A", "B", "P"):
        shutil.copy(store, tmp_path / f"{name}.sqlite")
    argv = ["report", "--out", str(tmp_path), "--doc", str(tmp_path / "r.md")]
    assert "r.md" in kept_whole(argv, tmp_path, findings, "tables", monkeypatch, capsys)


def test_a_film_and_its_strip_are_published_as_one_unit(tmp_path, monkeypatch, capsys):
    from crw_sym.plot import animate
    argv = ["animate", "-q", "--t-end", "1", "--fps", "2", "--dpi", "20", "--snapshots", "2",
            "--out", str(tmp_path)]
    assert kept_whole(argv, tmp_path, animate, "strip", monkeypatch, capsys) == [
        "walker.gif", "walker.mp4", "walker_strip.png"]


def _spawned(pid):
    """The processes multiprocessing spawned whose parent is ``pid`` (Linux: /proc)."""
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            parent = int(stat.read_text().rsplit(")", 1)[1].split()[1])
            spawned = b"spawn_main" in (stat.parent / "cmdline").read_bytes()
        except OSError:                 # ended while read
            continue
        if parent == pid and spawned:
            kids.append(int(stat.parent.name))
    return kids


@pytest.mark.workflow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_a_killed_crw_questions_leaves_no_worker_computing(tmp_path):
    """Its parts run in spawned processes; SIGTERM to `crw questions` ends them too, within
    seconds, where they would otherwise compute their parts on for nobody; and no answers
    are half-written."""
    import signal
    import time
    answers = tmp_path / "answers.json"
    proc = subprocess.Popen([sys.executable, "-m", "crw_sym.cli", "questions", "3", "4",
                             "--answers", str(answers), "--quiet"], stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    workers = []
    while len(workers) < 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
        workers = _spawned(proc.pid)
    assert len(workers) == 2 and proc.poll() is None
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 15
    while any(Path(f"/proc/{k}").exists() for k in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(Path(f"/proc/{k}").exists() for k in workers)
    assert not answers.exists() and not list(tmp_path.iterdir())
