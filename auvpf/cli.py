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
1     the run failed (status ``failed``, outputs still written), or an output could not
      be written (an output folder or file that cannot be made, a rename that fails,
      standard output on a full disk)
2     bad input: a mission, vehicle, gains, suite or waypoints file (one line per problem
      on stderr, as ``FILE: field.path: what is wrong (what was expected)``), a bad
      command line, an output folder that already holds a run (without ``--force``) or
      that another run holds; ``validate``, ``check``: a mission that would stop at t = 0
130   interrupted by Ctrl-C (SIGINT) or ``kill`` (SIGTERM), wherever it lands: during a
      run, what was computed is written with status ``interrupted``
====  ===================================================================================

Output folders: a simulating command refuses, before simulating, to write into a folder
that already holds a run (any file of :data:`auvpf.report.OUTPUT_FILES`) unless
``--force`` is given, which replaces that run's files; it holds the folder's lock
(:func:`auvpf.folders.claim`) from that check to the last rename, so a second run into
the folder is refused meanwhile. The program's entry point, with the signal handling
while it starts, is :func:`auvpf.__main__.main`.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import sys
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Callable, Iterator

import click

from auvpf.config import (
    DEFAULT_CORNER_RADIUS,
    ConfigError,
    Mission,
    load_file,
    load_mission,
    mission_schema,
    printable,
)

__all__ = [
    "InputError",
    "Interrupted",
    "RunFailed",
    "check_output_folder",
    "force_option",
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
        self.messages = [printable(str(m)) for m in messages]  # one line each, control characters escaped
        super().__init__("\n".join(self.messages))

    def show(self, file=None) -> None:
        for line in self.messages:
            click.echo(line, file=file, err=file is None)


class RunFailed(click.ClickException):
    """The simulation failed or its outputs could not be written: exit code 1."""

    exit_code = 1

    def show(self, file=None) -> None:
        click.echo(f"auvpf: {printable(self.message)}", file=file, err=file is None)


class Interrupted(RunFailed):
    """Ctrl-C (SIGINT) or SIGTERM stopped the command: exit code 130 (128 + SIGINT)."""

    exit_code = 130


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
force_option = click.option(
    "--force",
    is_flag=True,
    help="Replace the run already in the output folder (without it, such a folder is refused).",
)


def run_options(command: Callable) -> Callable:
    """MISSION [-o DIR] [--no-plots] [--quiet] [--force]: the options of every simulating
    command (its function takes mission, outdir, plots, quiet, force)."""
    for option in reversed((mission_argument, output_option, plots_option, quiet_option, force_option)):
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


def _fmt(value: float | None, unit: str, digits: int = 4) -> str:
    return "n/a" if value is None else f"{value:#.{digits}g} {unit}"


def _plain(value: float | None, unit: str) -> str:
    return "n/a" if value is None else f"{value:.4g} {unit}"


def _pair(a: float | None, b: float | None, unit: str) -> tuple[str, str]:
    """Two values with enough significant digits (4 to 10) that they read differently
    when they differ, e.g. '0.2000' against '0.2001' rather than '0.2' and '0.2'."""
    if a is None or b is None or a == b:
        return _fmt(a, unit), _fmt(b, unit)
    digits = 4
    while digits < 10 and f"{a:#.{digits}g}" == f"{b:#.{digits}g}":
        digits += 1
    return _fmt(a, unit, digits), _fmt(b, unit, digits)


def _kind_part(summary: dict) -> str:
    """The outcome of a parking or waypoints mission for the summary line ('' otherwise)."""
    if "parking" in summary:
        pk = summary["parking"]
        return (f"; final position error {_fmt(pk['final_position_error'], 'm')}, "
                f"heading error {_fmt(pk['final_heading_error'], 'rad')}")  # fmt: skip
    if "waypoints" in summary:
        wp = summary["waypoints"]
        known = [(w["closest_approach"], w["index"]) for w in wp["waypoints"] if w["closest_approach"] is not None]
        missed = len(wp["waypoints"]) - len(known)
        worst = f"worst closest approach {_fmt(max(known)[0], 'm')} (waypoint {max(known)[1]})" if known else ""
        order = "in order" if wp["in_order"] else "NOT in order"
        return f"; waypoints {order}" + (f", {worst}" if worst else "") + (f", {missed} not reached" if missed else "")
    return ""


def summary_line(summary: dict, outdir: Path) -> str:
    """One line for stdout from the summary dict of :func:`auvpf.report.summarise`: the
    status and the converged verdict, the steady d_e and true distance to the path, the
    outcome of a parking or waypoints mission, the peak surge force."""
    st = summary["steady"]
    d_max, d_mean = _pair(st["d_e_max"], st["d_e_mean"], "m")
    p_max, p_mean = _pair(st["dist_path_max"], st["dist_path_mean"], "m")
    verdict = "converged" if summary["converged"] else "NOT converged"
    return (
        f"{summary['mission']}: {summary['status']}, t_end {_plain(summary['t_end'], 's')}, "
        f"{summary['steps']} steps in {_plain(summary['wall_time_s'], 's')}; "
        f"{verdict} (distance to the path and d_e within {_plain(summary['converged_within_m'], 'm')}); "
        f"steady (t >= {st['from_t']:g} s): distance to the path max {p_max}, mean {p_mean}; "
        f"d_e max {d_max}, mean {d_mean}; |gamma1| max {_fmt(st['gamma1_abs_max'], 'rad')}, "
        f"|gamma2| max {_fmt(st['gamma2_abs_max'], 'rad')}{_kind_part(summary)}; "
        f"max |tau_u| {_plain(summary['max_abs_tau']['tau_u'], 'N')} -> {outdir}"
    )


def check_output_folder(outdir: Path, force: bool) -> None:
    """Refuse (:class:`InputError`, exit code 2) an output folder that already holds a
    run, unless ``force``, or a path that is not a folder; :class:`RunFailed` (exit code
    1) for a path that cannot be looked at (a name too long, a folder not readable)."""
    from auvpf.report import existing_outputs

    try:
        if outdir.exists() and not outdir.is_dir():
            raise InputError([f"auvpf: output folder {outdir} is not a folder (expected a folder or a new path)"])
        held = not force and existing_outputs(outdir)
    except OSError as exc:
        raise RunFailed(f"output folder {outdir}: cannot use it: {exc.strerror or exc}") from None
    if held:
        raise InputError(
            [f"auvpf: output folder {outdir} already holds a run (use --force to replace it, or -o DIR)"]
        )


@contextmanager
def claim_output_folder(outdir: Path, force: bool) -> Iterator[None]:
    """Check ``outdir`` (:func:`check_output_folder`) and hold its lock
    (:func:`auvpf.folders.claim`, which also clears what a killed run left there) while
    the block runs, so that no other run writes into it meanwhile. A folder that another
    run holds is refused (:class:`InputError`, exit code 2, with that run's pid); one that
    cannot be made or locked is :class:`RunFailed` (exit code 1)."""
    from auvpf import folders

    check_output_folder(outdir, force=True)  # is it a folder at all
    with ExitStack() as stack:
        try:
            stack.enter_context(folders.claim(outdir))
        except folders.FolderBusy as exc:
            raise InputError([f"auvpf: {exc}"]) from None
        except OSError as exc:
            raise RunFailed(f"output folder {outdir}: cannot use it: {exc.strerror or exc}") from None
        check_output_folder(outdir, force)
        yield


def _raise_interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


@contextmanager
def _sigterm_interrupts() -> Iterator[None]:
    """While the block runs, SIGTERM raises KeyboardInterrupt, as Ctrl-C (SIGINT) does;
    the previous handler is restored after it. Outside the main thread, nothing changes."""
    try:
        previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    except (ValueError, OSError, AttributeError):  # not the main thread, or no SIGTERM
        previous = _raise_interrupt
    try:
        yield
    finally:
        if previous is not _raise_interrupt:
            signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)


def simulate_and_report(mission: Mission, outdir: Path | None, plots: bool, quiet: bool,
                        force: bool = False) -> None:  # fmt: skip
    """Simulate ``mission``, write its outputs into ``outdir`` (default runs/<name>/) and
    print the summary line.

    The output folder is checked and locked first (:func:`claim_output_folder`) and
    stays locked until the outputs are in place. Ctrl-C or SIGTERM during the run stops
    it: the core returns what was computed, with status ``interrupted``, which is
    written like any result, then :class:`Interrupted` (exit code 130). Interrupted
    before or while writing, or after, every file is whole (the writer stages them); also
    exit code 130. A failed run raises :class:`RunFailed` after writing."""
    outdir = outdir if outdir is not None else Path("runs") / mission.name
    stage = "before the simulation had a result: nothing written"
    with _sigterm_interrupts():
        try:
            with claim_output_folder(outdir, force):
                from auvpf import report, simulate  # deferred: numba and matplotlib are slow to import

                bar = not quiet and _interactive()
                try:
                    with _progress(mission.simulation.progress_total, bar) as progress:
                        result = simulate.run(mission, progress=progress)
                except ConfigError as exc:
                    raise InputError(exc.messages) from None
                stage = f"while writing the outputs: no file in {outdir} is half-written"
                try:
                    summary = report.write_outputs(result, outdir, plots=plots)
                except OSError as exc:
                    where = f" ({exc.filename})" if exc.filename else ""
                    raise RunFailed(f"{outdir}: cannot write the outputs{where}: {exc.strerror or exc}") from None
            stage = f"after writing the outputs: they are complete in {outdir}"
            if not quiet:
                click.echo(summary_line(summary, outdir))
        except KeyboardInterrupt:
            raise Interrupted(f"{mission.name}: interrupted {stage}") from None
    if result.status == "interrupted":
        raise Interrupted(f"{mission.name}: {result.reason}; the outputs so far are in {outdir}")
    if result.status != "ok":
        raise RunFailed(f"{mission.name}: run failed: {result.reason}")


# --------------------------------------------------------------------------- commands
_STREAM_ERRORS = (errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.EFBIG, errno.EBADF)


class _Commands(click.Group):
    """The group of every auvpf command: Ctrl-C or SIGTERM anywhere in a command (while
    a file is read, say) ends it with one line and exit code 130; an OSError that no
    command handled (standard output on a full disk: no file name) with one line and
    exit code 1. A broken pipe is left to click (exit code 1, nothing shown)."""

    def make_context(self, *args, **kwargs) -> click.Context:
        try:
            return super().make_context(*args, **kwargs)
        except KeyboardInterrupt:
            raise Interrupted("interrupted") from None

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            raise Interrupted("interrupted") from None
        except OSError as exc:
            if exc.errno == errno.EPIPE:
                raise
            if exc.filename is None and exc.errno in _STREAM_ERRORS:
                _silence_stdout()
                raise RunFailed(f"cannot write to standard output: {exc.strerror}") from None
            where = f"{exc.filename}: " if exc.filename is not None else ""
            raise RunFailed(f"{where}{exc.strerror or exc}") from None


def _silence_stdout() -> None:
    """Point standard output at /dev/null, so that what it still holds is not flushed
    again (and fails again) when the program exits."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="auvpf", prog_name="auvpf")
def main() -> None:
    """Path following of an underactuated AUV by adaptive backstepping (6-DOF simulation)."""


@main.command()
@run_options
def run(mission: Path, outdir: Path | None, plots: bool, quiet: bool, force: bool) -> None:
    """Simulate the MISSION file (path following, parking or waypoints) and write its outputs."""
    simulate_and_report(_load(mission), outdir, plots, quiet, force)


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.pass_context
def validate(ctx: click.Context, files: tuple[Path, ...]) -> None:
    """Check mission, vehicle and gains FILES without running them: print
    'FILE: OK (kind)', or every problem of every file on stderr (exit code 2).

    A file with a 'kind' key is a mission; otherwise one with 'm11' is a vehicle and one
    with 'k1' is gains."""
    ok = True
    for file in files:
        try:
            kind, model = load_file(file)
            if kind == "mission":
                problems = _start_problems(file, model)
                if problems:
                    raise ConfigError(problems)
        except ConfigError as exc:
            ok = False
            for line in exc.messages:
                click.echo(line, err=True)
        else:
            click.echo(f"{os.path.normpath(file)}: OK ({kind})")
    if not ok:
        ctx.exit(2)


@main.command()
@click.argument("what", type=click.Choice(["mission", "suite"]))
def schema(what: str) -> None:
    """Print the JSON Schema of a WHAT file (mission: units and frames of every key;
    suite: the scenarios of auvpf batch)."""
    if what == "suite":
        from auvpf.batch import suite_schema

        click.echo(json.dumps(suite_schema(), indent=2))
    else:
        click.echo(json.dumps(mission_schema(), indent=2))


@main.command()
@click.argument("suite", type=click.Path(path_type=Path))
@click.option("-o", "--output", "outdir", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Output folder [default: runs/batch/<suite name>/ under the current directory].")
@click.option("--junit", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="JUnit XML report [default: DIR/junit.xml].")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Local worker processes [default: the CPUs available].")
@click.option("--scheduler", metavar="ADDRESS", default=None,
              help="Run on the Dask distributed scheduler at ADDRESS (tcp://host:port) instead of local "
                   "processes; needs pip install 'auvpf[distributed]'.")
@click.option("--connect-timeout", type=click.FloatRange(min=0.0, min_open=True), default=None, metavar="S",
              help="With --scheduler: seconds the scheduler has to answer [default: 5].")
@click.option("--worker-timeout", type=click.FloatRange(min=0.0, min_open=True), default=None, metavar="S",
              help="With --scheduler: seconds to wait for its first worker [default: 30].")
@click.option("--resume", is_flag=True, help="Keep the finished runs in DIR; run only the missing ones.")
@plots_option
@quiet_option
@force_option
@click.pass_context
def batch(ctx: click.Context, suite: Path, outdir: Path | None, junit: Path | None, workers: int | None,
          scheduler: str | None, connect_timeout: float | None, worker_timeout: float | None, resume: bool,
          plots: bool, quiet: bool, force: bool) -> None:
    """Run every scenario of the SUITE file and check its expectations (auvpf.batch):
    exit code 0 when all hold, 1 when one fails, 2 for invalid input."""
    from auvpf import batch as batch_  # deferred: numba is slow to import

    if workers is not None and scheduler is not None:
        raise click.UsageError("give --workers or --scheduler, not both")
    if scheduler is None and (connect_timeout is not None or worker_timeout is not None):
        raise click.UsageError("--connect-timeout and --worker-timeout need --scheduler")
    with _sigterm_interrupts():
        try:
            with _progress(1, not quiet and _interactive()) as progress:
                outcome = batch_.run_suite(suite, outdir, junit=junit, workers=workers, scheduler=scheduler,
                                           connect_timeout=connect_timeout, worker_timeout=worker_timeout,
                                           resume=resume, force=force, plots=plots, progress=progress)
        except ConfigError as exc:
            raise InputError(exc.messages) from None
        except batch_.BatchError as exc:
            raise RunFailed(str(exc)) from None
        except KeyboardInterrupt:
            raise Interrupted(f"{suite}: batch interrupted; finished runs are kept (complete with --resume)") from None
    if not quiet:
        for line in outcome.lines():
            click.echo(line)
    if not outcome.passed:
        ctx.exit(1)  # fmt: skip


# --------------------------------------------------------------------------- check, park, waypoints
@main.command()
@click.argument("mission", type=click.Path(path_type=Path))
@click.pass_context
def check(ctx: click.Context, mission: Path) -> None:
    """Print the start conditions of MISSION at t0 (13.40, 13.45, 13.77, 13.93, 13.95 and
    the start rule of section 13.5), each with its value and its margin, the chosen s(t0)
    and whether the run turns first. Exit code 0 either way; 2 for invalid input."""
    from auvpf import feasibility, simulate  # deferred: numba is slow to import

    m = _load(mission)
    try:
        prob, conditions = feasibility.prepare(simulate.build_problem(m), m)
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    click.echo(feasibility.format_conditions(conditions, prob, m))
    problems = _start_problems(mission, m, prob)
    if problems:
        raise InputError(problems)


_START_FIELD = {1: ("initial",), 2: ("initial", "s"), 3: ("initial", "s"), 4: ("initial", "attitude"),
                5: ("initial", "attitude"), 6: ("initial", "attitude"), 7: ("initial", "attitude")}  # fmt: skip
"""The mission field that a start failure (a guard code of auvpf.simulate) points at."""


def _start_problems(file: Path, mission: Mission, prob=None) -> list[str]:
    """The message of a mission that would stop at t = 0 (:func:`auvpf.feasibility.start_failure`),
    as ``FILE: field: ... (line N)``; none if it starts inside the region where the
    controller is defined. ``prob``: the prepared problem, if there is one already."""
    from auvpf import config, feasibility, simulate  # deferred: numba is slow to import

    if prob is None:
        prob, _ = feasibility.prepare(simulate.build_problem(mission), mission)
    failure = feasibility.start_failure(prob)
    if failure is None:
        return []
    code, what = failure
    loc = _START_FIELD.get(code, ("initial",))
    if loc == ("initial", "s") and mission.initial.s == "auto":
        loc = ("initial", "position")
    try:
        line = config.line_of(config.read_yaml(Path(file), "mission"), loc)
    except ConfigError:
        line = None
    where = f" (line {line})" if line else ""
    return [f"{os.path.normpath(file)}: {'.'.join(loc)}: the run would stop at t = 0: {what} (expected a start "
            f"inside the region where the controller is defined; auvpf check shows the start conditions){where}"]


def _save_mission(mapping: dict, path: Path) -> None:
    """Write the built mission to ``path`` (through a temporary file and a rename).
    An existing path that is not a regular file (a device such as /dev/full, a FIFO) is
    refused, exit code 2; a file that cannot be written (a name too long, /proc, a full
    disk) is :class:`RunFailed`, exit code 1."""
    import stat

    import yaml

    from auvpf.report import write_file_atomic

    try:
        st = os.stat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise RunFailed(f"--save-mission {path}: cannot write it: {exc.strerror or exc}") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise InputError(
            [f"auvpf: --save-mission {path}: is not a regular file (expected a new file or a regular file)"]
        )
    try:
        write_file_atomic(path, yaml.safe_dump(mapping, sort_keys=False).encode("utf-8"))
    except OSError as exc:
        raise RunFailed(f"--save-mission {path}: cannot write it: {exc.strerror or exc}") from None


def _built(mapping: dict, save: Path | None, where: Path) -> Mission:
    """Validate a mission built from options (relative paths from the current folder)."""
    from auvpf.config import mission_from_mapping

    try:
        m = mission_from_mapping(mapping, where)
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    if save is not None:
        _save_mission(mapping, save)
    return m


def _vec(name: str, metavar: str, help_: str):
    return click.option(name, type=(float, float, float), default=None, metavar=metavar, help=help_)


vehicle_option = click.option("--vehicle", type=click.Path(dir_okay=False, path_type=Path), default=None,
                              help="Vehicle file [default: configs/vehicles/stand-in.yaml].")
gains_option = click.option("--gains", type=click.Path(dir_okay=False, path_type=Path), default=None,
                            help="Gains file [default: configs/gains/stand-in.yaml].")
save_option = click.option("--save-mission", "save", type=click.Path(dir_okay=False, path_type=Path), default=None,
                           help="Write the mission built from the options to FILE (rerun it with auvpf run).")
start_option = _vec("--start", "X Y Z", "Start position, m, NED [default: 0 0 0].")
attitude_option = _vec("--attitude", "PHI THETA PSI", "Start attitude, rad [default: 0 0 0].")


def builder_options(command: Callable) -> Callable:
    """Options shared by the commands that run a mission file or build one (park,
    waypoints): --start, --attitude, --vehicle, --gains, --save-mission and the output
    options of run."""
    for option in reversed((start_option, attitude_option, vehicle_option, gains_option, save_option,
                            output_option, plots_option, quiet_option, force_option)):  # fmt: skip
        command = option(command)
    return command


def _mission_file(mission: Path | None, given: dict, kind: str) -> Mission | None:
    """The mission file of kind ``kind``, or None when the options are to build one."""
    if mission is None:
        return None
    if any(v is not None for v in given.values()):
        names = ", ".join("--" + k.replace("_", "-") for k, v in given.items() if v is not None)
        raise click.UsageError(f"give a {kind} MISSION file or the options that build one, not both ({names})")
    m = _load(mission)
    if m.kind != kind:
        raise InputError([f"{mission}: kind: is {m.kind!r} (expected {kind!r} for auvpf {'park' if kind == 'parking' else kind})"])
    return m


@main.command()
@click.argument("mission", required=False, type=click.Path(path_type=Path))
@_vec("--target", "X Y Z", "Parking position (x_p, y_p, z_p), m, NED.")
@click.option("--heading", type=float, default=None, help="Parking heading psi_p, rad.")
@click.option("--pitch", type=float, default=None, help="Parking pitch theta_p, rad [default: 0].")
@builder_options
def park(mission: Path | None, target, heading, pitch, start, attitude, vehicle, gains, save, outdir, plots,
         quiet, force) -> None:  # fmt: skip
    """Park the vehicle (section 13.6.1): run the parking MISSION file, or build one from
    --target and --heading (and the other options; defaults from configs/)."""
    from auvpf.missions import parking_mission_mapping

    opts = {"start": start, "attitude": attitude, "target": target, "heading": heading, "pitch": pitch,
            "vehicle": vehicle, "gains": gains}  # fmt: skip
    m = _mission_file(mission, opts, "parking")
    if m is None:
        if target is None or heading is None:
            raise click.UsageError("without a MISSION file, --target and --heading are required")
        try:
            mapping = parking_mission_mapping(start or (0.0, 0.0, 0.0), attitude or (0.0, 0.0, 0.0), target,
                                              heading, pitch or 0.0, vehicle, gains)  # fmt: skip
        except FileNotFoundError as exc:
            raise InputError([str(exc)]) from None
        m = _built(mapping, save, Path.cwd() / "park-options.yaml")
    simulate_and_report(m, outdir, plots, quiet, force)


@main.command()
@click.argument("mission", required=False, type=click.Path(path_type=Path))
@click.option("--points", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Waypoints: a CSV file with the header x,y,z, or a YAML list of [x, y, z], m, NED.")
@click.option("--radius", type=click.FloatRange(min=0.0), default=None,
              help=f"Radius of the arcs of the corner curves, m [default: {DEFAULT_CORNER_RADIUS:g}; 0: sharp corners].")
@click.option("--corners", type=click.Choice(["through", "cut"]), default=None,
              help="Corner curves: 'through' each waypoint, or 'cut': one arc inside it [default: through].")
@builder_options
def waypoints(mission: Path | None, points, radius, corners, start, attitude, vehicle, gains, save, outdir, plots,
              quiet, force) -> None:  # fmt: skip
    """Navigate through waypoints (section 13.6.2): run the waypoints MISSION file, or
    build one from --points (and the other options; defaults from configs/)."""
    from auvpf.missions import load_points, waypoints_mission_mapping

    opts = {"points": points, "radius": radius, "corners": corners, "start": start, "attitude": attitude,
            "vehicle": vehicle, "gains": gains}  # fmt: skip
    m = _mission_file(mission, opts, "waypoints")
    if m is None:
        if points is None:
            raise click.UsageError("without a MISSION file, --points is required")
        try:
            pts = load_points(points)
            mapping = waypoints_mission_mapping(start or pts[0], attitude or (0.0, 0.0, 0.0), pts,
                                                DEFAULT_CORNER_RADIUS if radius is None else radius, vehicle,
                                                gains, corners=corners or "through")  # fmt: skip
        except FileNotFoundError as exc:
            raise InputError([f"{points}: file not found (expected a waypoints file)" if not Path(points).exists()
                              else str(exc)]) from None  # fmt: skip
        except ValueError as exc:
            raise InputError([str(exc)]) from None
        m = _built(mapping, save, Path.cwd() / "waypoints-options.yaml")
    simulate_and_report(m, outdir, plots, quiet, force)
