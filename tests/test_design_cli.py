"""`crw optimize` and `crw pareto`: what they write (JSON, CSV with its sidecar, the
figure), atomically and never over an input or a store, and their exit statuses."""
import json
import sqlite3

import pytest
from test_cli import status_and_output as run

#: A one-parameter problem that solves in about a second: the fastest 1:1 gait with a
#: peak force of at most 56 N (f_c near 2.8 Hz).
OPTIMIZE = ["optimize", "--vary", "f_c=2:3.2", "--u-max", "56", "--grid", "4", "--workers", "1",
            "--quiet"]


def test_optimize_writes_json_csv_and_the_figure_and_prints_the_json(tmp_path, capsys):
    status, out, err = run([*OPTIMIZE, "--out", str(tmp_path), "--json"], capsys)
    assert status == 0, err
    document = json.loads(out)
    assert document["active"]["force"]["unit"] == "m/s per N"
    assert document["efficiency"]["u_peak"] == pytest.approx(56.0, abs=1e-6)
    stem = tmp_path / "optimum_speed_f_c"
    assert json.loads(stem.with_suffix(".json").read_text())["value"] == document["value"]
    rows = stem.with_suffix(".csv").read_text().splitlines()
    assert rows[0].startswith("kind,f_c,found,feasible,speed") and len(rows) == 1 + 4 + 1
    assert rows[-1].startswith("optimum,")
    sidecar = json.loads((tmp_path / "optimum_speed_f_c.csv.json").read_text())
    assert {"name": "u_peak", "type": "real", "unit": "N"} in sidecar["columns"]
    assert sidecar["fixed"]["limits"]["u_max"] == 56.0
    assert stem.with_suffix(".png").stat().st_size > 0
    assert not list(tmp_path.glob(".*tmp*"))         # no temporary file left behind


def test_a_store_where_an_output_goes_is_refused_before_anything_is_written(tmp_path, capsys):
    store = tmp_path / "optimum_speed_f_c.csv"
    sqlite3.connect(store).execute("create table t (x)").connection.close()
    status, _, err = run([*OPTIMIZE, "--out", str(tmp_path)], capsys)
    assert status == 1
    assert "holds an SQLite store: refusing to write over it" in err
    assert len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["optimum_speed_f_c.csv"]


@pytest.mark.parametrize("argv, status, message", [
    (["optimize", "--vary", "f_cc=2:3"], 2, "'f_cc=2:3': no parameter 'f_cc'; did you mean f_c?"),
    (["optimize", "--vary", "f_c=2"], 2, "expected NAME=LOW:HIGH"),
    (["optimize", "--vary", "f_c=2:3", "--gait", "1:0"], 2, "expected N:M or N"),
    (["optimize", "--vary", "f_c=3:2"], 1, "vary['f_c'] = (3.0, 2.0): low must be < high"),
    (["optimize", "--vary", "f_c=2:300"], 1, "vary['f_c'] = 300.0: must lie in [0, 100] Hz"),
    (["optimize", "--vary", "f_c=2:3", "--u-max", "-1"], 1, "--u-max = -1.0: must lie in"),
    (["optimize", "--vary", "f_c=2:3", "--grid", "1"], 1, "grid = 1: must be an integer"),
    (["optimize", "--vary", "f_c=2:3", "--objective", "fast"], 2, "invalid choice: 'fast'"),
    (["pareto", "--vary", "f_c=2:3", "--speed-min", "-0.5"], 1, "--speed-min = -0.5"),
])
def test_bad_options_end_in_one_line_and_the_documented_status(argv, status, message, tmp_path,
                                                                capsys):
    got, out, err = run([*argv, "--out", str(tmp_path / "x"), "--quiet"], capsys)
    assert got == status
    assert message in err and out == ""
    assert not (tmp_path / "x").exists()


def test_pareto_writes_the_front_from_the_cheapest_to_the_fastest_gait(tmp_path, capsys):
    status, out, err = run(["pareto", "--vary", "f_c=2:3.2", "--u-max", "56", "--grid", "4",
                            "--speeds", "3", "--workers", "1", "--quiet", "--json", "--out",
                            str(tmp_path)], capsys)
    assert status == 0, err
    document = json.loads(out)
    speeds = [o["efficiency"]["speed"] for o in document["front"]]
    assert speeds == sorted(speeds) and len(speeds) == 3
    assert speeds[-1] == pytest.approx(document["fastest"]["efficiency"]["speed"], rel=1e-6)
    rows = (tmp_path / "pareto_f_c.csv").read_text().splitlines()
    assert rows[0] == ("speed_min,speed,cost_of_transport,specific_resistance,"
                       "total_cost_of_transport,mean_power,u_peak,lambda2_min,f_c")
    assert len(rows) == 4 and (tmp_path / "pareto_f_c.png").is_file()


def test_crw_optimize_on_a_dask_scheduler_gives_the_answer_of_the_local_threads(tmp_path,
                                                                               capsys):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        answers = []
        for where, extra in (("local", []), ("dask", ["--scheduler", cluster.scheduler_address])):
            status, out, err = run([*OPTIMIZE, *extra, "--json", "--out", str(tmp_path / where)],
                                   capsys)
            assert status == 0, err
            answers.append(json.loads(out))
    local, remote = answers
    assert remote["x"] == local["x"] and remote["value"] == local["value"]
    assert remote["locals"] == local["locals"]


def test_a_parameter_varied_twice_is_refused(tmp_path, capsys):
    status, _, err = run(["optimize", "--vary", "f_c=2:3", "--vary", "f_c=2:4", "--out",
                          str(tmp_path), "-q"], capsys)
    assert status == 1 and "--vary: 'f_c' is given 2 times" in err


def test_crw_questions_refuses_a_question_that_is_not_one_of_the_five(capsys):
    status, _, err = run(["questions", "6"], capsys)
    assert status == 2
    assert "'6': must be a design question, 1 to 5" in err


def test_crw_report_refuses_missing_answers_in_one_line(tmp_path, capsys):
    status, _, err = run(["report", "--out", str(tmp_path), "--doc", str(tmp_path / "r.md"),
                          "--answers", str(tmp_path / "none.json")], capsys)
    assert status == 1
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r.md").exists()


def test_saved_answers_read_back_as_they_were_computed(tmp_path):
    """save_answers and load_answers round-trip a table exactly, column order, missing
    values and numbers included (what test_docs compares)."""
    from crw_sym.design import answers
    found = {"fingerprint": answers.answers_fingerprint(),
             "tables": {4: [{"u_max [N]": 60.0, "speed [m/s]": None, "binds": "none"},
                            {"u_max [N]": 70.0, "speed [m/s]": 0.3043, "f_c": 2.651}]}}
    path = answers.save_answers(found, tmp_path / "q.json")
    back = answers.load_answers(path)
    assert back == answers.as_saved(found)
    assert list(back["tables"][4][1]) == ["u_max [N]", "speed [m/s]", "f_c"]
    # the varied parameters shown in one column, "at"
    assert "| u_max [N] | speed [m/s] | binds | at |" in answers.design_report(back)
    assert "| 70 | 0.3043 | - | f_c 2.651 |" in answers.design_report(back)


def test_a_bar_in_a_column_name_does_not_split_the_markdown_cell():
    from crw_sym.design.answers import markdown_table
    table = markdown_table([{"peak |u| [N]": 45.0, "binds": "a | b"}])
    assert table.splitlines()[0] == "| peak \\|u\\| [N] | binds |"
    assert table.splitlines()[2] == "| 45 | a \\| b |"


def test_question_1s_boundaries_are_drawn_only_beside_their_record(tmp_path):
    """The boundaries figure (the fold curve, the force contours, the feasible region and
    the optima) is among the answers' figures exactly when the answers hold question 1's
    boundaries, and it is drawn from them alone."""
    from crw_sym.plot.answers import draw, names
    rows = [{"varied": "f_c, A_m", "design": design, "u_max [N]": u, "speed [m/s]": 0.4,
             "f_c": 3.0 + u / 100, "A_m": 0.02, "binds": "the force limit: 0.02 m/s per N"}
            for design in ("nominal", "robust") for u in (50.0, 58.0)]
    found = {"fingerprint": "x", "tables": {1: rows}}
    assert "design_boundaries.png" not in names(found)
    f_c, A_m = [2.0, 3.0, 4.0, 5.0], [0.01, 0.02, 0.03]
    found["boundaries"] = {
        "fold": {"f_c": [2.5, 3.5, 4.5], "A_m": [0.012, 0.02, 0.025]},
        "grid": {"f_c": f_c, "A_m": A_m,
                 "u_peak": [[40.0 + 5 * i + 3 * j if i < 3 else None for j in range(3)]
                            for i in range(4)],
                 "lambda2_min": [[1.0] * 3 for _ in range(4)]},
        "start": {"u_max [N]": 58.0, "f_c": 4.5, "A_m": 0.025}}
    assert "design_boundaries.png" in names(found)
    written = draw(found, tmp_path)
    assert tmp_path / "design_boundaries.png" in written
    assert (tmp_path / "design_boundaries.png").stat().st_size > 10_000
