"""The `crw` command line, end to end on small grids."""
import subprocess
import sys

import pytest

from crw_sym.cli import main

A_SMALL = ["--procedures", "A", "--start", "2.9", "--stop", "3.1", "--step", "0.1",
           "--steps", "5", "--masses", "0.1", "1.0", "--quiet"]


def test_help_names_every_subcommand():
    out = subprocess.run([sys.executable, "-m", "crw_sym.cli", "--help"], capture_output=True,
                         text=True, check=True).stdout
    for command in ("sweep", "export", "plot", "simulate"):
        assert command in out


def test_sweep_writes_store_csv_figures_and_a_summary(tmp_path, capsys):
    main(["sweep", *A_SMALL, "--out", str(tmp_path)])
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
    main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures"])
    assert "procedure A: 0 runs computed, 6 in" in capsys.readouterr().out


def test_export_and_plot_read_existing_stores(tmp_path, capsys):
    main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures"])
    main(["export", str(tmp_path / "A.sqlite"), "-o", str(tmp_path / "again.csv")])
    assert (tmp_path / "again.csv").read_bytes() == (tmp_path / "A.csv").read_bytes()
    (tmp_path / "fig6_fw_vs_fc.png").unlink(missing_ok=True)
    main(["plot", "--out", str(tmp_path), "--pdf"])
    assert (tmp_path / "fig6_fw_vs_fc.png").exists() and (tmp_path / "fig6_fw_vs_fc.pdf").exists()


def test_simulate_reports_the_entrainment(capsys):
    main(["simulate", "--set", "f_c=3.0", "--t-end", "30"])
    out = capsys.readouterr().out
    assert "status: walking" in out and "entrainment of the last 20: 1:1" in out


@pytest.mark.parametrize("argv, message", [
    (["sweep", "--set", "mass=2"], "expected NAME=VALUE with NAME one of"),
    (["sweep", "--set", "A_m=big"], "is not a number"),
    (["sweep", "--procedures", "A", "B", "--step", "0.1"], "need exactly one procedure"),
    (["sweep", "--procedures", "A", "--step", "-1"], "step = -1.0: must be > 0"),
    (["sweep", "--procedures", "Q"], "procedure = 'Q': must be one of"),
    (["sweep", "--procedures", "A", "--set", "f_c=1"], "f_c is swept by procedure A"),
    (["simulate", "--set", "m_c=-1"], "m_c = -1.0: must be > 0"),
    (["export", "/nonexistent/A.sqlite"], "no such store"),
])
def test_bad_arguments_exit_with_a_message(argv, message, capsys, tmp_path):
    with pytest.raises(SystemExit) as exc:
        main(argv + (["--out", str(tmp_path)] if argv[0] == "sweep" else []))
    text = str(exc.value.code) + capsys.readouterr().err
    assert message in text


def test_orbit_continue_and_basin_report_and_write(tmp_path, capsys):
    main(["orbit", "--set", "f_c=3.0"])
    out = capsys.readouterr().out
    assert "1:1 gait" in out and "Floquet multipliers" in out and out.strip().endswith("stable")
    main(["continue", "--set", "f_c=1.6", "--set", "m_c=0.1", "--stop", "2.2",
          "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert out.count("fold at f_c = ") == 2 and "closed on its first point" in out
    assert (tmp_path / "branch_f_c_1to1_mc0.1.png").stat().st_size > 10_000
    main(["basin", "--set", "f_c=1.9", "--grid", "3", "4", "--transient", "20", "--steps", "5",
          "--out", str(tmp_path)])
    assert "written to" in capsys.readouterr().out
    assert (tmp_path / "basin_fc1.9_mc1_phi0.07.png").exists()


def test_orbit_without_a_gait_exits_with_the_newton_history():
    with pytest.raises(SystemExit, match=r"crw orbit: Newton for the 1:1 gait .* history"):
        main(["orbit", "--set", "f_c=2.0", "--set", "m_c=0.1"])


def test_tongue_writes_fold_curves_over_a_grid(tmp_path, capsys):
    main(["tongue", "--set", "f_c=1.6", "--set", "m_c=0.1", "--range", "0.0695", "0.0705",
          "--f-c-range", "1.4", "1.9", "--grid", "3", "2", "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert out.count("fold curve") == 2
    assert (tmp_path / "tongue_1to1_phi_mc0.1.png").stat().st_size > 10_000


def test_hysteresis_prints_where_the_passes_differ(tmp_path, capsys):
    main(["hysteresis", "--set", "m_c=0.1", "--range", "4.1", "4.8", "--step", "0.1",
          "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert "f_c = 4.5: up 1:2, down fell_backward   <- differs" in out
    assert (tmp_path / "hysteresis_f_c_mc0.1.png").exists()


def test_a_stale_store_is_set_aside_on_request_and_refused_otherwise(tmp_path, capsys):
    from crw_sym.store import Store
    from crw_sym.procedures import procedure
    path = tmp_path / "A.sqlite"
    small = procedure("A", start=2.9, stop=3.1, step=0.1, n_steps=5)
    Store(path, small.identity(), "0000000000000000+0.0.0").close()
    before = path.read_bytes()
    with pytest.raises(SystemExit, match="was made by code version '0000000000000000"):
        main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures"])
    assert path.read_bytes() == before
    main(["sweep", *A_SMALL, "--out", str(tmp_path), "--no-figures", "--set-aside-stale"])
    assert "set aside as" in capsys.readouterr().out
    assert (tmp_path / "A.0000000000000000+0.0.0.sqlite").read_bytes() == before
    assert len(Store(path).runs()) == 6
