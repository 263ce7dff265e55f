"""``auvpf drive``: the full plant in open loop under a schedule of commands
(:func:`drive`), what an engineer runs first on a new vehicle file: step responses and
turning circles.

The vehicle starts at rest at the origin with its actuators at zero, as in
PythonVehicleSimulator. The schedule's commands hold from each row's t on (zero before
the first); commands beyond the vehicle's limits are clipped, and each clipped row is said
in a note (:func:`clip_schedule`). The integration is fixed-step RK4
(:func:`auvpf.core.open_loop.drive_rk4`) of at most :data:`DRIVE_STEP` with every
breakpoint of the schedule a step boundary, so the piecewise constant commands are
integrated exactly piece by piece; rows are saved every :data:`DRIVE_OUTPUT_STEP`."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from auvpf.actuators.fins import fins_model
from auvpf.config import Schedule, TorpedoVehicle
from auvpf.core.open_loop import N_OPEN, NDRIVE, drive_rk4
from auvpf.layout import DRIVE_COLUMNS
from auvpf.plants.torpedo import build_torpedo

__all__ = ["DRIVE_STEP", "DRIVE_OUTPUT_STEP", "ACTUATORS", "DriveResult", "clip_schedule", "drive"]

DRIVE_STEP = 0.01
"""s: the largest RK4 step (a tenth of the fins' lag of 0.1 s; the positions of
PythonVehicleSimulator's step test agree with an integration at rtol 1e-10 to 1e-6 m)."""


DRIVE_OUTPUT_STEP = 0.1
"""s: the time between saved rows."""


ACTUATORS = (("rudder", "rudder_deg", "deg"), ("stern", "stern_deg", "deg"), ("propeller", "rpm", "rpm"))
"""The actuators of the full plant: name, schedule column, unit."""


@dataclass
class DriveResult:
    """The outcome of one drive: ``trajectory`` rows follow :data:`auvpf.layout.DRIVE_COLUMNS`."""

    vehicle: TorpedoVehicle
    vehicle_file: str
    schedule: Schedule
    columns: tuple[str, ...]
    trajectory: np.ndarray
    duration: float
    current: tuple[float, float, float]
    status: str  # ok or failed
    reason: str
    commands: np.ndarray  # (rows of the schedule, 3): the commands within the limits (rad, rad, rpm)
    at_limit: np.ndarray  # (rows, 3) bool: the row's command at or beyond the actuator's limit
    notes: list[str] = field(default_factory=list)
    wall_time_s: float = 0.0
    steps: int = 0
    step: float = DRIVE_STEP  # s, the largest RK4 step
    output_step: float = DRIVE_OUTPUT_STEP  # s, between saved rows


def limits(vehicle: TorpedoVehicle) -> tuple[float, float, float]:
    """The limits of (rudder, stern planes, propeller) in the schedule's units (deg, deg, rpm)."""
    f = vehicle.fins
    return float(f.rudder.limit_deg), float(f.stern.limit_deg), float(vehicle.propeller.limit_rpm)


def clip_schedule(schedule: Schedule, vehicle: TorpedoVehicle) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """The schedule's commands within the vehicle's limits, in rad, rad, rpm (rows, 3), the
    rows at or beyond a limit (rows, 3), and a note for each value clipped:
    ``FILE: line N: rudder_deg 20 is beyond the rudder's limit of 15 deg: clipped to 15``."""
    lim = limits(vehicle)
    raw = np.stack([schedule.rudder_deg, schedule.stern_deg, schedule.rpm], axis=1)
    clipped = np.clip(raw, -np.asarray(lim), np.asarray(lim))
    at = np.abs(raw) >= np.asarray(lim)
    notes = []
    for j, line in enumerate(schedule.lines):
        for i, (name, col, unit) in enumerate(ACTUATORS):
            if raw[j, i] != clipped[j, i]:
                notes.append(f"{schedule.path}: line {line}: {col} {raw[j, i]:g} is beyond the {name}'s limit of "
                             f"{lim[i]:g} {unit}: clipped to {clipped[j, i]:g}")  # fmt: skip
    cmds = clipped.copy()
    cmds[:, 0:2] = np.radians(cmds[:, 0:2])
    return cmds, at, notes


def _nodes(schedule: Schedule, duration: float, out_dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The integration nodes (the output grid and the breakpoints within the duration),
    whether each is an output row, and the index of the schedule row in force from each
    (-1: before the first row, zero commands)."""
    n_out = int(math.floor(duration / out_dt + 1e-9))
    grid = out_dt * np.arange(n_out + 1)
    if duration - grid[-1] > 1e-9 * max(1.0, duration):
        grid = np.append(grid, duration)
    breaks = [t for t in schedule.t if 0.0 < t < duration and np.min(np.abs(grid - t)) > 1e-9 * max(1.0, t)]
    nodes = np.sort(np.concatenate([grid, np.asarray(breaks, float)]))
    record = np.isin(nodes, grid).astype(np.int64)
    active = np.searchsorted(schedule.t, nodes + 1e-9 * np.maximum(1.0, nodes), side="right") - 1
    return nodes, record, active


def drive(vehicle: TorpedoVehicle, schedule: Schedule, duration: float, current=(0.0, 0.0, 0.0),
          vehicle_file: str = "", step: float = DRIVE_STEP,
          output_step: float = DRIVE_OUTPUT_STEP) -> DriveResult:  # fmt: skip
    """Drive ``vehicle`` from rest at the origin under ``schedule`` for ``duration`` s in the
    constant current ``current`` (V_N, V_E, V_D, m/s, earth frame)."""
    tp = build_torpedo(vehicle)
    fm = fins_model(tp, 1.0, 12)
    cmds, at, notes = clip_schedule(schedule, vehicle)
    if current[2] != 0.0 and vehicle.choices.current_frame == "yaw_only":
        notes.append(f"--current: V_D = {current[2]:g} m/s is ignored by the published current frame yaw_only (the "
                     "vehicle file's choices.current_frame: rotation takes it)")  # fmt: skip
    late = [line for t, line in zip(schedule.t, schedule.lines, strict=True) if t >= duration]
    if late:
        notes.append(f"{schedule.path}: line {late[0]}" + (f" and {len(late) - 1} more" if len(late) > 1 else "")
                     + f": at or after --duration {duration:g} s, not used")  # fmt: skip
    nodes, record, active = _nodes(schedule, duration, output_step)
    per_node = np.zeros((len(nodes), 3))
    per_node[active >= 0] = cmds[active[active >= 0]]
    cur = np.zeros(9)
    cur[0:3] = current
    x = np.zeros(N_OPEN)
    out = np.zeros((int(record.sum()), NDRIVE))
    start = time.perf_counter()
    rows, code = drive_rk4(tp, fm, x, nodes, per_node, float(step), record, cur, out, np.zeros((6, N_OPEN)))
    wall = time.perf_counter() - start
    traj = out[:rows]
    status, reason = "ok", ""
    if code != 0:
        t_bad = float(traj[-1, 0]) if rows else 0.0
        status, reason = "failed", f"the state stopped being finite after t = {t_bad:.6g} s"
    steps = int(sum(max(1, math.ceil((b - a) / step - 1e-9)) for a, b in zip(nodes[:-1], nodes[1:], strict=True)))
    return DriveResult(vehicle, vehicle_file, schedule, DRIVE_COLUMNS, traj, float(duration),
                       tuple(float(c) for c in current), status, reason, cmds, at, notes, wall, steps, float(step),
                       float(output_step))  # fmt: skip
