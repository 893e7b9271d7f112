"""No output is ever half-written, and none is written over an input or a store."""
import csv
import json
import shutil
from dataclasses import fields

import numpy as np
import pytest

from crw_sym import Params, read_sweep
from crw_sym.core import quantities
from crw_sym.core.descriptors import STEP_FIELDS
from crw_sym.io import export
from crw_sym.io.export import sidecar_path, write_csv
from crw_sym.io.store import STORE_VERSION, Store
from crw_sym.sweep.engine import run_sweep
from crw_sym.sweep.procedures import procedure
from crw_sym.util.files import OutputError, atomic_output, check_output, is_sqlite

SMALL = procedure("A", start=2.9, stop=3.0, step=0.1, t_transient=5.0, n_steps=3)


@pytest.fixture(scope="module")
def store_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("store") / "A.sqlite"
    run_sweep(SMALL, path, masses=(0.5,), progress=False)
    return path


def test_the_csv_is_never_written_over_its_own_store(store_path, tmp_path):
    """`crw export o/B.sqlite -o o/B.sqlite` used to replace the store with CSV."""
    before = store_path.read_bytes()
    with Store(store_path) as store, pytest.raises(OutputError, match="is the input"):
        write_csv(store, store_path)
    assert store_path.read_bytes() == before


def test_no_sqlite_store_is_written_over_whatever_its_name(store_path, tmp_path):
    disguised = tmp_path / "x.csv"
    shutil.copy(store_path, disguised)
    assert is_sqlite(disguised)
    with Store(store_path) as store, pytest.raises(OutputError, match="SQLite store"):
        write_csv(store, disguised)
    assert disguised.read_bytes() == store_path.read_bytes()


def test_a_failure_while_writing_leaves_the_old_file_whole(store_path, tmp_path, monkeypatch):
    out = tmp_path / "A.csv"
    out.write_text("the old file\n")

    def broken(*_):
        raise KeyboardInterrupt          # as a kill half way through would leave it
    with Store(store_path) as store:
        monkeypatch.setattr(export, "_cell", broken)
        with pytest.raises(KeyboardInterrupt):
            write_csv(store, out)
    assert out.read_text() == "the old file\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["A.csv"]      # no temporary left


def test_missing_values_are_empty_cells_and_numbers_read_back(store_path, tmp_path):
    out = tmp_path / "A.csv"
    with Store(store_path) as store:
        rows = write_csv(store, out)
    table = list(csv.DictReader(out.open()))
    assert len(table) == rows and rows > 0
    assert all(cell != "None" for row in table for cell in row.values())
    for row in table:
        float(row["m_c"]), float(row["f_c"])


@pytest.mark.parametrize("text", ["=HYPERLINK(\"x\")", "+1+1", "-2+3", "@SUM(A1)", "\tx"])
def test_text_that_a_spreadsheet_would_run_is_quoted(text):
    assert export._cell(text) == "'" + text
    assert export._cell(-2.5) == "-2.5" and export._cell("1:1") == "1:1"


def test_outputs_into_a_folder_or_a_missing_folder_are_refused(tmp_path):
    with pytest.raises(OutputError, match="is a folder"):
        check_output(tmp_path)
    with pytest.raises(OutputError, match="does not exist"):
        check_output(tmp_path / "no" / "such.csv")


def test_atomic_output_keeps_the_suffix_and_renames_into_place(tmp_path):
    out = tmp_path / "fig.png"
    with atomic_output(out) as tmp:
        assert tmp.suffix == ".png" and tmp.parent == tmp_path and not out.exists()
        tmp.write_bytes(b"new")
    assert out.read_bytes() == b"new" and len(list(tmp_path.iterdir())) == 1


def test_beside_every_csv_a_sidecar_gives_units_parameters_version_and_command(store_path,
                                                                               tmp_path):
    out = tmp_path / "A.csv"
    with Store(store_path) as store:
        write_csv(store, out, command="crw export A.sqlite -o A.csv")
        identity = store.identity
    side = json.loads(sidecar_path(out).read_text())
    header = out.read_text().splitlines()[0].split(",")
    assert [c["name"] for c in side["columns"]] == header
    units = {c["name"]: c["unit"] for c in side["columns"]}
    assert (units["f_c"], units["phi"], units["m_c"], units["t_final"]) == ("Hz", "rad", "kg", "s")
    assert (units["f_w"], units["psi_vertical_1"], units["speed"], units["lambda2_min"]) == \
        ("Hz", "rad", "m/s", "N")
    assert side["fixed"] == identity and side["fixed"]["params"]["phi"] == 0.07
    assert side["code_version"] == STORE_VERSION and side["stale"] is False
    assert side["command"] == "crw export A.sqlite -o A.csv" and side["csv"] == "A.csv"


def test_a_csv_is_current_only_while_its_store_and_its_bytes_are_unchanged(tmp_path):
    path = tmp_path / "A.sqlite"
    run_sweep(SMALL, path, masses=(0.5,), progress=False)
    out = tmp_path / "A.csv"
    with Store(path) as store:
        assert export.current_rows(store, out) is None              # not written yet
        rows = write_csv(store, out)
        assert export.current_rows(store, out) == rows
    out.write_text(out.read_text().replace("2.9", "2.8", 1))        # the CSV edited
    with Store(path) as store:
        assert export.current_rows(store, out) is None
        write_csv(store, out)
    run_sweep(procedure("A", start=2.9, stop=3.1, step=0.1, t_transient=5.0, n_steps=3), path,
              masses=(0.5,), progress=False)                        # the store grew
    with Store(path) as store:
        assert export.current_rows(store, out) is None


def test_every_column_a_csv_can_have_has_a_unit():
    """Each column's unit and type are core.quantities': every parameter, run column and
    step descriptor has them; the step's index k is an integer without a unit (the
    spring's stiffness k [N/m] is a parameter of another name space)."""
    names = [f.name for f in fields(Params)] + list(export.RUN_COLUMNS) + ["k", *STEP_FIELDS]
    kinds = {quantities.kind(name) for name in names}
    assert all(isinstance(quantities.unit(name), str) for name in names)
    assert kinds == {"real", "integer", "text"}
    assert (quantities.unit("k"), quantities.kind("k")) == ("", "integer")


def test_read_sweep_is_the_csv_as_a_structured_array(store_path, tmp_path):
    out = tmp_path / "A.csv"
    with Store(store_path) as store:
        write_csv(store, out)
    table = list(csv.DictReader(out.open()))
    array = read_sweep(store_path, as_frame=False)
    assert list(array.dtype.names) == list(table[0]) and len(array) == len(table)
    np.testing.assert_array_equal(array["f_w"], [float(r["f_w"] or "nan") for r in table])
    assert np.isnan(array["k"][[r["k"] == "" for r in table]]).all()
    np.testing.assert_array_equal(array["n"], [int(r["n"]) for r in table])
    assert array["n"].dtype == np.int64 and list(array["status"]) == [r["status"] for r in table]


def test_read_sweep_gives_a_dataframe_with_pandas(store_path):
    pytest.importorskip("pandas")
    frame = read_sweep(store_path)
    array = read_sweep(store_path, as_frame=False)
    assert list(frame.columns) == list(array.dtype.names)
    np.testing.assert_array_equal(frame["psi_vertical_1"].to_numpy(), array["psi_vertical_1"])
    assert str(frame["k"].dtype) == "Int64"
    np.testing.assert_array_equal(frame["k"].to_numpy(float, na_value=np.nan), array["k"])


def test_read_sweep_without_pandas_says_how_to_get_it(store_path, monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)
    with pytest.raises(ImportError, match=r"pip install 'crw-sym\[pandas\]', or pass "
                                          "as_frame=False"):
        read_sweep(store_path)


def test_a_new_store_appears_whole_never_as_an_empty_file(tmp_path, monkeypatch):
    """A reader polling for a sweep's store (as `crw export` beside a running sweep does)
    finds either no store or one with its schema and identity: never the empty file the
    store is while its schema is written, which it would refuse as "not a crw store". A
    writer killed before the store appeared leaves a temporary file the next one removes."""
    path = tmp_path / "A.sqlite"
    identity = {"test": True, "varied": "f_c"}
    seen = []
    real = Store._check_or_create

    def spy(self, *args):
        if path.exists():
            with Store(path) as reader:             # what a reader finds at this moment
                seen.append(reader.identity)
        else:
            seen.append(None)
        return real(self, *args)

    monkeypatch.setattr(Store, "_check_or_create", spy)
    leftover = tmp_path / ".A.999999999.abc_1.tmp.sqlite"     # a dead writer's
    leftover.write_bytes(b"")
    Store(path, identity, "v").close()
    assert seen[0] is None and seen[1:] == [identity]
    assert not leftover.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["A.sqlite"]
