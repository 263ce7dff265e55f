"""The outputs of ``auvpf drive`` (:func:`write_drive_outputs`): trajectory.csv (the
columns of :data:`auvpf.layout.DRIVE_COLUMNS`), summary.json (:func:`drive_summary`) and
four figures: plan_view.png (north against east, equal scales), depth.png (z and the
pitch angle), speed.png (u, v, w and the speed |nu1|) and actuators.png (the rudder and
stern planes in degrees, the propeller in rpm, applied and commanded, with the limits).
Staged and moved into place together, summary.json last (:class:`auvpf.folders.Staging`)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from auvpf.folders import Staging
from auvpf.report.figures.common import _figure, _quiet, _save
from auvpf.report.summary import _jsonable, _num
from auvpf.run.drive import ACTUATORS, DriveResult, limits

__all__ = ["DRIVE_FILES", "drive_summary", "write_drive_outputs"]

DRIVE_FILES = ("trajectory.csv", "summary.json", "plan_view.png", "depth.png", "speed.png", "actuators.png")
"""Every file that :func:`write_drive_outputs` may write."""


def _col(r: DriveResult, name: str) -> np.ndarray:
    return r.trajectory[:, r.columns.index(name)]


def _limit_stretches(r: DriveResult) -> dict[str, dict]:
    """Per actuator, from the schedule (commands piecewise constant): the fraction of the
    duration its command is at or beyond its limit and the longest such stretch (s)."""
    t = np.append(r.schedule.t, math.inf)
    out = {}
    for i, (name, _, _) in enumerate(ACTUATORS):
        total, longest, run_start, end = 0.0, 0.0, None, 0.0
        for j in range(len(r.schedule.t)):
            a, b = min(t[j], r.duration), min(t[j + 1], r.duration)
            if b <= a:
                continue
            if r.at_limit[j, i]:
                total += b - a
                run_start = a if run_start is None else run_start
                longest = max(longest, b - run_start)
            else:
                run_start = None
            end = b
        out[name] = {"saturation_fraction": total / r.duration if r.duration > 0 else 0.0,
                     "longest_at_limit_s": longest,
                     "at_end": bool(run_start is not None and end >= r.duration)}  # fmt: skip
    return out


def drive_summary(r: DriveResult) -> dict:
    """The content of summary.json of a drive:

    * ``vehicle``, ``vehicle_file``, ``schedule``, ``status`` (ok, or failed when the state
      stopped being finite), ``reason``, ``duration_s``, ``current_ned`` (m/s),
      ``integration`` (rk4, its largest step, steps, output step), ``wall_time_s``;
    * ``final``: the state at the last row (SI units, rad), with ``speed`` |nu1| (m/s);
    * ``extremes``: the smallest and largest depth z (m), the largest speed (m/s) and
      |phi|, |theta| (rad) and |r| (rad/s) over the rows;
    * ``turn``: the final yaw rate (rad/s), the radius U/|r| of the final turn (m; null
      below 1e-4 rad/s) and the heading change over the drive (rad);
    * ``actuators``: per actuator (rudder, stern, propeller), its ``unit`` (deg or rpm) and
      ``limit``, the largest applied and commanded magnitude, and from the schedule the
      ``saturation_fraction`` of the duration its command is at or beyond its limit, the
      ``longest_at_limit_s`` and ``at_end``;
    * ``notes``: each command clipped to a limit, and what else was said on stderr."""
    tr = r.trajectory
    last = tr[-1] if len(tr) else np.zeros(len(r.columns))
    final = {n: _num(v) for n, v in zip(r.columns[:13], last[:13], strict=True)}
    speed = np.linalg.norm(tr[:, 7:10], axis=1) if len(tr) else np.zeros(1)
    final["speed"] = _num(speed[-1])
    yaw_rate = float(last[r.columns.index("r")])
    lim = limits(r.vehicle)
    stretches = _limit_stretches(r)
    acts = {}
    for i, (name, _, unit) in enumerate(ACTUATORS):
        applied, cmd = _col(r, ("rudder", "stern", "rpm")[i]), _col(r, ("rudder_cmd", "stern_cmd", "rpm_cmd")[i])
        scale = math.degrees(1.0) if unit == "deg" else 1.0
        acts[name] = {"unit": unit, "limit": lim[i], "max_abs_applied": _num(np.max(np.abs(applied)) * scale),
                      "max_abs_cmd": _num(np.max(np.abs(cmd)) * scale), **stretches[name]}  # fmt: skip
    return _jsonable({
        "vehicle": r.vehicle.name, "vehicle_file": r.vehicle_file, "schedule": r.schedule.path, "status": r.status,
        "reason": r.reason, "duration_s": r.duration, "current_ned": list(r.current),
        "integration": {"method": "rk4", "max_step_s": r.step, "steps": r.steps, "output_step_s": r.output_step},
        "wall_time_s": r.wall_time_s, "final": final,
        "extremes": {"depth_min": np.min(_col(r, "z")), "depth_max": np.max(_col(r, "z")), "speed_max": np.max(speed),
                     "phi_abs_max": np.max(np.abs(_col(r, "phi"))), "theta_abs_max": np.max(np.abs(_col(r, "theta"))),
                     "r_abs_max": np.max(np.abs(_col(r, "r")))},
        "turn": {"yaw_rate_final": yaw_rate,
                 "radius_final_m": final["speed"] / abs(yaw_rate) if abs(yaw_rate) > 1e-4 else None,
                 "heading_change_rad": float(last[6] - tr[0, 6]) if len(tr) else 0.0},
        "actuators": acts, "notes": list(r.notes),
    })  # fmt: skip


def _plan_view(r: DriveResult) -> Any:
    fig = _figure((7.0, 6.5), left=0.12, bottom=0.1)
    ax = fig.subplots()
    ax.plot(_col(r, "y"), _col(r, "x"), lw=1.2, color="C0")
    ax.plot([0.0], [0.0], "o", color="C2", label="start")
    ax.plot(_col(r, "y")[-1:], _col(r, "x")[-1:], "s", color="C3", label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_title(f"{r.vehicle.name}: plan view", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def _depth(r: DriveResult) -> Any:
    t = _col(r, "t")
    fig = _figure((8.0, 6.0), hspace=0.35)
    ax = fig.subplots(2, 1, sharex=True)
    ax[0].plot(t, _col(r, "z"), color="C0")
    ax[0].invert_yaxis()
    ax[0].set_ylabel("depth z (m, down)")
    ax[0].set_title(f"{r.vehicle.name}: depth and pitch", fontsize=9)
    ax[1].plot(t, np.degrees(_col(r, "theta")), color="C1", label="pitch theta")
    ax[1].plot(t, np.degrees(_col(r, "phi")), color="C2", label="roll phi")
    ax[1].set_ylabel("angle (deg)")
    ax[1].set_xlabel("t (s)")
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    return fig


def _speed(r: DriveResult) -> Any:
    t = _col(r, "t")
    fig = _figure((8.0, 5.0))
    ax = fig.subplots()
    for name, color in (("u", "C0"), ("v", "C1"), ("w", "C2")):
        ax.plot(t, _col(r, name), color=color, label=name)
    ax.plot(t, np.linalg.norm(r.trajectory[:, 7:10], axis=1), "k--", lw=1.0, label="|nu1|")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m/s (body axes; over ground)")
    ax.set_title(f"{r.vehicle.name}: speed", fontsize=9)
    ax.legend(fontsize=8, ncol=4)
    ax.grid(alpha=0.3)
    return fig


def _actuators(r: DriveResult) -> Any:
    t = _col(r, "t")
    lim = limits(r.vehicle)
    fig = _figure((8.0, 8.0), hspace=0.4)
    ax = fig.subplots(3, 1, sharex=True)
    for i, (name, _, unit) in enumerate(ACTUATORS):
        key = ("rudder", "stern", "rpm")[i]
        scale = math.degrees(1.0) if unit == "deg" else 1.0
        ax[i].plot(t, _col(r, key) * scale, color="C0", label="applied")
        ax[i].plot(t, _col(r, key + "_cmd") * scale, "--", color="C1", lw=1.0, label="commanded")
        for s in (-1.0, 1.0):
            ax[i].axhline(s * lim[i], color="0.5", ls=":", lw=1.0)
        ax[i].set_ylabel(f"{name} ({unit})")
        ax[i].grid(alpha=0.3)
        ax[i].legend(fontsize=8, loc="upper right")
    ax[0].set_title(f"{r.vehicle.name}: actuators (limits dotted)", fontsize=9)
    ax[2].set_xlabel("t (s)")
    fig.subplots_adjust(left=0.13)
    fig.align_ylabels(ax)
    return fig


_FIGURES = (("plan_view.png", _plan_view), ("depth.png", _depth), ("speed.png", _speed),
            ("actuators.png", _actuators))  # fmt: skip


def write_drive_outputs(r: DriveResult, outdir: Path, plots: bool = True) -> dict:
    """Write trajectory.csv, summary.json and (with ``plots``) the four figures into
    ``outdir``, all or nothing; return the summary."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    summary = drive_summary(r)
    stage = Staging(outdir)
    try:
        with stage.open("trajectory.csv") as fh:
            np.savetxt(fh, r.trajectory, fmt="%.10g", delimiter=",", header=",".join(r.columns), comments="")
        if plots and len(r.trajectory):
            with _quiet():
                for name, draw in _FIGURES:
                    _save(draw(r), stage.open, name)
        with stage.open("summary.json") as fh:
            fh.write((json.dumps(summary, indent=2, allow_nan=False) + "\n").encode("utf-8"))
    except BaseException:
        stage.discard()
        raise
    stage.commit(remove=() if plots else tuple(n for n, _ in _FIGURES), last="summary.json")
    return summary
