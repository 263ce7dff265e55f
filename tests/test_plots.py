"""The drawing helpers of auvpf.report: decimated curves that look like the full ones."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from auvpf import report


@pytest.mark.parametrize("n", [1, 2, 1499, 1500, 1501, 4001, 100_000])
def test_min_max_rows_keep_every_extreme_the_ends_and_the_order(n):
    rng = np.random.default_rng(n)
    ys = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    ys[n // 3, 1] = 1e6  # a one-sample spike
    rows = report._min_max_rows(ys)
    assert rows.shape[1] == 3 and rows.shape[0] <= report._MAX_POINTS
    assert (np.diff(rows, axis=0) >= 0).all()
    assert (rows[0] == 0).all() and (rows[-1] == n - 1).all()
    kept = np.take_along_axis(ys, rows, axis=0)
    assert (kept.max(axis=0) == ys.max(axis=0)).all() and (kept.min(axis=0) == ys.min(axis=0)).all()
    # each run of rows keeps its own extremes: no peak wider than a run is lost
    run = max(1, -(-n // ((report._MAX_POINTS - 2) // 2)))
    for start in range(0, n, run):
        inside = (rows >= start) & (rows < start + run)
        values = np.where(inside, kept, np.nan)
        assert np.array_equal(np.nanmax(values, axis=0), ys[start : start + run].max(axis=0))
        assert np.array_equal(np.nanmin(values, axis=0), ys[start : start + run].min(axis=0))


def test_min_max_rows_keep_all_rows_when_some_are_not_finite():
    ys = np.ones((4001, 2))
    ys[7, 1] = np.nan
    assert np.array_equal(report._min_max_rows(ys), np.arange(4001)[:, None].repeat(2, axis=1))


def test_lines_draw_one_curve_per_column_in_the_colours_and_limits_of_plot():
    t = np.linspace(0.0, 400.0, 4001)
    ys = np.stack([np.exp(-t / (10.0 + k)) * (k - 5) for k in range(12)], axis=1)
    ys[2000, 3] = 9.0
    plotted, collected = Figure().subplots(1, 2)
    plotted.plot(t, ys, lw=0.9)
    report._lines(collected, t, ys, report._cycle_colors(), lw=0.9)
    (lc,) = collected.collections
    assert len(lc.get_segments()) == 12 and not collected.lines
    expected = [to_rgba(line.get_color()) for line in plotted.lines]
    assert [tuple(c) for c in lc.get_colors()] == expected
    assert np.allclose(collected.get_xlim(), plotted.get_xlim())
    assert np.allclose(collected.get_ylim(), plotted.get_ylim())
    assert max(seg[:, 1].max() for seg in lc.get_segments()) == 9.0


# --------------------------------------------------------------------------- the figures of a run
MISSION_OF_KIND = {"path_following": "helix.yaml", "parking": "parking.yaml", "waypoints": "waypoints.yaml"}


@pytest.fixture(scope="module")
def short_runs():
    """One 30 s run of each mission kind (the shipped missions, shortened)."""
    from auvpf import simulate
    from auvpf.config import load_mission, mission_from_mapping, resolved_mission_dict
    from helpers import ROOT

    runs = {}
    for kind, name in MISSION_OF_KIND.items():
        data = resolved_mission_dict(load_mission(ROOT / "missions" / name))
        data["simulation"]["duration"] = 30.0
        runs[kind] = simulate.run(mission_from_mapping(data, ROOT / "missions" / name))
    return runs


@pytest.mark.parametrize("kind", list(MISSION_OF_KIND))
def test_every_figure_is_written_for_every_mission_kind(tmp_path, short_runs, kind):
    report.write_plots(short_runs[kind], tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(report.PLOT_FILES)
    for name in report.PLOT_FILES:
        data = (tmp_path / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000, name


def _drawn(result, monkeypatch) -> dict:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    figures = {}
    monkeypatch.setattr(report, "_save", lambda fig, opener, name: figures.setdefault(name, fig))
    report._draw_plots(result, opener=None)
    for fig in figures.values():
        FigureCanvasAgg(fig).draw()
    return figures


def _overlap(a, b) -> float:
    """Area (pixels^2) shared by two display-space bounding boxes."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(w, 0.0) * max(h, 0.0)


@pytest.mark.parametrize("kind", list(MISSION_OF_KIND))
def test_figures_show_the_plane_from_above_log_errors_and_legends_off_the_data(short_runs, monkeypatch, kind):
    result = short_runs[kind]
    figures = _drawn(result, monkeypatch)
    plane, errors = figures["horizontal_and_error.png"].axes[:2]
    assert plane.get_xlabel().startswith("y, east") and plane.get_ylabel().startswith("x, north")
    vehicle = plane.lines[0]
    col = {n: i for i, n in enumerate(result.columns)}
    np.testing.assert_array_equal(vehicle.get_xdata(), result.trajectory[:, col["y"]])  # east to the right
    assert errors.get_yscale() == "log"
    labels = [line.get_label() for line in errors.lines]
    assert "distance to the path" in labels and any("d_e" in lab for lab in labels)
    title = figures["path_3d.png"].axes[0].get_title()
    assert {"path_following": "figure 13.3", "parking": "Parking", "waypoints": "waypoints"}[kind] in title
    if kind == "waypoints":  # numbered on both path figures
        n = len(result.mission.waypoints.points)
        for axis in (plane, figures["path_3d.png"].axes[0]):
            assert {t.get_text().strip() for t in axis.texts} >= {str(i) for i in range(n)}
    for name, fig in figures.items():  # no legend covers the data of any panel
        for axis in fig.axes:
            legend = axis.get_legend()
            if legend is not None:
                assert _overlap(legend.get_window_extent(), axis.get_window_extent()) < 1.0, name
        for legend in fig.legends:
            for axis in fig.axes:
                assert _overlap(legend.get_window_extent(), axis.get_window_extent()) < 1.0, name


def test_controls_have_a_steady_window_column_and_the_speed_panel_has_u0(short_runs, monkeypatch):
    result = short_runs["path_following"]
    figures = _drawn(result, monkeypatch)
    axes = figures["controls.png"].axes
    assert len(axes) == 8
    from_t = 0.6 * result.mission.simulation.duration
    for right in axes[1::2]:  # the right column starts at the steady window
        x = right.lines[0].get_xdata()
        assert x[0] >= from_t - 1e-9 and x[-1] == result.t_end
        y = right.lines[0].get_ydata()
        lo, hi = right.get_ylim()
        assert lo <= y.min() and y.max() <= hi and hi - lo < 2 * (y.max() - y.min()) + 1e-9
    depth, speed = figures["depth_and_speed.png"].axes
    assert depth.yaxis_inverted(), "z is down"
    labels = [line.get_label() for line in speed.lines]
    assert any("u_0" in lab for lab in labels) and any("u_d" in lab for lab in labels)
    u0 = next(line for line in speed.lines if "u_0" in line.get_label()).get_ydata()
    # (13.44): u0 = u0* (1 - chi1 e^(-chi2 t)) e^(-chi3 d_e) with the run's d_e
    sp = result.mission.speed
    col = {n: i for i, n in enumerate(result.columns)}
    t, d_e = result.trajectory[:, 0], result.trajectory[:, col["d_e"]]
    np.testing.assert_allclose(u0, sp.u0_star * (1 - sp.chi1 * np.exp(-sp.chi2 * t)) * np.exp(-sp.chi3 * d_e))
