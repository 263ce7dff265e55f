"""The ``auvpf`` command line: ``run``, ``validate`` and ``schema``.

The commands are thin: each parses its options, loads the mission with
:func:`auvpf.config.load_mission`, and calls the core (:func:`auvpf.simulate.run`) and
the output writer (:func:`auvpf.report.write_outputs`). Options shared by several
commands are defined once below (:func:`run_options`), for ``run`` and for the mission
kinds still to come.

Errors are click exceptions, so that click prints them and sets the exit code:

====  ===================================================================================
code  meaning
====  ===================================================================================
0     the run finished with status ``ok`` (``validate``: every file is valid)
1     the run failed (status ``failed``, outputs still written), or its outputs could not
      be written
2     bad input: a mission, vehicle or gains file (one line per problem on stderr, as
      ``FILE: field.path: what is wrong (what was expected)``), or a bad command line
====  ===================================================================================
"""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterator

import click

from auvpf.config import ConfigError, Mission, load_mission, mission_schema

__all__ = [
    "InputError",
    "RunFailed",
    "main",
    "mission_argument",
    "output_option",
    "plots_option",
    "quiet_option",
    "run_options",
    "simulate_and_report",
    "summary_line",
]


# --------------------------------------------------------------------------- errors
class InputError(click.ClickException):
    """Bad input files: every message on its own line of stderr, exit code 2."""

    exit_code = 2

    def __init__(self, messages: list[str]):
        super().__init__("\n".join(messages))
        self.messages = list(messages)

    def show(self, file=None) -> None:
        for line in self.messages:
            click.echo(line, file=file, err=file is None)


class RunFailed(click.ClickException):
    """The simulation failed or its outputs could not be written: exit code 1."""

    exit_code = 1

    def show(self, file=None) -> None:
        click.echo(f"auvpf: {self.message}", file=file, err=file is None)


def _load(path: Path) -> Mission:
    try:
        return load_mission(path)
    except ConfigError as exc:
        raise InputError(exc.messages) from None


# --------------------------------------------------------------------------- shared options
mission_argument = click.argument("mission", type=click.Path(path_type=Path))
output_option = click.option(
    "-o",
    "--output",
    "outdir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Output folder [default: runs/<mission name>/ under the current directory].",
)
plots_option = click.option(
    "--plots/--no-plots", default=True, show_default=True, help="Draw the PNG figures."
)
quiet_option = click.option(
    "-q", "--quiet", is_flag=True, help="No progress bar and no summary line on stdout."
)


def run_options(command: Callable) -> Callable:
    """MISSION [-o DIR] [--no-plots] [--quiet]: the options of every simulating command."""
    for option in reversed((mission_argument, output_option, plots_option, quiet_option)):
        command = option(command)
    return command


# --------------------------------------------------------------------------- running
@contextmanager
def _progress(total_steps: int, enabled: bool) -> Iterator[Callable[[int, int], None] | None]:
    """A ``progress(steps_done, total)`` callback drawing a bar on stderr, or None."""
    if not enabled:
        yield None
        return
    with click.progressbar(length=max(total_steps, 1), label="simulating", file=sys.stderr) as bar:
        shown = 0

        def progress(steps_done: int, total: int) -> None:
            nonlocal shown
            if total > 0 and total != bar.length:
                bar.length = total
            bar.update(steps_done - shown)
            shown = steps_done

        yield progress


def _interactive() -> bool:
    """Whether stderr is a terminal (the progress bar is drawn only there)."""
    return sys.stderr.isatty()


def _fmt(value: float | None, unit: str) -> str:
    return "n/a" if value is None else f"{value:.4g} {unit}"


def summary_line(summary: dict, outdir: Path) -> str:
    """One line for stdout from the summary dict of :func:`auvpf.report.summarise`."""
    st = summary["steady"]
    return (
        f"{summary['mission']}: {summary['status']}, t_end {_fmt(summary['t_end'], 's')}, "
        f"{summary['steps']} steps in {_fmt(summary['wall_time_s'], 's')}; "
        f"steady (t >= {st['from_t']:g} s): d_e max {_fmt(st['d_e_max'], 'm')}, "
        f"mean {_fmt(st['d_e_mean'], 'm')}, |gamma1| max {_fmt(st['gamma1_abs_max'], 'rad')}, "
        f"|gamma2| max {_fmt(st['gamma2_abs_max'], 'rad')}; "
        f"max |tau_u| {_fmt(summary['max_abs_tau']['tau_u'], 'N')} -> {outdir}"
    )


def simulate_and_report(mission: Mission, outdir: Path | None, plots: bool, quiet: bool) -> None:
    """Simulate ``mission``, write its outputs into ``outdir`` (default runs/<name>/) and
    print the summary line; raise :class:`RunFailed` if the run failed."""
    from auvpf import report, simulate  # deferred: numba and matplotlib are slow to import

    outdir = outdir if outdir is not None else Path("runs") / mission.name
    bar = not quiet and _interactive()
    try:
        with _progress(mission.simulation.n_steps, bar) as progress:
            result = simulate.run(mission, progress=progress)
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    try:
        summary = report.write_outputs(result, outdir, plots=plots)
    except OSError as exc:
        raise RunFailed(f"{outdir}: cannot write the outputs: {exc.strerror or exc}") from None
    if not quiet:
        click.echo(summary_line(summary, outdir))
    if result.status != "ok":
        raise RunFailed(f"{mission.name}: run failed: {result.reason}")


# --------------------------------------------------------------------------- commands
@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="auvpf", prog_name="auvpf")
def main() -> None:
    """Path following of an underactuated AUV by adaptive backstepping (6-DOF simulation)."""


@main.command()
@run_options
def run(mission: Path, outdir: Path | None, plots: bool, quiet: bool) -> None:
    """Simulate the path-following MISSION file and write its outputs."""
    simulate_and_report(_load(mission), outdir, plots, quiet)


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.pass_context
def validate(ctx: click.Context, files: tuple[Path, ...]) -> None:
    """Check mission FILES: print 'FILE: OK', or every problem on stderr (exit code 2)."""
    ok = True
    for file in files:
        try:
            load_mission(file)
        except ConfigError as exc:
            ok = False
            for line in exc.messages:
                click.echo(line, err=True)
        else:
            click.echo(f"{file}: OK")
    if not ok:
        ctx.exit(2)


@main.command()
@click.argument("what", type=click.Choice(["mission"]))
def schema(what: str) -> None:
    """Print the JSON Schema of a WHAT file (mission: units and frames of every key)."""
    click.echo(json.dumps(mission_schema(), indent=2))
