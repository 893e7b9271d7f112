"""The `crw` command line: argv smoke tests, and its one mapping of failures to messages
and exit statuses (the workflows themselves are tested where they live)."""
import json
import os
import re
import subprocess
import sys

import pytest

import crw_sym
from crw_sym.cli import main
from crw_sym.cli.parser import _parser

A_SMALL = ["--procedures", "A", "--start", "2.9", "--stop", "3.1", "--step", "0.1",
           "--steps", "5", "--masses", "0.1", "1.0", "--quiet"]


def status_and_output(argv, capsys):
    """main(argv)'s exit status (argparse's included) and what it printed."""
    try:
        status = main(argv)
    except SystemExit as e:
        status = e.code
    out = capsys.readouterr()
    return status, out.out, out.err


def crw(*argv, **options):
    """`crw ARGV` in a fresh process."""
    return subprocess.run([sys.executable, "-m", "crw_sym.cli", *argv], capture_output=True,
                          text=True, check=False, **options)


def test_help_names_every_subcommand():
    r = crw("--help")
    assert r.returncode == 0, r.stderr
    out = r.stdout
    for command in ("sweep", "export", "plot", "orbit", "continue", "tongue", "hysteresis",
                    "basin", "simulate"):
        assert command in out


def test_version_prints_the_package_version(capsys):
    status, out, _ = status_and_output(["--version"], capsys)
    assert status == 0 and out.strip() == f"crw {crw_sym.__version__}"


def _subcommands():
    sub = next(a for a in _parser()._actions if a.dest == "command")
    return sub.choices


def test_every_option_of_every_command_says_what_it_is():
    """Each option has help of its own (not only its default), and every command has
    -q/--quiet and -v."""
    for name, parser in _subcommands().items():
        flags = {flag for action in parser._actions for flag in action.option_strings}
        assert {"-q", "--quiet", "-v"} <= flags, name
        for action in parser._actions:
            text = re.sub(r"\(.*?\)", "", action.help or "")
            assert len(re.findall(r"[a-z]{2,}", text)) >= 2, (name, action.dest, action.help)


def test_the_gait_and_run_commands_print_json_on_request():
    commands = {n for n, p in _subcommands().items()
                if any("--json" in a.option_strings for a in p._actions)}
    assert commands == {"simulate", "orbit", "continue", "basin", "tongue", "hysteresis",
                        "optimize", "pareto"}


def test_json_is_the_whole_of_stdout_and_the_text_goes_to_stderr(capsys):
    assert main(["orbit", "--set", "f_c=3.0", "--json"]) == 0
    out = capsys.readouterr()
    g = json.loads(out.out)
    assert (g["n"], g["m"], g["stable"], g["f_w"]) == (1, 1, True, pytest.approx(3.0))
    assert len(g["multipliers"]) == 4 and "Floquet multipliers" in out.err
    assert main(["simulate", "--set", "f_c=3.0", "--t-end", "10", "--json", "-q"]) == 0
    out = capsys.readouterr()
    run = json.loads(out.out)
    assert run["status"] == "walking" and out.err == ""
    assert len(run["steps"]["T"]) == run["steps_shown"] == 5       # --last, by default
    assert main(["simulate", "--set", "f_c=3.0", "--t-end", "10", "--json", "--json-steps",
                 "-q"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert len(run["steps"]["T"]) == len(run["steps"]["psi_vertical_2"]) == run["steps_total"] > 10
    assert None in run["steps"]["psi_vertical_2"]                    # NaN as null: standard JSON


def test_the_gait_commands_print_their_results_and_files_as_json(tmp_path, capsys):
    def document(argv):
        assert main([*argv, "--json", "-q", "--out", str(tmp_path)]) == 0
        out = capsys.readouterr()
        assert out.err == ""
        return json.loads(out.out)
    b = document(["basin", "--set", "f_c=1.9", "--grid", "2", "3", "--transient", "5",
                  "--steps", "3"])
    assert len(b["labels"]) == 2 and len(b["labels"][0]) == 3 == len(b["phase"])
    assert sum(b["fractions"].values()) == pytest.approx(1.0) and b["file"].endswith(".sqlite")
    h = document(["hysteresis", "--set", "m_c=0.1", "--range", "3.5", "3.6", "--step", "0.1",
                  "--transient", "5"])
    assert h["up"]["values"] == [3.5, 3.6] == h["down"]["values"][::-1]
    c = document(["continue", "--set", "f_c=3.0", "--stop", "3.05", "--max-points", "3"])
    assert [len(branch["points"]) for branch in c["branches"]] == [3]
    assert c["branches"][0]["points"][0]["value"] == 3.0 and c["figure"].endswith(".png")


def test_the_readme_example_gives_the_answer_the_readme_promises(capsys):
    """`crw simulate --set f_c=3.5 --set m_c=0.1`, the defaults long enough to settle."""
    assert main(["simulate", "--set", "f_c=3.5", "--set", "m_c=0.1"]) == 0
    assert "entrainment of the last 20: 1:2" in capsys.readouterr().out


def test_sweep_writes_store_csv_figures_and_a_summary(tmp_path, capsys):
    assert main(["sweep", *A_SMALL, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "procedure A: 6 runs computed" in out
    assert "procedure A, m_c = 1 kg (3 runs)" in out
    assert "1:1 entrainment at f_c in [2.9, 3.1]" in out
    for name in ("A.sqlite", "A.csv", "fig6_fw_vs_fc.png", "fig7_psi_vs_fc.png",
                 "fig9_failures_vs_fc.png", "speed_vs_fc.png", "fig2_R.png", "fig3.png",
                 "fig4.png", "fig5.png", "fig8.png"):
        assert (tmp_path / name).stat().st_size > 0, name
    header = (tmp_path / "A.csv").read_text().splitlines()[0].split(",")
    assert header[:8] == ["m_c", "f_c", "phi", "status", "t_final", "entrainment", "n", "m"]
    assert main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures"]) == 0
    assert "procedure A: 0 runs computed, 6 in" in capsys.readouterr().out


def test_export_and_plot_read_existing_stores(tmp_path, capsys):
    main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures"])
    main(["export", str(tmp_path / "A.sqlite"), "-o", str(tmp_path / "again.csv")])
    assert (tmp_path / "again.csv").read_bytes() == (tmp_path / "A.csv").read_bytes()
    (tmp_path / "fig6_fw_vs_fc.png").unlink(missing_ok=True)
    assert main(["plot", "--out", str(tmp_path), "--pdf"]) == 0
    assert (tmp_path / "fig6_fw_vs_fc.png").exists() and (tmp_path / "fig6_fw_vs_fc.pdf").exists()


def test_simulate_reports_the_entrainment(capsys):
    assert main(["simulate", "--set", "f_c=3.0", "--t-end", "30"]) == 0
    out = capsys.readouterr().out
    assert "status: walking" in out and "entrainment of the last 20: 1:1" in out


@pytest.mark.parametrize("argv, status, message", [
    (["sweep", "--set", "mass=2"], 2, "no parameter 'mass'"),
    (["sweep", "--set", "f_cc=3"], 2, "no parameter 'f_cc'; did you mean f_c?"),
    (["sweep", "--set", "A_m=big"], 2, "A_m must be a number, not 'big'"),
    (["simulate", "--set", "legs=2.5"], 2, "legs must be an integer (a count of legs)"),
    (["animate", "--fps", "nan"], 2, "--fps: 'nan': must be an integer >= 1"),
    (["basin", "--grid", "1.5", "2"], 2, "--grid: '1.5': must be an integer >= 1"),
    (["questions", "x"], 2, "'x': must be a design question, 1 to 5"),
    (["simulate", "--set", "phi=0.03"], 1, "crw simulate: the run failed: fell_backward"),
    (["simulate", "--set", "u_max=30"], 1, "crw simulate: the run failed: force_limit"),
    (["orbit", "--set", "drive=spring", "--set", "k=300", "--set", "c=3", "--m", "3"], 1,
     "--m = 3: the spring drive is autonomous"),
    (["sweep", "--procedures", "A", "B", "--step", "0.1"], 2, "need exactly one procedure"),
    (["sweep", "--procedures", "Q"], 2, "invalid choice: 'Q'"),
    (["sweep", "--procedures", "A", "--step", "-1"], 1, "--step = -1.0: must lie in (0, inf)"),
    (["sweep", "--procedures", "A", "--step", "1e-13"], 1, "step = 1e-13: must be >= 1e-12"),
    (["sweep", "--procedures", "A", "--set", "f_c=1"], 1, "f_c is swept by procedure A"),
    (["sweep", "--procedures", "A", "--set", "m1=-1"], 1, "m1 = -1.0: must lie in (0, 1000] kg"),
    (["simulate", "--set", "m_c=-1"], 1, "crw simulate: m_c = -1.0: must lie in (0, 1000] kg"),
    (["export", "/nonexistent/A.sqlite"], 1,
     "crw export: store = '/nonexistent/A.sqlite': no such store"),
    (["orbit", "--set", "f_c=2.0", "--set", "m_c=0.1"], 1, "crw orbit: Newton for the 1:1 gait"),
    (["basin", "--theta1-d", "-1", "2", "--grid", "2", "1"], 1,
     "crw basin: --theta1-d = -1.0: must lie in (0, inf) rad/s"),
    (["hysteresis", "--range", "4", "3"], 1, "crw hysteresis: --range = 4.0 3.0: HI must be > LO"),
    (["plot"], 1, "no such folder"),
])
def test_every_expected_failure_is_one_line_and_a_status(argv, status, message, capsys,
                                                         tmp_path):
    """The exit statuses: 1 for bad values and failed runs, 2 for usage; no traceback."""
    got, _, err = status_and_output(argv + ["--out", str(tmp_path / "none")]
                                      if argv[0] in ("sweep", "plot", "basin", "hysteresis")
                                      else argv, capsys)
    assert got == status and message in err, err
    assert "Traceback" not in err and "please report" not in err
    last = err.strip().splitlines()[-1]
    assert len(last) <= 200, last                           # details behind -v


def test_a_bug_shows_its_traceback_and_asks_to_be_reported(monkeypatch, capsys):
    from crw_sym.cli import commands

    def broken(args):
        raise IndexError("a bug")

    monkeypatch.setitem(commands.COMMANDS, "simulate", broken)
    status, _, err = status_and_output(["simulate"], capsys)
    assert status == 1 and "IndexError" in err and "Traceback" in err
    assert "this is a bug in crw-sym; please report it" in err


def test_a_reader_leaving_the_pipe_ends_the_sweep_without_a_traceback(tmp_path):
    """`crw sweep | head`: the summary outlives its reader (here one that leaves at once),
    quietly."""
    r = subprocess.run(f"{sys.executable} -m crw_sym.cli sweep {' '.join(A_SMALL)} "
                       f"--no-figures --out {tmp_path} | true; echo $PIPESTATUS", shell=True,
                       executable="/bin/bash", capture_output=True, text=True, check=False)
    assert r.stdout.strip() == "1"
    assert "Traceback" not in r.stderr and "BrokenPipe" not in r.stderr, r.stderr
    assert (tmp_path / "A.sqlite").exists()


def test_figures_are_drawn_without_a_display(tmp_path):
    """The CLI picks matplotlib's file backend itself, whatever MPLBACKEND says."""
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"} | {"MPLBACKEND": "TkAgg"}
    r = crw("hysteresis", "--set", "m_c=0.1", "--range", "3.5", "3.6", "--step", "0.1",
            "--transient", "5", "--out", str(tmp_path), env=env)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "hysteresis_f_c_mc0.1.png").stat().st_size > 10_000


def test_gait_commands_report_and_write_data_and_figures(tmp_path, capsys):
    main(["orbit", "--set", "f_c=3.0"])
    out = capsys.readouterr().out
    assert "1:1 gait" in out and "Floquet multipliers" in out and out.strip().endswith("stable")
    main(["continue", "--set", "f_c=1.6", "--set", "m_c=0.1", "--stop", "2.2",
          "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert out.count("fold at f_c = ") == 2 and "closed on its first point" in out
    assert (tmp_path / "branch_f_c_1to1_mc0.1.png").stat().st_size > 10_000
    assert (tmp_path / "branch_f_c_1to1_mc0.1_from1.6.sqlite").exists()
    main(["basin", "--set", "f_c=1.9", "--grid", "3", "4", "--transient", "20", "--steps", "5",
          "--out", str(tmp_path)])
    assert "written to" in capsys.readouterr().out
    for suffix in (".png", ".sqlite"):
        assert (tmp_path / f"basin_fc1.9_mc1_phi0.07{suffix}").exists()
    main(["hysteresis", "--set", "m_c=0.1", "--range", "4.1", "4.8", "--step", "0.1",
          "--out", str(tmp_path)])
    assert "f_c = 4.5: up 1:2, down fell_backward   <- differs" in capsys.readouterr().out
    for suffix in (".png", ".sqlite"):
        assert (tmp_path / f"hysteresis_f_c_mc0.1{suffix}").exists()


def test_tongue_writes_fold_curves_over_a_grid(tmp_path, capsys):
    main(["tongue", "--set", "f_c=1.6", "--set", "m_c=0.1", "--range", "0.0695", "0.0705",
          "--f-c-range", "1.4", "1.9", "--grid", "3", "2", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert out.count("fold curve") == 2
    for suffix in (".png", ".sqlite"):
        assert (tmp_path / f"tongue_1to1_phi_mc0.1{suffix}").stat().st_size > 1000


def test_a_stale_store_is_set_aside_on_request_and_refused_otherwise(tmp_path, capsys):
    from crw_sym.io.store import Store
    from crw_sym.sweep.procedures import procedure
    path = tmp_path / "A.sqlite"
    small = procedure("A", start=2.9, stop=3.1, step=0.1, n_steps=5)
    Store(path, small.identity(), "0000000000000000+0.0.0").close()
    before = path.read_bytes()
    status, _, err = status_and_output(["sweep", *A_SMALL, "--out", str(tmp_path),
                                        "--no-figures"], capsys)
    assert status == 1 and "was made by code version '0000000000000000" in err
    assert path.read_bytes() == before
    main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures", "--set-aside-stale"])
    assert "set aside as" in capsys.readouterr().out
    assert (tmp_path / "A.0000000000000000+0.0.0.sqlite").read_bytes() == before
    assert len(Store(path).runs()) == 6


@pytest.mark.parametrize("argv, folder", [
    (["continue", "--stop", "3"], "out/branches"), (["tongue", "--range", "0", "1"], "out/tongues"),
    (["hysteresis", "--range", "2", "3"], "out/hysteresis"), (["basin"], "out/basins"),
    (["optimize", "--vary", "f_c=2:3"], "out/optima"), (["pareto", "--vary", "f_c=2:3"],
                                                       "out/fronts"),
    (["animate"], "out/films"), (["sweep"], "out"), (["orbit"], None), (["simulate"], None),
])
def test_each_command_beside_the_sweep_writes_under_its_own_folder(argv, folder):
    """Not among the sweep's stores in out/ (orbit and simulate: only with --out)."""
    from pathlib import Path
    out = _parser().parse_args(argv).out
    assert out == (None if folder is None else Path(folder))
