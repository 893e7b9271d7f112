"""The model figures show what the paper says, are drawn once from what model_series
computed once, are redrawn only when their inputs change, and keep their legends off
the data."""
import dataclasses

import numpy as np
import pytest

from crw_sym.cli import main
from crw_sym.plot import gaits, paper
from crw_sym.sweep import model_series

A_SMALL = ["--procedures", "A", "--start", "2.9", "--stop", "3.1", "--step", "0.1",
           "--steps", "5", "--masses", "0.1", "1.0", "--quiet"]


def test_fig4_tracking_error_jumps_after_every_impact():
    """Fig 4 (f_c = 3.0 Hz): the walker walks; L_c-dot jumps up at each impact (Eq 20)."""
    table, run = model_series.series(3.0, t_end=5.0)
    assert run.status == "walking" and set(model_series.SERIES) < set(table)
    assert np.all(run.steps["L_c_d_plus"] > run.steps["L_c_d_minus"])


def test_fig8_is_a_1_to_2_entrained_step_with_t_c_either_side_of_t_w():
    """Section 4.2: m_c = 0.1 kg, f_c = 3.5 Hz: two minima of L_c in one step, T = 2 / f_c."""
    table, marks = model_series.fig8_step(n=50)
    when = dict(zip(marks["name"], marks["time"]))
    assert abs(when["T"] - 2 / 3.5) < 1e-6
    assert 0 < when["t_c1"] < when["t_w"] < when["t_c2"] < when["T"]
    assert table["t"][0] > 0 and table["t"][-1] < when["T"]


def test_fig5_records_how_each_of_its_three_runs_ends():
    """Fig 5's panels at 1.85, 1.90, 1.95 Hz, each with its outcome and end (the derived
    model walks all three; the paper's (b) falls backward)."""
    table, runs = model_series.fig5_runs(t_end=5.0)
    assert list(runs["f_c"]) == list(model_series.F_C_FIG5)
    assert set(np.unique(table["f_c"])) == set(model_series.F_C_FIG5)
    assert all(t <= 5.0 for t in runs["t_final"])


def test_R_of_the_rimless_wheel_is_cos_2_alpha_for_a_vanishing_wobbling_mass():
    """Eq (22) at beta -> 0: the rimless wheel's cos(2 alpha)."""
    assert model_series.R(np.pi / 8, 1e-9) == pytest.approx(np.cos(np.pi / 4), abs=1e-8)


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """A small sweep with its figures, drawn once: `crw sweep` end to end, so the tests on
    it are workflows (left out of `make check`)."""
    out = tmp_path_factory.mktemp("drawn")
    assert main(["sweep", *A_SMALL, "--out", str(out), "--pdf"]) == 0
    return out


@pytest.mark.workflow
def test_every_figure_is_png_at_300_dpi_and_pdf(drawn):
    from PIL import Image
    names = [f for _, _, f, _ in paper.STORE_FIGURES if f.endswith("fc")]
    names += ["fig1_model", "fig2_R", "fig3", "fig4", "fig5", "fig8"]
    for name in names:
        with Image.open(drawn / f"{name}.png") as im:
            assert round(im.info["dpi"][0]) == 300, name
        assert (drawn / f"{name}.pdf").read_bytes()[:5] == b"%PDF-", name


@pytest.mark.workflow
def test_nothing_unchanged_is_redrawn_and_a_changed_store_is(drawn):
    assert paper.draw_everything(drawn, pdf=True) == []
    (drawn / "fig3.pdf").unlink()
    assert paper.draw_everything(drawn, pdf=True) == ["fig3.png"]
    wider = [*A_SMALL[:5], "3.2", *A_SMALL[6:]]
    assert main(["sweep", *wider, "--out", str(drawn), "--no-figures"]) == 0
    assert set(paper.draw_everything(drawn, pdf=True)) == {
        f"{f}.png" for name, _, f, _ in paper.STORE_FIGURES if name == "A"}


@pytest.mark.workflow
def test_crw_plot_says_when_no_figure_needed_drawing(drawn, capsys):
    paper.draw_everything(drawn, pdf=True)
    assert main(["plot", "--out", str(drawn), "--pdf"]) == 0
    assert f"figures: none changed in {drawn}" in capsys.readouterr().out


def _overlaps(fig):
    """Pairs (axes title, legend) where a legend covers part of a panel."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    FigureCanvasAgg(fig).draw()
    renderer = fig.canvas.get_renderer()
    boxes = [ax.get_window_extent(renderer) for ax in fig.axes if ax.get_visible()]
    legends = [lg.get_window_extent(renderer) for lg in fig.legends]
    return [(i, j) for i, a in enumerate(boxes) for j, b in enumerate(legends) if a.overlaps(b)]


@pytest.mark.workflow
@pytest.mark.parametrize("kind", ["frequency", "phase", "failures", "speed"])
def test_legends_lie_outside_every_panel_and_the_x_axis_spans_the_grid(drawn, kind):
    from crw_sym.io.store import Store
    with Store(drawn / "A.sqlite") as store:
        fig = getattr(gaits, kind)(store, title="t")
        values = [r["value"] for r in store.runs()]
    assert fig.legends and not _overlaps(fig)
    lo, hi = fig.axes[0].get_xlim()
    assert lo <= min(values) and hi >= max(values)
    panels = [ax for ax in fig.axes if ax.get_visible() and "Lyapunov" not in ax.get_ylabel()]
    assert len({ax.get_ylim() for ax in panels}) == 1       # the Lyapunov panels: their own


def test_the_prototype_figure_keeps_its_whole_title(tmp_path):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from crw_sym.io.store import Store
    main(["sweep", "--procedures", "P", "--start", "2.9", "--stop", "3.0", "--step", "0.1",
          "--steps", "3", "--quiet", "--no-figures", "--out", str(tmp_path)])
    name, kind, _, title = paper.STORE_FIGURES[-1]
    with Store(tmp_path / f"{name}.sqlite") as store:
        fig = getattr(gaits, kind)(store, title=title)
    FigureCanvasAgg(fig).draw()
    box = fig._suptitle.get_window_extent()
    assert box.x0 >= 0 and box.x1 <= fig.bbox.width


@pytest.mark.workflow
def test_fig8_draws_t_c1_and_t_c2_with_different_markers(drawn):
    from crw_sym.io import results
    tables = results.load(drawn / model_series.FILE).tables
    fig = paper.fig8(tables["fig8"], tables["fig8_marks"])
    markers = {line.get_label(): line.get_marker() for line in fig.axes[1].lines}
    assert markers["$t_{c1}$ (minimum of $L_c$)"] == "o"
    assert markers["$t_{c2}$ (minimum of $L_c$)"] == "x"


def test_the_model_series_are_computed_once_per_code_version_and_module(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(model_series, "compute",
                        lambda base: calls.append(1) or {"x": {"y": [1.0]}})
    assert model_series.load_or_compute(tmp_path)[1] is True
    tables, computed = model_series.load_or_compute(tmp_path)
    assert not computed and list(tables["x"]["y"]) == [1.0] and len(calls) == 1
    monkeypatch.setattr(model_series, "_source", lambda: "another module")
    assert model_series.load_or_compute(tmp_path)[1] is True and len(calls) == 2


@pytest.mark.workflow
def test_fresh_model_figures_are_known_by_their_digest_without_reading_the_tables(drawn,
                                                                                  monkeypatch):
    base = paper.model_base(drawn)
    monkeypatch.setattr(model_series, "load_or_compute", lambda *a: pytest.fail("read"))
    assert paper.draw_model_figures(drawn, pdf=True, base=base) == []
    assert model_series.saved_digest(drawn, base) is not None
    assert model_series.saved_digest(drawn, dataclasses.replace(base, A_m=0.01)) is None


def _empty_panels(fig):
    """The visible panels that show nothing: no data line (reference lines drawn in axes
    coordinates do not count), collection, image or note."""
    def data(ax):
        lines = [ln for ln in ax.lines if ln.get_transform() == ax.transData
                 and np.isfinite(np.asarray(ln.get_ydata(), float)).any()]
        return lines or ax.collections or ax.images or ax.texts or ax.patches
    return [ax.get_title() or ax.get_ylabel() for ax in fig.axes
            if ax.get_visible() and not data(ax)]


@pytest.mark.workflow
def test_no_panel_of_any_figure_is_empty(drawn):
    """Every panel of every figure shows data or says why it has none (a Lyapunov panel
    of a mass without unlocked runs, a failure panel without failures)."""
    from crw_sym.io import results
    from crw_sym.io.store import Store
    from crw_sym.plot import schematic
    figures = {}
    with Store(drawn / "A.sqlite") as store:
        for _, kind, file, title in paper.STORE_FIGURES:
            figures[file] = getattr(gaits, kind)(store, title=title)
    t = results.load(drawn / model_series.FILE).tables
    base = paper.model_base(drawn)
    figures |= {"fig1": schematic.fig1(), "fig2": paper.fig2(t["fig2"]),
                "fig3": paper.time_series(t["fig3"], base, number=3),
                "fig4": paper.time_series(t["fig4"], base, number=4),
                "fig5": paper.fig5(t["fig5"], t["fig5_runs"], base),
                "fig8": paper.fig8(t["fig8"], t["fig8_marks"])}
    empty = {name: _empty_panels(fig) for name, fig in figures.items()}
    assert not any(empty.values()), empty


@pytest.mark.workflow
def test_a_subset_sweep_draws_its_procedures_figures_only_and_the_model_honours_set(
        tmp_path):
    """`crw sweep --procedures B --set A_m=...` draws B's figures and no model figure;
    a sweep of A draws the model figures at A's parameters, --set included."""
    small_b = ["--procedures", "B", "--start", "0.1", "--stop", "0.101", "--steps", "3",
               "--masses", "0.3", "--set", "A_m=0.04", "--quiet", "--out", str(tmp_path)]
    assert main(["sweep", *small_b]) == 0
    drawn = {p.stem for p in tmp_path.glob("*.png")}
    assert drawn == {f for name, _, f, _ in paper.STORE_FIGURES if name == "B"}
    assert not (tmp_path / model_series.FILE).exists()
    a = tmp_path / "a"
    assert main(["sweep", *A_SMALL[:10], "--masses", "0.1", "--set", "A_m=0.04", "--out",
                 str(a)]) == 0
    from crw_sym.io import results
    assert results.load(a / model_series.FILE).params.A_m == 0.04
    assert paper.model_base(a).A_m == 0.04
