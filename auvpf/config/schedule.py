"""The input schedule of ``auvpf drive`` (open loop on the full plant): a CSV file with
the header ``t,rudder_deg,stern_deg,rpm`` and one row per change of the commands, each
row's commands holding from its t (s) on; the rudder and stern-plane angles in degrees,
the propeller speed in rpm. Before the first row's t the commands are zero (the vehicle
starts at rest with its actuators at zero, as in PythonVehicleSimulator).

:func:`load_schedule` reads it within the reading limits of :mod:`auvpf.config.yamlfile`
and reports the first problem in one line, ``FILE: line N: what (expected ...)``: no
header, a row that is not four finite numbers, a negative t, or rows out of time order.
Commands beyond the vehicle's limits are not an error: ``auvpf drive`` clips them and
says so (:func:`auvpf.run.drive.clip_schedule`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from auvpf.config.base import ConfigError, printable
from auvpf.config.yamlfile import _display, read_text_file

__all__ = ["SCHEDULE_HEADER", "Schedule", "load_schedule"]

SCHEDULE_HEADER = ("t", "rudder_deg", "stern_deg", "rpm")
"""The header of a schedule file, in this order."""


@dataclass(frozen=True)
class Schedule:
    """A validated schedule: per row, its start time t (s, strictly increasing, >= 0), the
    rudder and stern-plane commands (deg) and the propeller command (rpm), and the row's
    line in the file."""

    path: str
    t: np.ndarray
    rudder_deg: np.ndarray
    stern_deg: np.ndarray
    rpm: np.ndarray
    lines: tuple[int, ...]


def load_schedule(path: str | Path) -> Schedule:
    """The schedule of the CSV file ``path``; :class:`ConfigError` (one line) for the first
    problem (module docstring)."""
    shown = _display(Path(path))
    text = read_text_file(path, "schedule", "CSV")
    rows: list[tuple[int, list[str]]] = []
    for n, line in enumerate(text.splitlines(), start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            rows.append((n, [c.strip() for c in line.split(",")]))
    want = ",".join(SCHEDULE_HEADER)
    if not rows:
        raise ConfigError([f"{shown}: the schedule is empty (expected the header {want}, then one row per change)"])
    n0, head = rows[0]
    if tuple(head) != SCHEDULE_HEADER:
        got = printable(",".join(head))[:60]
        raise ConfigError([f"{shown}: line {n0}: no header: got {got!r} (expected the header {want}, then rows of "
                           "four numbers)"])  # fmt: skip
    if len(rows) == 1:
        raise ConfigError([f"{shown}: no rows after the header (expected at least one row t,rudder_deg,stern_deg,rpm)"])
    values, lines = [], []
    for n, cells in rows[1:]:
        if len(cells) != 4:
            raise ConfigError([f"{shown}: line {n}: {len(cells)} values (expected 4: {want})"])
        try:
            row = [float(c) for c in cells]
        except ValueError:
            bad = next(c for c in cells if not _is_float(c))
            raise ConfigError([f"{shown}: line {n}: {printable(bad)[:40]!r} is not a number (expected 4 numbers: "
                               f"{want})"]) from None  # fmt: skip
        if not all(math.isfinite(v) for v in row):
            raise ConfigError([f"{shown}: line {n}: a value that is not finite (expected finite numbers)"])
        if row[0] < 0.0:
            raise ConfigError([f"{shown}: line {n}: t = {row[0]:g} s is negative (expected t >= 0)"])
        if values and row[0] <= values[-1][0]:
            raise ConfigError([f"{shown}: line {n}: t = {row[0]:g} s is not after the previous row's t = "
                               f"{values[-1][0]:g} s (expected the rows in increasing time order)"])  # fmt: skip
        values.append(row)
        lines.append(n)
    a = np.asarray(values, dtype=np.float64)
    return Schedule(shown, a[:, 0].copy(), a[:, 1].copy(), a[:, 2].copy(), a[:, 3].copy(), tuple(lines))


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
