"""``auvpf run``: simulate a mission file, with overrides of its duration, current and
vehicle, and write its outputs."""

from __future__ import annotations

from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.common import (
    InputError,
    _load,
    _stack,
    _with_controller,
    controller_option,
    run_options,
    simulate_and_report,
)
from auvpf.config import ConfigError, Mission, with_overrides

__all__ = ["run", "override_options", "apply_overrides"]

override_options = _stack(
    click.option("--duration", type=float, default=None, metavar="S",
                 help="Simulated time, s, in place of the mission's simulation.duration."),
    click.option("--current", type=(float, float, float), default=None, metavar="VN VE VD",
                 help="A constant ocean current (north, east, down), m/s, NED, in place of the mission's current; "
                      "the controller is not told about it."),
    click.option("--vehicle", default=None, metavar="NAME|PATH",
                 help="The vehicle, a shipped vehicle's name (auvpf list vehicle) or a vehicle file, in place of the "
                      "mission's vehicle and nominal_vehicle (the controller believes it); the mission's gains stay."),
)  # fmt: skip
"""--duration S, --current VN VE VD, --vehicle NAME|PATH: overrides of a mission file's
keys (:func:`auvpf.config.with_overrides`), recorded in resolved.yaml."""


def apply_overrides(m: Mission, duration: float | None, current, vehicle: str | None) -> Mission:
    """``m`` with the overrides given (:func:`auvpf.config.with_overrides`); InputError
    naming the option for a value the mission cannot take."""
    if duration is None and current is None and vehicle is None:
        return m
    try:
        return with_overrides(m, duration=duration, current=current, vehicle=vehicle)
    except ConfigError as exc:
        raise InputError(exc.messages) from None


@main.command()
@run_options
@override_options
@controller_option
def run(mission: Path, outdir: Path | None, plots: bool, quiet: bool, force: bool, duration: float | None, current,
        vehicle: str | None, controller: str | None) -> None:  # fmt: skip
    """Simulate the MISSION file (path following, parking or waypoints; a shipped
    mission's name, as auvpf list shows them, also works: auvpf run helix) and write its
    outputs. --duration, --current and --vehicle replace the mission's keys; resolved.yaml
    records the mission as run, overrides included. With --controller, the gains of that
    controller follow the gains rule on the vehicle run (docs/gains.md)."""
    m = apply_overrides(_load(mission, quiet), duration, current, vehicle)  # first: --controller asks its vehicle
    simulate_and_report(_with_controller(m, controller, quiet), outdir, plots, quiet, force)
