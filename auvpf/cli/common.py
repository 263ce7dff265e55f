"""Options, errors and helpers that several commands share: the exceptions that set the
exit codes, the output folder's claim, the progress bar, the compile notice, and the
run-and-report step of ``run``, ``park`` and ``waypoints``."""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path

import click

from auvpf.config import (
    DEFAULT_CONTROLLER,
    ConfigError,
    Mission,
    file_kind,
    load_mission,
    printable,
    read_yaml,
)
from auvpf.controllers import CONTROLLERS

__all__ = [
    "InputError",
    "PathType",
    "RunFailed",
    "Interrupted",
    "mission_argument",
    "output_option",
    "plots_option",
    "quiet_option",
    "force_option",
    "run_options",
    "summary_line",
    "compile_notice",
    "warn_wall_time",
    "check_output_folder",
    "claim_output_folder",
    "simulate_and_report",
    "file_kind_of",
    "controller_option",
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


def _load(path: Path, quiet: bool = False) -> Mission:
    """The mission file ``path``, validated (InputError with every problem); the notes of
    the gains rule (:func:`auvpf.config.gains_rule`) on stderr unless ``quiet``."""
    notes: list[str] = []
    try:
        mission = load_mission(path, notes=notes)
    except ConfigError as exc:
        raise InputError(_other_kind(path, "mission") or exc.messages) from None
    if not quiet:
        for note in notes:
            click.echo(f"auvpf: {path}: {note}", err=True)
        warn_wall_time(path, mission)
    return mission


def warn_wall_time(path: Path, mission: Mission) -> None:
    """One stderr line when the run of the mission file ``path`` is estimated to take
    more than :data:`auvpf.config.simulation.WARN_WALL_S` (the exit code is unchanged):
    ``FILE: simulation.duration: warning: an estimated wall time of about 7 min (...) (line N)``."""
    from auvpf.config import line_of, located, read_yaml
    from auvpf.config.simulation import wall_time_warning

    text = wall_time_warning(mission.simulation)
    if text is None:
        return
    try:
        line = line_of(read_yaml(path, "mission"), ("simulation", "duration"))
    except ConfigError:
        line = None
    click.echo(located(path, "simulation.duration", text, line), err=True)


_USE = {
    "suite": "auvpf batch {}",
    "mission": "auvpf run {}",
    "points": "auvpf waypoints {}",
    "vehicle": "it with --vehicle, or in a mission's vehicle key",
    "gains": "it with --gains, or in a mission's gains key",
    "sensing preset": "its name in a mission's sensing.preset key",
}


def _other_kind(path: Path, expected: str) -> list[str] | None:
    """One line when the file that failed to load as ``expected`` ('mission' or 'suite')
    is clearly of another kind (a suite given to run, a mission to batch, a points file
    to either): which kind it is and the command that takes it; None otherwise (its own
    problems are reported). Asked only after the load failed."""
    from auvpf.config import read_text_file
    from auvpf.run.missions import points_file_kind

    try:
        kind = "points" if points_file_kind(read_text_file(path, expected)) in ("csv", "yaml") else file_kind_of(path)
    except ConfigError:
        return None
    if kind is None or kind == expected or (expected == "mission" and kind in ("vehicle", "gains")):
        return None  # (load_mission names a vehicle or gains file itself)
    return [f"{os.path.normpath(path)}: (top level): this is a {kind} file, not a {expected}: use "
            f"{_USE[kind].format(os.path.normpath(path))}"]  # fmt: skip


# --------------------------------------------------------------------------- shared options
class PathType(click.Path):
    """click's Path, converting to :class:`pathlib.Path`, that refuses an empty path in one
    line, exit code 2 (``-o ''`` was the current folder): ``-o: an empty path (expected a
    folder)``. A folder (``file_okay=False``) that is a file is left to the command,
    which says so in one line (:func:`check_output_folder`), not click's usage text."""

    def __init__(self, file_okay: bool = True, **kwargs):
        super().__init__(path_type=Path, **kwargs)
        self.folder = not file_okay

    def convert(self, value, param, ctx):
        if isinstance(value, str) and value == "":
            what = "a folder" if self.folder else "a file"
            name = param.opts[0] if isinstance(param, click.Option) else (param.metavar or param.name.upper())
            raise InputError([f"{name}: an empty path (expected {what})"])
        return super().convert(value, param, ctx)


mission_argument = click.argument("mission", type=PathType())


output_option = click.option(
    "-o",
    "--output",
    "outdir",
    type=PathType(file_okay=False),
    default=None,
    help="Output folder [default: runs/<mission name>/ under the current directory].",
)


plots_option = click.option("--plots/--no-plots", default=True, show_default=True, help="Draw the PNG figures.")


quiet_option = click.option(
    "-q",
    "--quiet",
    is_flag=True,
    help="Print only problems: no progress bar, no compile notice, no notes on stderr and no summary on stdout.",
)


force_option = click.option(
    "--force",
    is_flag=True,
    help="Replace the run already in the output folder (without it, such a folder is refused).",
)


def _stack(*options: Callable) -> Callable:
    """Apply click options in the order listed (the first is the first in --help)."""

    def apply(command: Callable) -> Callable:
        for option in reversed(options):
            command = option(command)
        return command

    return apply


run_options = _stack(mission_argument, output_option, plots_option, quiet_option, force_option)
"""MISSION [-o DIR] [--no-plots] [--quiet] [--force]: the options of every simulating
command (its function takes mission, outdir, plots, quiet, force)."""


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
        worst = f"worst closest approach {_fmt(max(known)[0], 'm')} (waypoint {max(known)[1]})" if known else ""
        order = "in order" if wp["in_order"] else "NOT in order"
        missed = wp.get("not_reached", [])
        gone = ""
        if missed:
            near = {w["index"]: w["closest_approach"] for w in wp["waypoints"]}
            within = wp["reached_within_m"]
            each = ", ".join(f"{i} ({_fmt(near[i], 'm')} > {_plain(within[i], 'm')})" if near[i] is not None
                             else f"{i} (never near)" for i in missed[:LISTED_WAYPOINTS])  # fmt: skip
            more = len(missed) - LISTED_WAYPOINTS
            each += f" and {more} more (summary.json lists them)" if more > 0 else ""
            gone = f"; not reached: waypoint{'s' if len(missed) > 1 else ''} {each}"
        end = (f"; arrived within {_plain(wp['end_within_m'], 'm')} of the last waypoint at t = "
               f"{_plain(summary['t_end'], 's')}") if wp.get("arrived") else ""  # fmt: skip
        return f"; waypoints {order}" + (f", {worst}" if worst else "") + gone + end
    return ""


LISTED_WAYPOINTS = 3
"""Most waypoints not reached that the summary line names (the rest are counted): a route
of 3000 points gave a line of 56 KB."""


def summary_line(summary: dict, outdir: Path) -> str:
    """One line for stdout from the summary dict of :func:`auvpf.report.summary.summarise`: the
    status and the converged verdict, the steady d_e and true distance to the path, the
    outcome of a parking or waypoints mission, the peak surge force (applied; with
    actuators also the commanded peak and the time at a limit); ``outdir`` with its
    control characters escaped (:func:`auvpf.config.printable`), so the line stays one."""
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
        f"max |tau_u| {_plain(summary['max_abs_tau']['tau_u'], 'N')}{_actuator_part(summary)} "
        f"-> {printable(str(outdir))}"
    )


def _actuator_part(summary: dict) -> str:
    """With actuators: that the peak above is applied, the commanded peak, and the share of
    the run each input spent at a limit (those that did)."""
    if "saturation" not in summary:
        return ""
    cmd = summary["max_abs_tau_cmd"]["tau_u"]
    sat = [f"{n} {100 * v['fraction']:.3g} %" for n, v in summary["saturation"].items() if v["fraction"] > 0.0]
    at = f"; at a limit: {', '.join(sat)} of the time" if sat else "; no input at a limit"
    return f" applied (commanded {_plain(cmd, 'N')}){at}"


def compile_notice(*methods: str | None) -> None:
    """On a cold numba cache (:func:`auvpf.run.simulate.compiled`), say on stderr, before the
    pause, that the simulation core is being compiled and about how long it takes; on a
    terminal or not."""
    from auvpf.run import simulate

    if not all(simulate.compiled(m) for m in methods):
        click.echo(f"auvpf: compiling the simulation core, about {simulate.COLD_COMPILE_S} s, once "
                   "(later runs load it from numba's cache)", err=True)  # fmt: skip


def check_output_folder(outdir: Path, force: bool) -> None:
    """Refuse (:class:`InputError`, exit code 2) an output folder that already holds a
    run, unless ``force``, or a path that is not a folder; :class:`RunFailed` (exit code
    1) for a path that cannot be looked at (a name too long, a folder not readable)."""
    from auvpf.folders import in_the_way
    from auvpf.report.files import existing_outputs

    try:
        blocked = in_the_way(outdir)
        if blocked is not None:
            raise InputError([_in_the_way(outdir, *blocked)])
        held = not force and existing_outputs(outdir)
    except OSError as exc:
        raise RunFailed(f"output folder {outdir}: cannot use it: {exc.strerror or exc}") from None
    if held:
        raise InputError([f"auvpf: output folder {outdir} already holds a run (use --force to replace it, or -o DIR)"])


def _in_the_way(outdir: Path, path: Path, what: str) -> str:
    if path == outdir:
        return f"auvpf: output folder {outdir} is not a folder (expected a folder or a new path)"
    return f"auvpf: output folder {outdir}: {path} is {what}, not a folder (expected a folder or a new path)"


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
                from auvpf.report import files
                from auvpf.run import simulate

                if not quiet:
                    compile_notice(mission.simulation.method)
                bar = not quiet and _interactive()
                try:
                    with _progress(mission.simulation.progress_total, bar) as progress:
                        result = simulate.run(mission, progress=progress)
                except ConfigError as exc:
                    raise InputError(exc.messages) from None
                stage = f"while writing the outputs: no file in {outdir} is half-written"
                try:
                    summary = files.write_outputs(result, outdir, plots=plots)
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


def file_kind_of(path: Path) -> str | None:
    """:func:`auvpf.config.file_kind` of a file, or 'suite' for a mapping with
    'scenarios' (and no 'kind'); None if it cannot be read (the loader then says why)."""
    from auvpf import shipped

    try:
        data = read_yaml(shipped.locate_any(path), "mission, vehicle, gains or suite")
    except ConfigError:
        return None
    if "kind" not in data and "scenarios" in data:
        return "suite"
    return file_kind(data)


controller_option = click.option(
    "--controller", type=click.Choice(CONTROLLERS.names), default=None,
    help="The controller: " + " or ".join(f"{k.name} ({k.summary})" for k in CONTROLLERS.values())
    + f" [default: the mission's controller key; built missions: {DEFAULT_CONTROLLER}]; "
    "a mission whose gains are of the other kind runs with its gains_for entry of this one, or without "
    "one with the shipped gains of this one.",
)  # fmt: skip


def _with_controller(m: Mission, controller: str | None, quiet: bool) -> Mission:
    """The mission ``m`` run by ``controller`` (--controller; None: as it is). Gains of the
    other kind are replaced by the mission's ``gains_for`` entry of this controller, or
    without one by its shipped gains, said on stderr (:func:`auvpf.config.with_controller`)."""
    from auvpf.config import with_controller

    if controller is None:
        return m
    try:
        m, note = with_controller(m, controller)
    except ConfigError as exc:
        raise InputError([f"--{msg}" if msg.startswith("controller ") else msg for msg in exc.messages]) from None
    if note is not None and not quiet:
        click.echo(f"auvpf: --{note}", err=True)
    return m
