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
