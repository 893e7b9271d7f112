"""The time-series figures of Section 3 are drawn, and show what the paper says."""
import numpy as np

from crw_sym import figures


def test_fig4_tracking_error_jumps_after_every_impact(tmp_path):
    """Fig 4 (f_c = 3.0 Hz): the walker walks; L_c-dot jumps up at each impact (Eq 20)."""
    run = figures.time_series(3.0, tmp_path / "fig4.png")
    assert run.status == "walking" and (tmp_path / "fig4.png").stat().st_size > 10_000
    assert np.all(run.steps["L_c_d_plus"] > run.steps["L_c_d_minus"])


def test_fig8_is_a_1_to_2_entrained_step_with_t_c_either_side_of_t_w(tmp_path):
    """Section 4.2: m_c = 0.1 kg, f_c = 3.5 Hz: two minima of L_c in one step, T = 2 / f_c."""
    step = figures.fig8(tmp_path / "fig8.png")
    assert abs((step["t_impact"] - step["t_start"]) - 2 / 3.5) < 1e-6
    assert step["n_tc"] == 2 and step["t_c"][0] < step["t_w"] < step["t_c"][1]


def test_fig3_and_fig5_are_written(tmp_path):
    figures.time_series(1.0, tmp_path / "fig3.png", t_end=5.0)
    runs = figures.fig5(tmp_path / "fig5.png", t_end=5.0)
    assert len(runs) == 3
    assert all((tmp_path / f).stat().st_size > 10_000 for f in ("fig3.png", "fig5.png"))
