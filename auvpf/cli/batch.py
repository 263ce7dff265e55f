"""``auvpf batch``: run a suite of scenarios and check its expectations."""

from __future__ import annotations

from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.common import (
    InputError,
    Interrupted,
    RunFailed,
    _interactive,
    _other_kind,
    _progress,
    _sigterm_interrupts,
    compile_notice,
    plots_option,
    quiet_option,
)
from auvpf.config import (
    ConfigError,
)

__all__ = ["batch"]


@main.command()
@click.argument("suite", type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    "outdir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Output folder [default: runs/batch/<suite name>/ under the current directory].",
)
@click.option(
    "--junit",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="JUnit XML report [default: DIR/junit.xml].",
)
@click.option(
    "--workers", type=click.IntRange(min=1), default=None, help="Local worker processes [default: the CPUs available]."
)
@click.option(
    "--scheduler",
    metavar="ADDRESS",
    default=None,
    help="Run on the Dask distributed scheduler at ADDRESS (tcp://host:port) instead of local "
    "processes; needs pip install 'auvpf[distributed]'.",
)
@click.option(
    "--connect-timeout",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    metavar="S",
    help="With --scheduler: seconds the scheduler has to answer [default: 5].",
)
@click.option(
    "--worker-timeout",
    type=click.FloatRange(min=0.0, min_open=True),
    default=None,
    metavar="S",
    help="With --scheduler: seconds to wait for its first worker [default: 30].",
)
@click.option("--resume", is_flag=True, help="Keep the finished runs in DIR; run only the missing ones.")
@plots_option
@quiet_option
@click.option(
    "--force",
    is_flag=True,
    help="Start again in an output folder that holds a batch (its runs are "
    "replaced; without it, such a folder is refused, unless --resume).",
)
@click.pass_context
def batch(
    ctx: click.Context,
    suite: Path,
    outdir: Path | None,
    junit: Path | None,
    workers: int | None,
    scheduler: str | None,
    connect_timeout: float | None,
    worker_timeout: float | None,
    resume: bool,
    plots: bool,
    quiet: bool,
    force: bool,
) -> None:
    """Run every scenario of the SUITE file and check its expectations (auvpf.batch):
    exit code 0 when all hold, 1 when one fails, 2 for invalid input."""
    from auvpf import batch as batch_

    if workers is not None and scheduler is not None:
        raise click.UsageError("give --workers or --scheduler, not both")
    if scheduler is None and (connect_timeout is not None or worker_timeout is not None):
        raise click.UsageError("--connect-timeout and --worker-timeout need --scheduler")
    if not quiet:
        compile_notice("rk4", "bs3")
    with _sigterm_interrupts():
        try:
            with _progress(1, not quiet and _interactive()) as progress:
                outcome = batch_.run_suite(
                    suite,
                    outdir,
                    junit=junit,
                    workers=workers,
                    scheduler=scheduler,
                    connect_timeout=connect_timeout,
                    worker_timeout=worker_timeout,
                    resume=resume,
                    force=force,
                    plots=plots,
                    progress=progress,
                )
        except ConfigError as exc:
            raise InputError(_other_kind(suite, "suite") or exc.messages) from None
        except batch_.BatchError as exc:
            raise RunFailed(str(exc)) from None
        except KeyboardInterrupt:
            raise Interrupted(f"{suite}: batch interrupted; finished runs are kept (complete with --resume)") from None
    if not quiet:
        for line in outcome.lines():
            click.echo(line)
    if not outcome.passed:
        ctx.exit(1)  # fmt: skip
