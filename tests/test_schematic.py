"""The walker drawn from the model's own geometry (crw_positions): Fig 1 and `crw animate`
put every body where Section 2.1 says it is, and the film has the frames asked for."""
import math

import numpy as np
import pytest

from crw_sym.core import kernel
from crw_sym.core.descriptors import step_length
from crw_sym.core.params import Params
from crw_sym.plot import animate, schematic


def _at(params, theta1, L_c):
    return kernel.positions(params.kernel_array(), np.array([theta1, L_c, 0.0, 0.0]))


@pytest.mark.parametrize("theta1, L_c", [(0.0, 0.0), (0.2, 0.03), (-0.3, -0.02)])
def test_the_frame_joins_the_hubs_and_the_mass_rides_its_normal(theta1, L_c):
    p = Params(phi=0.1, L3=0.25)
    at = _at(p, theta1, L_c)
    assert np.allclose(at["body CoM"], (at["rear hub"] + at["fore hub"]) / 2, atol=1e-15)
    assert np.linalg.norm(at["fore hub"] - at["rear hub"]) == pytest.approx(2 * p.L3)
    assert np.linalg.norm(at["rear hub"]) == pytest.approx(p.L)
    offset = at["wobbling mass"] - at["body CoM"]
    assert np.dot(offset, at["fore hub"] - at["rear hub"]) == pytest.approx(0, abs=1e-15)
    assert np.linalg.norm(offset) == pytest.approx(abs(L_c), abs=1e-15)


def test_both_stance_tips_lie_on_the_slope_and_the_landing_leg_touches_it_at_the_guard():
    """Eq (21): the landing leg meets the slope at theta1 = phi + alpha, one step on."""
    p = Params()
    down = schematic.slope_direction(p)
    normal = np.array([math.sin(p.phi), math.cos(p.phi)])
    at = _at(p, p.phi + p.alpha, 0.0)
    assert np.dot(at["fore tip"], normal) == pytest.approx(0, abs=1e-15)
    assert np.dot(at["landing tip"], normal) == pytest.approx(0, abs=1e-15)
    assert np.dot(at["landing tip"], down) == pytest.approx(step_length(p))
    assert np.dot(_at(p, p.phi, 0.0)["landing tip"], normal) > 0     # in the air mid-stance


def test_fig1_is_drawn_to_scale_with_every_leg(tmp_path):
    fig = schematic.fig1(tmp_path / "fig1_model.png", pdf=True)
    assert (tmp_path / "fig1_model.pdf").read_bytes()[:5] == b"%PDF-"
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    wheels = [line.get_xydata() for line in ax.lines if np.isnan(line.get_xdata()).sum() == 8]
    assert len(wheels) == 2
    for xy in wheels:                                   # eight legs of length L
        assert np.allclose(np.linalg.norm(xy[1::3] - xy[0::3], axis=1), Params().L)


def test_a_film_has_one_frame_per_step_of_film_time_and_the_tip_moves_one_chord_per_impact(
        tmp_path):
    from PIL import Image
    p = Params(f_c=3.0)
    f = animate.frames(p, 1.0, 1.0, fps=8, speed=0.5)
    assert len(f.t) == 16
    impacts = np.searchsorted(simulate_impacts(p, 1.0), f.t, side="right")
    assert np.allclose(np.linalg.norm(f.origin, axis=1), impacts * step_length(p))
    files = animate.animate(p, 0.5, tmp_path, fps=8, dpi=30, snapshots=2, mp4=False)
    assert [x.name for x in files] == ["walker.gif", "walker_strip.png"]
    with Image.open(tmp_path / "walker.gif") as im:
        assert im.n_frames == 4


def simulate_impacts(params, t_end):
    from crw_sym import simulate
    return simulate(params, t_end).steps["t_impact"]


def test_a_fall_is_shown_up_to_where_the_run_ends():
    case = animate.CASES["fall"]
    f = animate.frames(case.params, case.t_end, 0.5, fps=10)
    assert f.status == "fell_backward" and f.t[-1] < f.t_final <= f.t[-1] + 0.1


def test_crw_animate_films_a_case_with_set_on_top(tmp_path, capsys):
    from crw_sym.cli import main
    assert main(["animate", "--case", "1to1", "--set", "m_c=0.5", "--shown", "0.4", "--fps",
                 "5", "--dpi", "30", "--snapshots", "2", "--out", str(tmp_path)]) == 0
    assert "1to1.gif" in capsys.readouterr().out
    assert (tmp_path / "1to1_strip.png").is_file()
    assert animate.request("1to1", [("m_c", 0.5)])[0] == Params(f_c=3.0, m_c=0.5)
    assert main(["animate", "--case", "2to3", "--out", str(tmp_path)]) == 1
    assert "must be one of 1to1, 1to2, fall" in capsys.readouterr().err
