"""The sweep engine and its store: determinism, resume after SIGKILL, extension, bad input;
and what procedures A and B show for the smallest wobbling mass, against Section 4."""
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from crw_sym.core.params import Params
from crw_sym.io.export import write_csv
from crw_sym.io.store import STORE_VERSION, Store, StoreError
from crw_sym.sweep.engine import confirm, open_store, run_sweep
from crw_sym.sweep.procedures import ProcedureError, procedure
from crw_sym.sweep.summary import mass_summary, ranges

SMALL = procedure("A", start=2.8, stop=3.2, step=0.1, t_transient=10.0, n_steps=5)


def contents(path):
    with Store(path) as store:
        return store.runs(), store.steps()


def test_results_are_identical_whatever_the_number_of_workers(tmp_path):
    for workers in (1, 2):
        run_sweep(SMALL, tmp_path / f"w{workers}.sqlite", masses=(0.5, 1.0), workers=workers,
                  batch_size=1, progress=False)
        with Store(tmp_path / f"w{workers}.sqlite") as store:
            write_csv(store, tmp_path / f"w{workers}.csv")
    assert contents(tmp_path / "w1.sqlite") == contents(tmp_path / "w2.sqlite")
    assert (tmp_path / "w1.csv").read_bytes() == (tmp_path / "w2.csv").read_bytes()
    runs, steps = contents(tmp_path / "w1.sqlite")
    assert len(runs) == 10 and len(steps) == 5 * sum(r["status"] == "walking" for r in runs)


def test_extending_a_sweep_computes_only_the_new_points(tmp_path):
    path = tmp_path / "A.sqlite"
    assert run_sweep(SMALL, path, masses=(1.0,), progress=False) == 5
    finer = procedure("A", start=2.7, stop=3.2, step=0.05, t_transient=10.0, n_steps=5)
    assert run_sweep(finer, path, masses=(1.0,), progress=False) == 11 - 5
    assert run_sweep(finer, path, masses=(1.0, 0.5), progress=False) == 11
    assert run_sweep(finer, path, masses=(1.0, 0.5), progress=False) == 0
    runs, _ = contents(path)
    assert len(runs) == 22 and len({(r["m_c"], r["value"]) for r in runs}) == 22


def test_a_sweep_killed_mid_way_resumes_with_every_point_exactly_once(tmp_path):
    """A real SIGKILL of `crw sweep`, then the same command again."""
    args = [sys.executable, "-m", "crw_sym.cli", "sweep", "--procedures", "A", "--masses", "1.0",
            "--step", "0.01", "--start", "0", "--stop", "3", "--workers", "1", "--quiet",
            "--no-figures"]
    killed, whole = tmp_path / "killed", tmp_path / "whole"
    proc = subprocess.Popen(args + ["--out", str(killed)], stdout=subprocess.DEVNULL)
    store, done_at_kill = killed / "A.sqlite", 0
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            with sqlite3.connect(f"file:{store}?mode=ro", uri=True) as db:
                done_at_kill = db.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        except sqlite3.Error:
            done_at_kill = 0
        if done_at_kill >= 30:
            os.kill(proc.pid, signal.SIGKILL)
            break
        time.sleep(0.005)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the sweep finished before it could be killed"
    runs_killed, _ = contents(store)
    assert 30 <= len(runs_killed) < 301
    out = subprocess.run(args + ["--out", str(killed)], capture_output=True, text=True, check=True)
    assert f"procedure A: {301 - len(runs_killed)} runs computed, 301 in" in out.stdout
    subprocess.run(args + ["--out", str(whole)], capture_output=True, check=True)
    assert contents(store) == contents(whole / "A.sqlite")
    assert (killed / "A.csv").read_bytes() == (whole / "A.csv").read_bytes()


def test_bad_grids_and_procedures_are_refused_with_their_values():
    with pytest.raises(ProcedureError, match=r"step = 0.0: must lie in \(0, inf\)"):
        procedure("A", step=0.0)
    with pytest.raises(ProcedureError, match=r"step = -0.05: must lie in \(0, inf\)"):
        procedure("A", step=-0.05)
    with pytest.raises(ProcedureError, match=r"start = '1': must be a real number"):
        procedure("A", start="1")                   # once math.isfinite's own TypeError
    with pytest.raises(ProcedureError, match=r"n_steps = 2.0: must be an integer"):
        procedure("A", n_steps=2.0)
    with pytest.raises(ProcedureError, match=r"stop = 1.0: must be >= start = 2.0"):
        procedure("A", start=2.0, stop=1.0)
    with pytest.raises(ProcedureError, match=r"procedure = 'C': must be one of"):
        procedure("C")
    with pytest.raises(ProcedureError,
                       match=r"procedure B: phi = 0.393: must satisfy \|phi\| < alpha"):
        procedure("B", start=0.1, stop=0.5).points((1.0,))


def test_an_unwritable_store_path_is_refused(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    with pytest.raises(StoreError, match="cannot be opened"):
        open_store(blocker / "A.sqlite", SMALL)
    with pytest.raises(StoreError, match="is a directory"):
        open_store(tmp_path, SMALL)


def test_a_store_of_another_code_version_or_sweep_is_refused_and_left_intact(tmp_path):
    path = tmp_path / "A.sqlite"
    run_sweep(SMALL, path, masses=(1.0,), progress=False)
    before = contents(path)
    with pytest.raises(StoreError, match="was made by code version"):
        Store(path, SMALL.identity(), "0000000000000000+0.0.0")
    other = procedure("A", start=2.8, stop=3.2, step=0.1, t_transient=20.0, n_steps=5)
    with pytest.raises(StoreError, match="holds another sweep"):
        run_sweep(other, path, masses=(1.0,), progress=False)
    assert contents(path) == before
    with Store(path) as store:
        assert store.code_version == STORE_VERSION


def test_ranges_are_maximal_runs_of_one_label():
    values = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    labels = ["1:1", "1:1", "unlocked", "1:1", "fell_backward", "1:1"]
    assert ranges(values, labels, "1:1") == [(0.0, 0.1), (0.3, 0.3), (0.5, 0.5)]


def test_procedure_B_for_m_c_0_1_reproduces_the_ranges_of_Section_4_3(tmp_path):
    """Section 4.3 (Fig 10 a): 1:2 entrainment (f_w = 1.75 Hz) up to phi = 0.073 rad,
    and 1:1 entrainment for 0.097 <= phi <= 0.107 rad."""
    path = tmp_path / "B.sqlite"
    run_sweep(procedure("B"), path, masses=(0.1,), progress=False)
    s = mass_summary(*contents(path), 0.1)
    assert s["entrainment"]["1:1"] == [(0.097, 0.107)]
    assert s["entrainment"]["1:2"][-1][1] == 0.073


def test_procedure_A_for_m_c_0_1_loses_1_to_1_near_1_8_Hz_and_locks_1_to_2_above_3_Hz(
        tmp_path):
    """Section 4.2: for m_c = 0.1 kg the 1:1 entrainment is broken around f_c = 1.8 Hz;
    for f_c > 3.0 Hz the CRW is entrained to half the wobbling frequency."""
    path = tmp_path / "A.sqlite"
    run_sweep(procedure("A"), path, masses=(0.1,), progress=False)
    s = mass_summary(*contents(path), 0.1)
    one = s["entrainment"]["1:1"]
    assert len(one) == 1 and one[0][1] == 1.75
    assert all(a > 3.0 for a, _ in s["entrainment"]["1:2"])
    assert set(s["failures"]) == {"fell_backward"}


def test_a_process_pool_plugs_in_and_gives_the_same_store(tmp_path):
    """The engine takes any concurrent.futures executor; the task is plain data."""
    from concurrent.futures import ProcessPoolExecutor
    run_sweep(SMALL, tmp_path / "threads.sqlite", masses=(1.0,), progress=False)
    with ProcessPoolExecutor(max_workers=2) as pool:
        run_sweep(SMALL, tmp_path / "processes.sqlite", masses=(1.0,), executor=pool,
                  progress=False)
    assert contents(tmp_path / "threads.sqlite") == contents(tmp_path / "processes.sqlite")


def test_the_csv_reads_back_into_numpy_with_the_stored_values(tmp_path):
    import numpy as np
    path = tmp_path / "A.sqlite"
    run_sweep(SMALL, path, masses=(0.1, 1.0), progress=False)
    with Store(path) as store:
        write_csv(store, tmp_path / "A.csv")
        runs, steps = store.runs(), store.steps()
    table = np.genfromtxt(tmp_path / "A.csv", delimiter=",", names=True, dtype=None,
                          encoding="utf-8")
    walking = [r for r in runs if r["status"] == "walking"]
    failed = [r for r in runs if r["status"] != "walking"]
    assert len(table) == len(steps) + len(failed) and len(walking) * 5 == len(steps)
    rows = table[table["status"] == "walking"]
    np.testing.assert_array_equal(rows["f_w"], [s["f_w"] for s in steps])
    np.testing.assert_array_equal(rows["f_c"], [s["value"] for s in steps])
    fails = table[table["status"] != "walking"]
    np.testing.assert_array_equal(fails["t_final"], [r["t_final"] for r in failed])
    assert np.all(np.isnan(fails["f_w"]))


def test_repeated_masses_are_run_once(tmp_path):
    """`--masses 0.1 0.1` once crashed on the store's key; each point is run once."""
    assert run_sweep(SMALL, tmp_path / "A.sqlite", masses=(1.0, 1.0), progress=False) == 5
    assert len(contents(tmp_path / "A.sqlite")[0]) == 5


def test_a_foreign_database_at_the_store_path_is_refused_untouched(tmp_path):
    path = tmp_path / "A.sqlite"
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE meta (name TEXT, value TEXT)")
        db.execute("INSERT INTO meta VALUES ('owner', 'someone else')")
    db.close()
    before = path.read_bytes()
    with pytest.raises(StoreError, match="is not a crw store"):
        run_sweep(SMALL, path, masses=(1.0,), progress=False)
    with pytest.raises(StoreError, match="is not a crw store"):
        Store(path)
    assert path.read_bytes() == before and sorted(p.name for p in tmp_path.iterdir()) == [
        "A.sqlite"]


def test_a_reader_opens_the_store_read_only_and_leaves_it_one_file(tmp_path):
    path = tmp_path / "A.sqlite"
    run_sweep(SMALL, path, masses=(1.0,), progress=False)
    with Store(path) as store:
        with pytest.raises(sqlite3.OperationalError, match="readonly"):
            store._db.execute("DELETE FROM runs")
        assert len(store.runs()) == 5
    assert [p.name for p in tmp_path.iterdir()] == ["A.sqlite"]


def export_from_read_only_folder(store, csv):
    """`crw export store -o csv` with the store's folder not writable (a read-only mount
    when run as root, who may write anywhere; else its permissions)."""
    import shutil
    folder = store.parent
    export = f"{sys.executable} -m crw_sym.cli export {store} -o {csv}"
    if os.geteuid() == 0:
        if not shutil.which("unshare"):
            pytest.skip("no unshare(1) to make a read-only mount")
        read_only = (f"mount --bind -o ro {folder} {folder} && touch {folder}/probe "
                     f"2>/dev/null; test ! -e {folder}/probe && {export}")
        command = ["unshare", "-m", "sh", "-c", read_only]
    else:
        folder.chmod(0o555)
        command = ["sh", "-c", export]
    try:
        return subprocess.run(command, capture_output=True, text=True, check=False)
    finally:
        folder.chmod(0o755)


def csv_rows(store):
    with Store(store) as s:
        return 1 + len(s.steps()) + sum(r["status"] != "walking" for r in s.runs())


def test_a_store_in_a_read_only_folder_is_exported(tmp_path):
    """The store's folder may not be written; `crw export` reads the store and writes its
    CSV elsewhere, and leaves the folder as it was."""
    store = tmp_path / "stores" / "A.sqlite"
    run_sweep(SMALL, store, masses=(1.0,), progress=False)
    r = export_from_read_only_folder(store, tmp_path / "A.csv")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in store.parent.iterdir()) == ["A.sqlite"]
    assert len((tmp_path / "A.csv").read_text().splitlines()) == csv_rows(store)


def test_runs_still_in_the_write_ahead_log_are_read_from_a_read_only_folder(tmp_path):
    """A store copied while its sweep was writing (or left by kill -9) holds its last runs
    in A.sqlite-wal only; a reader of a read-only folder reads them too."""
    import shutil
    live, copy = tmp_path / "live" / "A.sqlite", tmp_path / "copy" / "A.sqlite"
    copy.parent.mkdir()
    with open_store(live, SMALL) as store:
        for value in (2.8, 2.9):
            store.add(1.0, value, confirm(Params(f_c=value), 10.0, 5, 1e-9))
        for suffix in ("", "-wal", "-shm"):
            shutil.copy(live.with_name(live.name + suffix), copy.with_name(copy.name + suffix))
    assert copy.with_name("A.sqlite-wal").stat().st_size > 0
    r = export_from_read_only_folder(copy, tmp_path / "A.csv")
    assert r.returncode == 0, r.stderr
    assert len((tmp_path / "A.csv").read_text().splitlines()) == csv_rows(live) == 11


def test_setting_aside_never_overwrites_an_earlier_set_aside_store(tmp_path):
    from crw_sym.io.store import set_aside_if_stale
    path, stale = tmp_path / "A.sqlite", "0000000000000000+0.0.0"
    kept = []
    for k in range(3):
        Store(path, SMALL.identity(), stale).close()
        with sqlite3.connect(path) as db:
            db.execute("INSERT INTO meta VALUES ('note', ?)", (f"store {k}",))
        db.close()
        kept.append(set_aside_if_stale(path))
    assert [p.name for p in kept] == [f"A.{stale}.sqlite", f"A.{stale}.1.sqlite",
                                      f"A.{stale}.2.sqlite"]
    for k, p in enumerate(kept):
        with sqlite3.connect(p) as db:
            assert db.execute("SELECT value FROM meta WHERE name = 'note'").fetchone() == (
                f"store {k}",)
        db.close()
    assert not path.exists() and set_aside_if_stale(path) is None


def test_two_sweeps_on_one_store_compute_every_point_once_and_end_cleanly(tmp_path):
    """Two real `crw sweep` processes on the same --out: the second waits for the first's
    lock, then finds nothing left (or the reverse); no traceback, no lost or repeated run."""
    args = [sys.executable, "-m", "crw_sym.cli", "sweep", "--procedures", "A", "--masses",
            "1.0", "--step", "0.01", "--start", "0", "--stop", "3", "--steps", "5",
            "--workers", "1", "--quiet", "--no-figures", "--out",
            str(tmp_path)]
    procs = [subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    outputs = [p.communicate(timeout=300) for p in procs]
    for p, (_, err) in zip(procs, outputs):
        assert p.returncode == 0 and "Traceback" not in err, err
    computed = sorted(int(out.split(" runs computed")[0].rsplit(" ", 1)[1])
                      for out, _ in outputs)
    assert computed == [0, 301]
    runs, steps = contents(tmp_path / "A.sqlite")
    assert len(runs) == 301 and len({(r["m_c"], r["value"]) for r in runs}) == 301
    assert len(steps) == len({(s["m_c"], s["value"], s["k"]) for s in steps})


def test_an_outcome_decided_by_the_integration_error_is_marked_sensitive():
    """Procedure A, m_c = 0.5 kg, f_c = 1.40 Hz: entrained 1:1 at the sweep's rtol 1e-9,
    falling backward at 15.9 s at every tighter tolerance; both outcomes are kept."""
    record = confirm(Params(m_c=0.5, f_c=1.40, phi=0.07), 100.0, 20, 1e-9)
    assert (record["status"], record["entrainment"]) == ("walking", "1:1")
    assert record["sensitive"] == 1 and record["confirmed_outcome"] == "fell_backward"
    assert record["confirmed_rtol"] == pytest.approx(1e-11)
    steady = confirm(Params(m_c=1.0, f_c=3.0), 100.0, 20, 1e-9)
    assert (steady["sensitive"], steady["confirmed_outcome"]) == (0, "1:1")
    assert steady["confirmed_rtol"] == 1e-9


def test_a_chaotic_point_that_no_two_tolerances_agree_on_is_undecided():
    """Procedure A, m_c = 0.1 kg, f_c = 2.6 Hz (chaotic next door, at 2.55 Hz), confirmed
    from rtol 1e-10: falling backward at 1e-10, unlocked at 1e-12, falling backward at
    1e-14. Which outcome each tolerance gives there is the integration error's, so a
    change of the kernel's rounding moves it (from 1e-9 the point now settles on falling
    backward at 1e-13)."""
    record = confirm(Params(m_c=0.1, f_c=2.6, phi=0.07), 100.0, 20, 1e-10)
    assert record["status"] == "fell_backward" and record["sensitive"] == 1
    assert (record["confirmed_outcome"], record["confirmed_rtol"]) == ("undecided", 1e-14)


def test_the_varied_column_is_named_after_its_parameter_in_the_file(tmp_path):
    path = tmp_path / "A.sqlite"
    run_sweep(SMALL, path, masses=(1.0,), progress=False)
    db = sqlite3.connect(path)
    for table in ("runs", "steps"):
        columns = [row[1] for row in db.execute(f"PRAGMA table_info({table})")]
        assert columns[:2] == ["m_c", "f_c"] and "value" not in columns
    db.close()
    runs, steps = contents(path)
    assert [r["value"] for r in runs] == pytest.approx([2.8, 2.9, 3.0, 3.1, 3.2])
    assert {s["value"] for s in steps} <= {r["value"] for r in runs}
