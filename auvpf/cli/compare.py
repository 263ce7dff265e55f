"""``auvpf compare``: one mission with each controller, side by side."""

from __future__ import annotations

from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.common import (
    InputError,
    Interrupted,
    PathType,
    RunFailed,
    _interactive,
    _load,
    _progress,
    _sigterm_interrupts,
    check_output_folder,
    compile_notice,
    force_option,
    mission_argument,
    plots_option,
    quiet_option,
)
from auvpf.config import (
    ConfigError,
    printable,
)

__all__ = ["compare"]


# --------------------------------------------------------------------------- compare
@main.command()
@mission_argument
@click.option(
    "--controllers",
    default=None,
    metavar="NAME,NAME",
    help="The controllers to compare, separated by commas [default: every controller kind].",
)
@click.option(
    "-o",
    "--output",
    "outdir",
    type=PathType(file_okay=False),
    default=None,
    help="Output folder [default: runs/compare/<mission name>/ under the current directory].",
)
@click.option(
    "--runs",
    type=click.IntRange(min=1),
    default=None,
    help="Monte Carlo runs per controller, the same draws for each (by default the plant's "
    "parameters x U(1 +- 0.15)) [default: none, the nominal run only].",
)
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Seed of the draws (with --runs) [default: 0].")
@click.option(
    "--dispersion",
    "dispersion",
    multiple=True,
    metavar="KEY=VALUE",
    help="With --runs: a key of the Monte Carlo dispersion, as a suite scenario's dispersion "
    "(parameter_spread, disturbance_amplitude_spread, disturbance_phase, position_sigma, "
    "attitude_sigma, current_speed_spread, current_direction_spread, current_seed); "
    "repeatable; a key not given keeps its default (parameter_spread 0.15, the others off).",
)
@click.option(
    "--workers", type=click.IntRange(min=1), default=None, help="Local worker processes [default: the CPUs available]."
)
@plots_option
@quiet_option
@force_option
@click.pass_context
def compare(
    ctx: click.Context,
    mission: Path,
    controllers: str | None,
    outdir: Path | None,
    runs: int | None,
    seed: int | None,
    dispersion: tuple[str, ...],
    workers: int | None,
    plots: bool,
    quiet: bool,
    force: bool,
) -> None:
    """Run the MISSION with each controller (and a Monte Carlo with --runs) and compare the
    common metrics: comparison.csv, comparison.json, figures, and a table on stdout.
    Exit code 0 when every run ended ok, 1 when one failed, 2 for invalid input."""
    from auvpf.compare import comparison

    if seed is not None and runs is None:
        raise click.UsageError("--seed needs --runs")
    if dispersion and runs is None:
        raise click.UsageError("--dispersion needs --runs")
    m = _load(mission, quiet)
    try:
        names = (
            comparison.parse_controllers(controllers) if controllers is not None else comparison.default_controllers()
        )
        drawn = comparison.parse_dispersion(dispersion, m) if dispersion else None
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    outdir = outdir if outdir is not None else Path("runs") / "compare" / m.name
    check_output_folder(outdir, force=True)  # a folder at all
    if not quiet:
        compile_notice(m.simulation.method)
    with _sigterm_interrupts():
        try:
            with _progress(1, not quiet and _interactive()) as progress:
                result = comparison.compare(m, names, outdir, runs=runs or 0, seed=seed or 0, dispersion=drawn,
                                          workers=workers, force=force, plots=plots, progress=progress)  # fmt: skip
        except ConfigError as exc:
            raise InputError(exc.messages) from None
        except OSError as exc:
            where = f" ({exc.filename})" if exc.filename else ""
            raise RunFailed(f"{outdir}: cannot write the outputs{where}: {exc.strerror or exc}") from None
        except KeyboardInterrupt:
            raise Interrupted(f"{m.name}: comparison interrupted: nothing written") from None
    if not quiet:
        for line in result.lines():
            click.echo(printable(line))  # a path with a line break stays on its line
    if result.failed:
        ctx.exit(1)
