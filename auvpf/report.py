"""Output files of one run: CSV time series, summary metrics, the resolved mission, plots.

:func:`write_outputs` turns a :class:`auvpf.simulate.SimResult` into a folder:

=========================  ==============================================================
file                       content
=========================  ==============================================================
trajectory.csv             one header line (the names of ``result.columns``), then one row
                           per saved sample of ``result.trajectory``; SI units, radians
estimates.csv              header ``t,<result.estimate_names...>``, rows of
                           ``result.estimates`` (column 0 is t, s)
summary.json               status and the metrics of :func:`summarise`
resolved.yaml              the mission with every default filled in and every file inlined
                           (:func:`auvpf.config.resolved_mission_dict`); running it again
                           reproduces trajectory.csv bit for bit
path_3d.png                figure 13.3: vehicle and reference path in 3-D (z down)
horizontal_and_error.png   figure 13.4: a) the horizontal plane, b) d_e(t)
controls.png               figure 13.5: tau_u, tau_r (yaw), tau_q (pitch), tau_p (roll)
errors.png                 gamma1, gamma2, phi, u~ = u - u_d (13.41), and the adaptive
                           estimates theta1..theta4 relative to their nominal values
=========================  ==============================================================

The column layout of trajectory.csv is the one of ``SimResult.columns`` (defined in
:mod:`auvpf.simulate`). The CSV values are printed with ``%.10g``: ten significant
digits, enough to plot and to compare two runs of the same build, not to restart one.

Every file is written atomically: into a hidden temporary file in the output folder,
then moved into place with :func:`os.replace`, so that a reader never sees half a file.
The figures are drawn with matplotlib's object-oriented API on the Agg canvas
(:class:`matplotlib.figure.Figure`), never through pyplot, so no global figure state is
kept and nothing needs closing; no display is needed.
"""

from __future__ import annotations

import json
import math
import os
import secrets
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Sequence

import numpy as np
import yaml

from auvpf.config import resolved_mission_dict

__all__ = [
    "DATA_FILES",
    "PLOT_FILES",
    "STEADY_FRACTION",
    "summarise",
    "write_outputs",
    "write_plots",
]

DATA_FILES = ("trajectory.csv", "estimates.csv", "summary.json", "resolved.yaml")
"""Files that :func:`write_outputs` always writes."""

PLOT_FILES = ("path_3d.png", "horizontal_and_error.png", "controls.png", "errors.png")
"""Figures that :func:`write_outputs` writes unless ``plots`` is False."""

STEADY_FRACTION = 0.4
"""The steady-state window is the last 40 % of the requested duration."""

_DPI = 110  # dots per inch of every PNG


# --------------------------------------------------------------------------- metrics
def _column(result: Any, name: str) -> np.ndarray:
    try:
        return result.trajectory[:, list(result.columns).index(name)]
    except ValueError:
        raise ValueError(
            f"trajectory has no column {name!r} (expected it among {', '.join(result.columns)})"
        ) from None


def _num(x: Any) -> float | None:
    """A JSON-safe float: None for a missing or non-finite value."""
    x = float(x)
    return x if math.isfinite(x) else None


def _abs_max(x: np.ndarray) -> float | None:
    return _num(np.max(np.abs(x))) if x.size else None


def summarise(result: Any) -> dict:
    """The content of summary.json, from a :class:`auvpf.simulate.SimResult`.

    Keys:

    * ``mission``, ``status`` (``"ok"`` or ``"failed"``), ``reason`` (``""`` when ok),
      ``t_end`` (s, ``result.t_end``: the time of the last saved sample), ``steps`` (RK4
      steps taken), ``wall_time_s`` (s, ``result.wall_time_s``: the simulation's wall time).
    * ``steady``: metrics over the samples with ``t >= from_t``, where
      ``from_t = t0 + (1 - 0.4) * duration`` (s) is the start of the last 40 % of the
      *requested* duration, t0 the time of the first sample (0 if there is none) and
      ``duration`` the mission's ``simulation.duration``. A failed run may stop before
      ``from_t``: then every metric below is null. The comparison allows a round-off of
      1e-9 relative so that the sample at exactly ``from_t`` is included.

      - ``d_e_max``, m: max d_e, the distance to the virtual vessel (13.11);
      - ``d_e_mean``, m: arithmetic mean of d_e over the window's samples (they are
        equally spaced, so this is the time average at the output step);
      - ``gamma1_abs_max``, ``gamma2_abs_max``, rad: max |gamma1|, max |gamma2|, the
        orientation errors (13.32);
      - ``phi_abs_max``, rad: max |phi|, the roll angle.
    * ``max_abs_tau``: max |tau_u| (N), |tau_p| (roll), |tau_q| (pitch), |tau_r| (yaw),
      N m, over every saved sample of the run (null if there is none).
    * ``tau_u_peak``: ``value`` (N), the signed tau_u at the sample of max |tau_u| (the
      first such sample), and ``t`` (s), its time.
    """
    t = _column(result, "t")
    sim = result.mission.simulation
    t0 = float(t[0]) if t.size else 0.0
    from_t = t0 + (1.0 - STEADY_FRACTION) * sim.duration
    window = t >= from_t - 1e-9 * max(1.0, abs(from_t))
    d_e = _column(result, "d_e")[window]
    steady = {
        "from_t": from_t,
        "d_e_max": _num(np.max(d_e)) if d_e.size else None,
        "d_e_mean": _num(np.mean(d_e)) if d_e.size else None,
        "gamma1_abs_max": _abs_max(_column(result, "gamma1")[window]),
        "gamma2_abs_max": _abs_max(_column(result, "gamma2")[window]),
        "phi_abs_max": _abs_max(_column(result, "phi")[window]),
    }
    max_abs_tau = {name: _abs_max(_column(result, name)) for name in ("tau_u", "tau_p", "tau_q", "tau_r")}
    tau_u = _column(result, "tau_u")
    if tau_u.size:
        k = int(np.argmax(np.abs(tau_u)))
        peak = {"value": _num(tau_u[k]), "t": _num(t[k])}
    else:
        peak = {"value": None, "t": None}
    return {
        "mission": result.mission.name,
        "status": result.status,
        "reason": result.reason,
        "t_end": _num(result.t_end),
        "steps": int(result.steps),
        "wall_time_s": _num(result.wall_time_s),
        "steady": steady,
        "max_abs_tau": max_abs_tau,
        "tau_u_peak": peak,
    }


# --------------------------------------------------------------------------- files
@contextmanager
def _atomic(path: Path) -> Iterator[Any]:
    """Open a binary temporary file beside ``path``; move it onto ``path`` on success."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        with open(tmp, "xb") as fh:
            yield fh
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _write_text(path: Path, text: str) -> None:
    with _atomic(path) as fh:
        fh.write(text.encode("utf-8"))


def _write_csv(path: Path, names: Sequence[str], data: np.ndarray) -> None:
    if data.ndim != 2 or data.shape[1] != len(names):
        raise ValueError(f"{path.name}: data has shape {data.shape} (expected (n, {len(names)}))")
    with _atomic(path) as fh:
        np.savetxt(fh, data, fmt="%.10g", delimiter=",", header=",".join(names), comments="")


def write_outputs(result: Any, outdir: Path, plots: bool = True) -> dict:
    """Write every output file of ``result`` (an :class:`auvpf.simulate.SimResult`) into
    ``outdir`` (created if needed) and return the summary (:func:`summarise`).

    With ``plots=False`` no figure is drawn, and figures left in ``outdir`` by an earlier
    run are removed so that the folder describes one run only. summary.json is written
    last, so that once it is new every other file is too.
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    summary = summarise(result)
    resolved = yaml.safe_dump(resolved_mission_dict(result.mission), sort_keys=False)
    _write_text(outdir / "resolved.yaml", resolved)
    _write_csv(outdir / "trajectory.csv", result.columns, result.trajectory)
    _write_csv(outdir / "estimates.csv", ("t", *result.estimate_names), result.estimates)
    if plots:
        write_plots(result, outdir)
    else:
        for name in PLOT_FILES:
            (outdir / name).unlink(missing_ok=True)
    _write_text(outdir / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")
    return summary


# --------------------------------------------------------------------------- figures
def _figure(size: tuple[float, float], **margins: float):
    """A new figure on the Agg canvas, size in inches, with fixed margins (fractions of
    the figure; an automatic layout engine would cost more than the drawing)."""
    from matplotlib.figure import Figure  # deferred: matplotlib is slow to import

    fig = Figure(figsize=size, dpi=_DPI)
    fig.subplots_adjust(**{"left": 0.08, "right": 0.98, "bottom": 0.08, "top": 0.93, **margins})
    return fig


def _save(fig: Any, path: Path) -> None:
    with _atomic(path) as fh:
        fig.savefig(fh, format="png")


def _estimate_groups(names: Sequence[str]) -> dict[str, list[int]]:
    """Indices of the estimates by group: the part of each name before the first '_'
    (theta1, theta2, theta3, theta4), in order of first appearance."""
    groups: dict[str, list[int]] = {}
    for i, name in enumerate(names):
        groups.setdefault(name.split("_", 1)[0], []).append(i)
    return groups


def _relative_estimates(result: Any) -> np.ndarray:
    """Each estimate divided by its nominal value; where the nominal value is zero (or not
    finite), by the magnitude of its final value; where that is zero too, by 1."""
    est = np.asarray(result.estimates, dtype=float)[:, 1:]
    scale = np.asarray(result.estimate_nominal, dtype=float).copy()
    final = est[-1] if est.shape[0] else np.ones(est.shape[1])
    bad = ~np.isfinite(scale) | (scale == 0.0)
    scale[bad] = np.abs(final[bad])
    scale[~np.isfinite(scale) | (scale == 0.0)] = 1.0
    return est / scale


def write_plots(result: Any, outdir: Path) -> None:
    """Draw the four figures of :data:`PLOT_FILES` into ``outdir``.

    Figures 13.3-13.5 of the chapter, plus errors.png. Figure 13.5's caption swaps two
    names; here tau_p is the roll moment and tau_q the pitch moment, as in (13.8).
    In errors.png each estimate is drawn divided by its nominal value (an estimate whose
    nominal value is zero: by its final value), with a dotted line at 1 and dashed lines at
    1 -+ bound_spread, the range in which the true values are assumed to lie (section
    13.7). The projection (13.52) bounds |estimate| by (1 + bound_spread) |nominal| plus
    the projection width, so an estimate may settle outside the dashed lines.
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    c = dict(zip(result.columns, result.trajectory.T, strict=True))
    t = c["t"]

    # Figure 13.3: 3-D, reference dotted; z is down, so the z axis is inverted.
    fig = _figure((6.4, 5.6), left=0.0, right=0.95, bottom=0.03, top=0.95)
    ax = fig.add_subplot(projection="3d")
    ax.plot(c["x"], c["y"], c["z"], "-", lw=1.2, label="vehicle (x, y, z)")
    ax.plot(c["x_d"], c["y_d"], c["z_d"], ":", lw=1.2, color="k", label="path (x_d, y_d, z_d)")
    ax.invert_zaxis()
    ax.set_xlabel("x, north [m]")
    ax.set_ylabel("y, east [m]")
    ax.set_zlabel("z, down [m]")
    ax.set_title("Path following in 3-D (figure 13.3)")
    ax.legend(loc="upper left")
    _save(fig, outdir / "path_3d.png")

    # Figure 13.4: a) horizontal plane, b) d_e(t).
    fig = _figure((10.0, 4.2), bottom=0.12, top=0.9, wspace=0.25)
    a, b = fig.subplots(1, 2)
    a.plot(c["x"], c["y"], "-", lw=1.2, label="vehicle")
    a.plot(c["x_d"], c["y_d"], ":", lw=1.2, color="k", label="path")
    a.set_xlabel("x, north [m]")
    a.set_ylabel("y, east [m]")
    a.set_aspect("equal", adjustable="datalim")
    a.set_title("a) horizontal plane")
    a.legend()
    b.plot(t, c["d_e"], lw=1.0)
    b.set_xlabel("t [s]")
    b.set_ylabel("d_e [m]")
    b.set_title("b) path-following error d_e")
    for axis in (a, b):
        axis.grid(True, alpha=0.3)
    _save(fig, outdir / "horizontal_and_error.png")

    # Figure 13.5: control inputs, in the chapter's panel order, with the right names.
    fig = _figure((10.0, 6.4), left=0.1, hspace=0.45, wspace=0.3)
    ax = fig.subplots(2, 2)
    panels = (
        ("tau_u", "a) surge force", "N"),
        ("tau_r", "b) yaw moment", "N m"),
        ("tau_q", "c) pitch moment", "N m"),
        ("tau_p", "d) roll moment", "N m"),
    )
    for axis, (name, title, unit) in zip(ax.flat, panels):
        axis.plot(t, c[name], lw=1.0)
        axis.set_title(f"{title} {name} [{unit}]")
        axis.set_xlabel("t [s]")
        axis.set_ylabel(f"{name} [{unit}]")
        axis.grid(True, alpha=0.3)
    _save(fig, outdir / "controls.png")

    # Errors and the convergence of the adaptive estimates.
    fig = _figure((10.0, 9.0), top=0.95, bottom=0.06, hspace=0.45, wspace=0.25)
    ax = fig.subplots(3, 2)
    axes = list(ax.flat)
    axes[0].plot(t, c["gamma1"], lw=1.0, label="gamma1")
    axes[0].plot(t, c["gamma2"], lw=1.0, label="gamma2")
    axes[0].plot(t, c["phi"], lw=1.0, label="phi")
    axes[0].set_ylabel("angle [rad]")
    axes[0].set_title("orientation errors gamma1, gamma2 (13.32) and roll phi")
    axes[0].legend()
    axes[1].plot(t, c["u"] - c["u_d"], lw=1.0)
    axes[1].set_ylabel("u - u_d [m/s]")
    axes[1].set_title("surge error u~ = u - u_d (13.41)")
    t_est = np.asarray(result.estimates)[:, 0]
    rel = _relative_estimates(result)
    spread = result.mission.gains.bound_spread  # true values within +-spread of nominal
    groups = list(_estimate_groups(result.estimate_names).items())[:4]
    for axis, (group, idx) in zip(axes[2:], groups):
        axis.plot(t_est, rel[:, idx], lw=0.9)
        axis.axhline(1.0, color="k", ls=":", lw=0.8)
        for bound in (1.0 - spread, 1.0 + spread):
            axis.axhline(bound, color="0.5", ls="--", lw=0.8)
        axis.set_ylabel("estimate / nominal [-]")
        axis.set_title(f"{group} estimates ({len(idx)})")
    for axis in axes[2 + len(groups) :]:
        axis.set_axis_off()
    for axis in axes[: 2 + len(groups)]:
        axis.set_xlabel("t [s]")
        axis.grid(True, alpha=0.3)
    _save(fig, outdir / "errors.png")
