"""Commands on a vehicle file of the full plant: ``auvpf drive`` (open loop under a
schedule of commands, :mod:`auvpf.run.drive`) and ``auvpf nominal`` (the controller's
diagonal model derived from it at a speed, :mod:`auvpf.config.nominal`)."""

from __future__ import annotations

import os
from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.common import (
    InputError,
    Interrupted,
    RunFailed,
    _sigterm_interrupts,
    claim_output_folder,
    force_option,
    plots_option,
    quiet_option,
)
from auvpf.config import ConfigError, TorpedoVehicle, load_schedule, load_vehicle

__all__ = ["drive", "nominal", "vehicle_file"]


def vehicle_file(name: str) -> Path:
    """VEHICLE as a path: the file itself when it exists, else the shipped vehicle of that
    name (``remus100-fossen``: configs/vehicles/remus100-fossen.yaml); InputError (one
    line) when neither exists."""
    from auvpf import shipped

    path = Path(name)
    if path.exists():
        return path
    found = shipped.data_file(f"configs/vehicles/{name}.yaml") if "/" not in name else None
    if found is not None:
        return found
    names = sorted(Path(f).stem for f in shipped.shipped_files() if f.startswith("configs/vehicles/"))
    raise InputError([f"{name}: no such file, nor a shipped vehicle of that name (expected a path, or one of: "
                      f"{', '.join(names)})"])  # fmt: skip


def _torpedo(name: str, command: str) -> tuple[TorpedoVehicle, Path]:
    path = vehicle_file(name)
    try:
        vehicle = load_vehicle(path)
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    if not isinstance(vehicle, TorpedoVehicle):
        raise InputError([f"{os.path.normpath(path)}: (top level): auvpf {command} takes a full-plant vehicle file "
                          "(expected 'plant: torpedo', as configs/vehicles/remus100-fossen.yaml)"])  # fmt: skip
    return vehicle, path


@main.command()
@click.argument("vehicle")
@click.option(
    "--inputs",
    "inputs",
    required=True,
    type=click.Path(path_type=Path),
    help="SCHEDULE.csv: header t,rudder_deg,stern_deg,rpm; each row's commands hold from its t (s) on.",
)
@click.option("--duration", required=True, type=click.FloatRange(min=0.0, min_open=True), help="T, s (> 0).")
@click.option(
    "--current",
    nargs=3,
    type=float,
    default=(0.0, 0.0, 0.0),
    metavar="VN VE VD",
    help="A constant ocean current, m/s, north, east, down [default: none].",
)
@click.option(
    "-o",
    "--output",
    "outdir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Output folder [default: runs/drive-<vehicle>/].",
)
@plots_option
@quiet_option
@force_option
def drive(vehicle: str, inputs: Path, duration: float, current: tuple[float, float, float], outdir: Path | None,
          plots: bool, quiet: bool, force: bool) -> None:  # fmt: skip
    """Drive the full-plant VEHICLE (a shipped name such as remus100-fossen, or a path) in
    open loop: from rest at the origin with its actuators at zero, the commands of the
    schedule; write trajectory.csv, summary.json and the figures (plan view, depth, speed,
    actuators). Commands beyond a limit are clipped, and said on stderr."""
    import math

    from auvpf.report.drive import write_drive_outputs
    from auvpf.run.drive import drive as run_drive

    if not all(math.isfinite(c) for c in current):
        raise InputError(["--current: expected three finite numbers VN VE VD, m/s"])
    model, path = _torpedo(vehicle, "drive")
    try:
        schedule = load_schedule(inputs)
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    outdir = outdir if outdir is not None else Path("runs") / f"drive-{path.stem}"
    with _sigterm_interrupts():
        try:
            with claim_output_folder(outdir, force):
                result = run_drive(model, schedule, duration, current, vehicle_file=os.path.normpath(path))
                for note in result.notes:
                    click.echo(f"auvpf: {note}", err=True)
                try:
                    summary = write_drive_outputs(result, outdir, plots=plots)
                except OSError as exc:
                    raise RunFailed(f"{outdir}: cannot write the outputs: {exc.strerror or exc}") from None
        except KeyboardInterrupt:
            raise Interrupted(f"drive {path.stem}: interrupted") from None
    if not quiet:
        f = summary["final"]
        sat = [f"{n} {100 * a['saturation_fraction']:.3g} %" for n, a in summary["actuators"].items()
               if a["saturation_fraction"] > 0.0]  # fmt: skip
        click.echo(f"drive {path.stem}: {summary['status']}, {duration:g} s; final x, y, z = {f['x']:.4g}, "
                   f"{f['y']:.4g}, {f['z']:.4g} m, speed {f['speed']:.4g} m/s, heading {f['psi']:.4g} rad; at a limit: "
                   f"{', '.join(sat) if sat else 'none'} -> {outdir}")  # fmt: skip
    if result.status != "ok":
        raise RunFailed(f"drive {path.stem}: {result.reason}")


@main.command()
@click.argument("vehicle")
@click.option("--speed", required=True, type=float, help="The cruise speed U0, m/s, at which to derive the damping.")
@click.option(
    "--masses",
    type=click.Choice(["diagonal", "munk_free"]),
    default="diagonal",
    show_default=True,
    help="The nominal masses: diag(M), or m22 = m33 = m11 (no Munk moments; docs/full-plant.md).",
)
def nominal(vehicle: str, speed: float, masses: str) -> None:
    """Print the chapter's diagonal vehicle file derived from the full-plant VEHICLE (a
    shipped name or a path) at the cruise speed --speed, with what the derivation leaves
    out as comments: a nominal_vehicle for the controller (docs/full-plant.md)."""
    import math

    from auvpf.config.nominal import nominal_yaml

    if not math.isfinite(speed) or speed == 0.0:
        raise InputError([f"--speed: {speed:g} (expected a finite, non-zero cruise speed in m/s)"])
    model, path = _torpedo(vehicle, "nominal")
    click.echo(nominal_yaml(model, speed, masses, source=os.path.normpath(path)), nl=False)
