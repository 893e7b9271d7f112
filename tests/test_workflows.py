"""The workflows behind the gait commands, called as functions, and their saved results:
one versioned format that reads back what was computed."""
import numpy as np
import pytest

from crw_sym import Params
from crw_sym.gait.basins import basin, save_basin
from crw_sym.gait.continuation import continue_with_doublings, save_branch
from crw_sym.gait.hysteresis import differences, hysteresis, save_hysteresis
from crw_sym.gait.orbits import GaitError, find_gait
from crw_sym.gait.tongues import save_tongue, tongue
from crw_sym.io.results import load, save
from crw_sym.io.store import STORE_VERSION, StoreError
from crw_sym.sweep.procedures import ProcedureError, configure
from crw_sym.util.files import OutputError


def test_a_period_doubling_is_followed_onto_the_doubled_branch_and_saved(tmp_path):
    """At m_c = 0.1 kg the 1:2 gait continued down from f_c = 3.5 Hz doubles; one level of
    switching continues the 2:4 gait born there."""
    g = find_gait(Params(f_c=3.5, m_c=0.1), 1, 2)
    done = continue_with_doublings(g, "f_c", stop=2.0, depth=1, progress=False)
    assert [(c.start.n, c.start.m, c.depth) for c in done][:2] == [(1, 2, 0), (2, 4, 1)]
    assert any(q.kind == "period_doubling" for q in done[0].branch.points)
    branch = done[1].branch
    saved = load(save_branch(branch, g.params, tmp_path / "b.sqlite"))
    assert (saved.kind, saved.code_version, saved.params) == ("branch", STORE_VERSION, g.params)
    assert saved.settings == {"parameter": "f_c", "n": 2, "m": 4}
    points = saved.tables["points"]
    np.testing.assert_array_equal(points["value"], [q.value for q in branch.points])
    np.testing.assert_array_equal(points["theta1_d"], [q.z[1] for q in branch.points])
    np.testing.assert_array_equal(points["mu0_re"] + 1j * points["mu0_im"],
                                  [q.multipliers[0] for q in branch.points])
    assert list(points["kind"]) == [q.kind for q in branch.points]


def test_without_doublings_only_the_first_branch_is_continued():
    g = find_gait(Params(f_c=3.5, m_c=0.1), 1, 2)
    done = continue_with_doublings(g, "f_c", stop=3.4, max_points=5, progress=False)
    assert len(done) == 1 and done[0].depth == 0 and done[0].no_switch == []


def test_a_tongue_is_its_fold_curves_over_a_grid_and_reads_back(tmp_path):
    g = find_gait(Params(f_c=1.6, m_c=0.1))
    t = tongue(g, "phi", (0.0695, 0.0705), f_c_range=(1.4, 1.9), grid=(3, 2),
               progress=False)
    assert len(t.curves) == 2 and t.labels.shape == (3, 2)
    saved = load(save_tongue(t, tmp_path / "t.sqlite"))
    grid, folds = saved.tables["grid"], saved.tables["folds"]
    np.testing.assert_array_equal(grid["label"].reshape(3, 2), t.labels)
    np.testing.assert_array_equal(grid["f_c"].reshape(3, 2)[:, 0], t.f_c)
    for k, c in enumerate(t.curves):
        np.testing.assert_array_equal(folds["q"][folds["curve"] == k], c.q)
        np.testing.assert_array_equal(folds["L_c"][folds["curve"] == k], [z[0] for z in c.z])


def test_a_branch_without_a_fold_has_no_tongue():
    g = find_gait(Params(f_c=3.0))
    with pytest.raises(GaitError, match="no fold on the 1:1 branch from f_c = 3.0"):
        tongue(g, "phi", (0.06, 0.08), f_c_range=(2.0, 3.05), max_points=3, progress=False)


def test_hysteresis_saves_both_passes(tmp_path):
    p = Params(m_c=0.1)
    up, down = hysteresis(p, "f_c", 3.5, 3.6, 0.1, t_transient=5.0)
    assert [v for v, _, _ in differences(up, down)] == [3.5, 3.6]
    passes = load(save_hysteresis(up, down, p, "f_c", tmp_path / "h.sqlite")).tables["passes"]
    assert list(passes["direction"]) == ["up", "up", "down", "down"]
    np.testing.assert_array_equal(passes["value"], [3.5, 3.6, 3.6, 3.5])
    np.testing.assert_array_equal(passes["f_w"], np.r_[up.f_w, down.f_w])
    assert tuple(passes["label"]) == up.labels + down.labels


def test_a_basin_reads_back_cell_by_cell(tmp_path):
    b = basin(Params(f_c=1.9), [3.0, 4.0], [0.0, 1.0, 2.0], t_transient=5.0, n_steps=3,
              progress=False)
    grid = load(save_basin(b, tmp_path / "b.sqlite")).tables["grid"]
    np.testing.assert_array_equal(grid["label"].reshape(2, 3), b.labels)
    np.testing.assert_array_equal(grid["impact_phase"].reshape(2, 3), b.impact_phase)
    np.testing.assert_array_equal(grid["theta1_d"].reshape(2, 3)[:, 0], b.theta1_d)


def test_a_saved_result_replaces_its_own_kind_but_never_a_store(tmp_path):
    p = Params()
    path = save(tmp_path / "r.sqlite", "basin", p, {"grid": {"x": [1.0, 2.0]}})
    save(path, "basin", p, {"grid": {"x": [3.0]}})
    np.testing.assert_array_equal(load(path).tables["grid"]["x"], [3.0])
    from crw_sym.io.store import Store
    from crw_sym.sweep.procedures import procedure
    Store(tmp_path / "A.sqlite", procedure("A").identity(), STORE_VERSION).close()
    before = (tmp_path / "A.sqlite").read_bytes()
    with pytest.raises(OutputError, match="holds an SQLite store"):
        save(tmp_path / "A.sqlite", "basin", p, {"grid": {"x": [1.0]}})
    assert (tmp_path / "A.sqlite").read_bytes() == before
    with pytest.raises(StoreError, match="is not a saved result"):
        load(tmp_path / "A.sqlite")
    with pytest.raises(ValueError, match="must be 1-d and equally long"):
        save(path, "basin", p, {"grid": {"x": [1.0], "y": [1.0, 2.0]}})


def test_the_command_line_settings_split_into_a_procedure_and_its_base():
    proc, base, masses = configure("B", [("f_c", 3.0), ("A_m", 0.04)], [0.1, 0.1, 0.5],
                                   step=0.01, n_steps=None)
    assert proc.fixed == {"f_c": 3.0} and proc.step == 0.01 and proc.n_steps == 20
    assert base.A_m == 0.04 and masses == (0.1, 0.5)
    with pytest.raises(ProcedureError, match="m_c is swept by procedure B .use --masses"):
        configure("B", [("m_c", 1.0)])


def test_the_workflows_refuse_what_would_hang_before_any_work(monkeypatch):
    """The API behind the commands checks its ranges and sizes itself."""
    from crw_sym.gait.basins import basin_over
    from crw_sym.sweep.procedures import procedure
    g = find_gait(Params(f_c=3.0))
    with pytest.raises(ValueError, match="stop = nan: must be finite"):
        continue_with_doublings(g, "f_c", stop=float("nan"), progress=False)
    with pytest.raises(ValueError, match=r"depth = -1: must be an integer in \[0, inf\)"):
        continue_with_doublings(g, "f_c", stop=3.1, depth=-1, progress=False)
    with pytest.raises(ValueError, match=r"f_c_range = \(3.0, 1.0\): must be increasing"):
        tongue(g, "phi", (0.06, 0.08), f_c_range=(3.0, 1.0), progress=False)
    with pytest.raises(ValueError, match="theta1_d = inf: must be finite"):
        basin_over(Params(f_c=1.9), (3.0, float("inf")), (2, 2), progress=False)
    monkeypatch.setenv("CRW_MAX_POINTS", "100")
    with pytest.raises(ValueError, match=r"grid = \(10, 11\): the grid of starts would need 110 "):
        basin_over(Params(f_c=1.9), grid=(10, 11), progress=False)
    with pytest.raises(ValueError, match=r"grid = \(20, 20\): the brute-force grid would need 400"):
        tongue(g, "phi", (0.06, 0.08), grid=(20, 20), progress=False)
    with pytest.raises(ValueError, match="step = 0.01: both passes of f_c from 3 to 4 would "
                                         "need 202 points"):
        hysteresis(Params(), "f_c", 3.0, 4.0, 0.01)
    with pytest.raises(ValueError, match="step = 0.01: procedure A's grid of f_c from 0 to 5 "
                                         "would need 501 points"):
        procedure("A", step=0.01)


def test_a_run_and_a_gait_are_saved_in_the_one_format(tmp_path, capsys):
    """`crw simulate` and `crw orbit` with --out save what they computed, as the other
    commands do."""
    from crw_sym.cli import main
    from crw_sym.core.descriptors import describe
    from crw_sym.core.simulate import simulate
    assert main(["simulate", "--set", "f_c=3.0", "--t-end", "10", "--out", str(tmp_path)]) == 0
    assert main(["orbit", "--set", "f_c=3.0", "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().out.count(f"written to {tmp_path}") == 2
    run = load(tmp_path / "run_fc3_mc1_phi0.07.sqlite")
    expected = describe(simulate(Params(f_c=3.0), 10.0, rtol=1e-10, atol=1e-10))
    assert (run.kind, run.code_version, run.settings["status"]) == ("run", STORE_VERSION,
                                                                    "walking")
    np.testing.assert_array_equal(run.tables["steps"]["T"], expected["T"])
    np.testing.assert_array_equal(run.tables["steps"]["psi_vertical_2"],  # NaN kept
                                  expected["psi_vertical_2"])
    gait = load(tmp_path / "gait_1to1_fc3_mc1.sqlite")
    g = find_gait(Params(f_c=3.0))
    assert gait.settings == {"n": 1, "m": 1, "stable": True}
    np.testing.assert_array_equal(gait.tables["multipliers"]["re"], g.multipliers.real)
    assert gait.tables["z"]["theta1_d"][0] == g.z[1] and gait.tables["z"]["f_w"][0] == g.f_w


def test_a_branchs_psi_is_computed_once_and_saved_with_it(tmp_path):
    """The bifurcation figure only draws: psi of every point comes from the branch
    (continuation.with_phases, one simulated period each), and is saved with it."""
    from crw_sym.gait.orbits import phases
    p = Params(f_c=1.6, m_c=0.1)
    done = continue_with_doublings(find_gait(p), "f_c", stop=1.7, max_points=6, progress=False)
    branch = done[0].branch
    for q in branch.points[:3]:
        want = phases(Params(f_c=q.value, m_c=0.1), q.z, 1, 1)[0]
        assert q.psi == want
    saved = load(save_branch(branch, p, tmp_path / "b.sqlite"))
    np.testing.assert_array_equal(saved.tables["points"]["psi_vertical"],
                                  [q.psi for q in branch.points])
