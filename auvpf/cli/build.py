"""``auvpf park``, ``auvpf waypoints`` and ``auvpf check``: missions built from options
(or read from a file), their start conditions, and saving them as mission files."""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.common import (
    InputError,
    PathType,
    RunFailed,
    _load,
    _stack,
    _with_controller,
    compile_notice,
    controller_option,
    force_option,
    output_option,
    plots_option,
    quiet_option,
    simulate_and_report,
)
from auvpf.config import (
    DEFAULT_CONTROLLER,
    DEFAULT_CORNER_RADIUS,
    ConfigError,
    Mission,
)

__all__ = [
    "vehicle_option",
    "gains_option",
    "save_option",
    "attitude_option",
    "target_option",
    "heading_option",
    "pitch_option",
    "points_option",
    "radius_option",
    "corners_option",
    "end_within_option",
    "current_option",
    "PARK_DURATION",
    "park",
    "waypoints",
    "check",
]

_START_FIELD = {1: ("initial",), 2: ("initial", "s"), 3: ("initial", "s"), 4: ("initial", "attitude"),
                5: ("initial", "attitude"), 6: ("initial", "attitude"), 7: ("initial", "attitude")}  # fmt: skip
"""The mission field that a start failure (a guard code of auvpf.run.simulate) points at."""


def _start_problems(file: Path | None, mission: Mission, prob=None, where=None) -> list[str]:
    """The message of a mission that would stop at t = 0 (:func:`auvpf.run.feasibility.start_failure`),
    as ``FILE: field: ... (line N)``, or for a mission built from options (``where``, as
    for :func:`auvpf.config.mission_from_mapping`) naming the option; none if it starts
    inside the region where the controller is defined. ``prob``: the prepared problem,
    if there is one already."""
    from auvpf import config
    from auvpf.core.guards import ARRIVED
    from auvpf.run import feasibility, problem

    if prob is None:
        from auvpf.run.currents import derive

        mission, _ = derive(mission)
        prob, _ = feasibility.prepare(problem.build_problem(mission), mission)
    failure = feasibility.start_failure(prob)
    if failure is None:
        return []
    code, what = failure
    loc = _START_FIELD.get(code, ("initial",))
    if loc == ("initial", "s") and mission.initial.s == "auto":
        loc = ("initial", "position")
    text = (
        f"the run would stop at t = 0: {what} (expected a start inside the region where the controller is "
        "defined; auvpf check shows the start conditions)"
    )
    if code == ARRIVED:
        loc = ("waypoints", "end_within")
        text = f"the run would end at t = 0: {what} (expected a start farther from it, or a smaller end_within)"
    if where is not None:
        return [f"{where(loc, text)}: {text}"]
    try:
        line = config.line_of(config.read_yaml(Path(file), "mission"), loc)
    except ConfigError:
        line = None
    at = f" (line {line})" if line else ""
    return [f"{os.path.normpath(file)}: {'.'.join(loc)}: {text}{at}"]


# --------------------------------------------------------------------------- missions built from options
def _save_mission(mapping: dict, path: Path, inputs: dict[str, Path] | None = None, force: bool = False) -> None:
    """Write the built mission to ``path`` (through a temporary file and a rename).
    Refused, exit code 2 and nothing written: a path that is one of the ``inputs`` the
    mission is built from (``{'points': FILE, 'vehicle': ..., 'gains': ...}``), even with
    ``force``; an existing file without ``force``; an existing path that is not a
    regular file (a device such as /dev/full, a FIFO); a path whose folder does not
    exist (it is not created). A file that cannot be written (a name too long, /proc, a
    full disk) is :class:`RunFailed`, exit code 1. Says on stderr where the mission was
    saved."""
    import stat

    import yaml

    from auvpf.report.files import write_file_atomic

    try:
        st = os.stat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise RunFailed(f"--save-mission {path}: cannot write it: {exc.strerror or exc}") from None
    for what, given in (inputs or {}).items():
        try:
            same = st is not None and os.path.samestat(st, os.stat(given))
        except OSError:
            same = False
        if same:
            raise InputError([f"auvpf: --save-mission {path}: is the {what} file the mission is built from "
                              "(expected another file; nothing written)"])  # fmt: skip
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise InputError(
            [f"auvpf: --save-mission {path}: is not a regular file (expected a new file or a regular file)"]
        )
    if st is not None and not force:
        raise InputError([f"auvpf: --save-mission {path}: already exists (use --force to replace it, or another "
                          "file; nothing written)"])  # fmt: skip
    parent = Path(path).parent
    if st is None and not parent.is_dir():  # (is_dir: False for a missing folder and for a file)
        what = "is not a folder" if parent.exists() else "does not exist"
        raise InputError([f"auvpf: --save-mission {path}: the folder {parent} {what} (expected a file in an "
                          "existing folder; nothing written)"])  # fmt: skip
    try:
        write_file_atomic(path, yaml.safe_dump(mapping, sort_keys=False).encode("utf-8"))
    except OSError as exc:
        raise RunFailed(f"--save-mission {path}: cannot write it: {exc.strerror or exc}") from None
    click.echo(f"auvpf: mission saved to {path} (rerun it with auvpf run {path})", err=True)


def _vec(name: str, metavar: str, help_: str):
    return click.option(name, type=(float, float, float), default=None, metavar=metavar, help=help_)


vehicle_option = click.option("--vehicle", type=PathType(dir_okay=False), default=None,
                              metavar="NAME|PATH",
                              help="Vehicle: a shipped vehicle's name (auvpf list vehicle) or a vehicle file "
                                   "[default: stand-in, configs/vehicles/stand-in.yaml of auvpf init].")  # fmt: skip


gains_option = click.option("--gains", type=PathType(dir_okay=False), default=None,
                            metavar="NAME|PATH",
                            help="Gains: a shipped gains file's name (auvpf list gains) or a gains file "
                                 "[default: stand-in, configs/gains/stand-in.yaml of auvpf init].")  # fmt: skip


save_option = click.option(
    "--save-mission",
    "save",
    type=PathType(dir_okay=False),
    default=None,
    help="Write the mission built from the options to FILE (rerun it with auvpf run); an existing FILE is "
    "replaced only with --force, and never one of the files the mission is built from.",
)


attitude_option = _vec("--attitude", "PHI THETA PSI", "Start attitude, rad [default: 0 0 0].")


target_option = _vec("--target", "X Y Z", "Parking position (x_p, y_p, z_p), m, NED.")


heading_option = click.option("--heading", type=float, default=None,
                              help="Parking heading psi_p, rad [default: the horizontal bearing from the start to "
                                   "--target, atan2(y_p - y, x_p - x)].")  # fmt: skip


pitch_option = click.option(
    "--pitch", type=float, default=None, help="Parking pitch theta_p, rad, positive nose up [default: 0]."
)


points_option = click.option("--points", type=PathType(dir_okay=False), default=None,
                             help="Waypoints: a CSV file with the header x,y,z, or a YAML list of [x, y, z], m, NED "
                                  "(or give the file as the positional argument).")  # fmt: skip


radius_option = click.option("--radius", type=click.FloatRange(min=0.0), default=None,
                             help=f"Radius of the arcs of the corner curves, m [default: {DEFAULT_CORNER_RADIUS:g}; "
                                  "0: sharp corners].")  # fmt: skip


corners_option = click.option("--corners", type=click.Choice(["through", "cut"]), default=None,
                              help="Corner curves: 'through' each waypoint, or 'cut': one arc inside it "
                                   "[default: through].")  # fmt: skip


end_within_option = click.option("--end-within", type=click.FloatRange(min=0.0, min_open=True), default=None,
                                  help="End the run, status ok, when the vehicle comes within this distance of the "
                                       "last waypoint, m [default: run for --duration and park there]. The steady "
                                       "window stays the last 40 % of --duration: give a --duration a little above "
                                       "the arrival time.")  # fmt: skip


current_option = _vec("--current", "N E D", "A constant ocean current (north, east, down), m/s, NED, that the "
                                            "controller is not told about [default: none, still water].")  # fmt: skip


PARK_DURATION = 300.0  # s, the default duration of a parking mission built from options


def _name_option(kind: str):
    from auvpf.run.missions import BUILT_NAMES

    return click.option(
        "--name", default=None, help=f"Mission name, also the output folder runs/NAME/ [default: {BUILT_NAMES[kind]}]."
    )


def _duration_option(default: str):
    return click.option("--duration", type=float, default=None, help=f"Simulated time, s [default: {default}].")


_WAYPOINTS_DURATION = "the route length at 1.5 m/s plus 120 s"


_BUILD_KEYS = ("target", "heading", "pitch", "points", "radius", "corners", "end_within", "start", "attitude",
               "current", "duration", "name", "vehicle", "gains")  # fmt: skip


_PARK_KEYS = ("target", "heading", "pitch")


_WAYPOINT_KEYS = ("points", "radius", "corners", "end_within")


# field path of a built mission -> the option that set it (the longest matching prefix wins)
_OPTION_OF = {
    ("name",): "--name",
    ("vehicle",): "--vehicle",
    ("gains",): "--gains",
    ("initial", "position"): "--start",
    ("initial", "attitude"): "--attitude",
    ("simulation", "duration"): "--duration",
    ("parking", "position"): "--target",
    ("parking", "attitude"): "--pitch",  # the pitch is the one checked (the roll is 0)
    ("parking", "attitude", 1): "--pitch",
    ("parking", "attitude", 2): "--heading",
    ("waypoints", "radius"): "--radius",
    ("waypoints", "corners"): "--corners",
    ("waypoints", "end_within"): "--end-within",
    ("current",): "--current",
}


def _option_name(key: str) -> str:
    return "--" + key.replace("_", "-")


def _xyz(v) -> str:
    return "(" + ", ".join(f"{float(c):g}" for c in v) + ")"


def _built_text(text: str) -> str | None:
    """``text`` with a mission's advice on its simulation keys in the options the user of a
    built mission has (no --step or --output-step), or None when there is none."""
    from auvpf.run.missions import DEFAULT_SIMULATION

    step, out = DEFAULT_SIMULATION["step"], DEFAULT_SIMULATION["output_step"]
    for mission_text, option_text in (
        ("raise step or shorten duration", f"a shorter --duration: a mission built from options steps at {step:g} s"),
        ("raise output_step or shorten duration",
         f"a shorter --duration: a mission built from options saves every {out:g} s"),
    ):  # fmt: skip
        if mission_text in text:
            return text.replace(mission_text, option_text)
    return None


def _labeller(command: str, points_file: Path | None = None, lines: list[int] | None = None):
    """The ``where`` of :func:`auvpf.config.mission_from_mapping` for a mission built
    from the options of ``command``: a problem names its option (``--pitch``), or the
    points file and the line of the waypoint it is about."""
    import re

    def where(loc: tuple, text: str) -> str | tuple[str, str]:
        reworded = _built_text(text)
        return label(loc, text) if reworded is None else (label(loc, text), reworded)

    def label(loc: tuple, text: str) -> str:
        if loc[:2] == ("waypoints", "points") or loc == ("waypoints",):
            if points_file is None:
                return f"auvpf {command}: waypoints"
            idx = loc[2] if len(loc) > 2 and isinstance(loc[2], int) else None
            if idx is None:
                m = re.search(r"waypoint (\d+)", text)
                idx = int(m.group(1)) if m else None
            if idx is not None and lines and 0 <= idx < len(lines):
                return f"{points_file}: line {lines[idx]}"
            return str(points_file)
        for n in range(len(loc), 0, -1):
            if loc[:n] in _OPTION_OF:
                return _OPTION_OF[loc[:n]]
        return f"auvpf {command}: " + ".".join(str(p) for p in loc)

    return where


def _defaults(vehicle: Path | None, gains: Path | None, controller: str) -> tuple[Path, Path]:
    """The vehicle and gains files: as given (a path, or a shipped file's name), or the shipped defaults (the gains of
    ``controller``, its registry entry's ``default_gains``); every missing default is
    reported at once, naming the option that supplies it."""
    from auvpf import shipped
    from auvpf.controllers import CONTROLLERS

    found, missing = {}, []
    defaults = {"vehicle": shipped.DEFAULT_VEHICLE, "gains": CONTROLLERS[controller].default_gains}
    for what, given in (("vehicle", vehicle), ("gains", gains)):
        found[what] = shipped.locate(what, given) if given is not None else shipped.data_file(defaults[what])
        if found[what] is None:
            missing.append(
                f"--{what}: the default {what} file {shipped.data_root() / defaults[what]} is "
                f"missing from this installation of auvpf (give --{what} FILE, or reinstall auvpf)"
            )
    if missing:
        raise InputError(missing)
    return found["vehicle"], found["gains"]


def _read_points(path: Path):
    """The waypoints of a points file (:func:`auvpf.run.missions.load_points`), or InputError."""
    from auvpf.run.missions import load_points

    try:
        return load_points(path)
    except ValueError as exc:
        raise InputError(str(exc).splitlines()) from None


def _build(command: str, kind: str, o: dict) -> tuple[Mission, Callable]:
    """The mission of ``kind`` ('parking' or 'waypoints') built from the options ``o``
    (keys of _BUILD_KEYS; relative files from the current folder), validated, and saved
    to ``o['save']`` if given; and the ``where`` that names an option for a field."""
    from auvpf.config import mission_from_mapping
    from auvpf.run.missions import parking_mission_mapping, waypoints_mission_mapping

    controller = o.get("controller") or DEFAULT_CONTROLLER
    vehicle, gains = _defaults(o["vehicle"], o["gains"], controller)
    problems: list[str] = []
    attitude = o["attitude"] or (0.0, 0.0, 0.0)
    name = {} if o["name"] is None else {"name": o["name"]}
    if kind == "parking":
        if o["target"] is None:
            raise click.UsageError("without a MISSION file, --target is required")
        start = o["start"] or (0.0, 0.0, 0.0)
        heading = o["heading"]
        if heading is None:
            dx, dy = o["target"][0] - start[0], o["target"][1] - start[1]
            if math.hypot(dx, dy) > 1e-9:
                heading = math.atan2(dy, dx)
            elif math.dist(o["target"], start) <= 1e-9:  # reported with the other problems
                problems.append(
                    f"--start: the start {_xyz(start)} is the parking position --target (expected a "
                    "start away from the target: the vehicle parks there from a path that leads to it)"
                )
                heading = 0.0
            else:
                problems.append("--heading: required when --target is straight above or below the start "
                                "(no horizontal bearing to default to)")  # fmt: skip
                heading = 0.0
        duration = PARK_DURATION if o["duration"] is None else o["duration"]
        mapping = parking_mission_mapping(
            start,
            attitude,
            o["target"],
            heading,
            0.0 if o["pitch"] is None else o["pitch"],
            vehicle,
            gains,
            duration,
            **name,
        )
        where = _labeller(command)
    else:
        if o["points"] is None:
            raise click.UsageError("without a MISSION file, a points file is required (POINTS or --points FILE)")
        pts = _read_points(o["points"])
        mapping = waypoints_mission_mapping(o["start"] or pts.points[0], attitude, pts.points,
                                            DEFAULT_CORNER_RADIUS if o["radius"] is None else o["radius"], vehicle,
                                            gains, o["duration"], corners=o["corners"] or "through",
                                            end_within=o["end_within"], **name)  # fmt: skip
        where = _labeller(command, o["points"], pts.lines)
    if controller != DEFAULT_CONTROLLER:
        mapping = {**mapping, "controller": controller}
    if o.get("current") is not None:
        mapping = {**mapping, "current": {"model": "constant", "velocity": [float(v) for v in o["current"]]}}
    try:
        m = mission_from_mapping(mapping, Path("options"), where=where)  # relative files: from the current folder
    except ConfigError as exc:
        raise InputError(problems + exc.messages) from None
    if problems:
        raise InputError(problems)
    if not o.get("quiet"):
        from auvpf.config import radian_warnings

        for loc, text in radian_warnings(m):
            label = where(loc, text)
            click.echo(f"auvpf: {label[0] if isinstance(label, tuple) else label}: {text}", err=True)
    if o.get("save") is not None:  # its files by absolute path: it may be saved and rerun elsewhere
        inputs = {"points": o["points"], "vehicle": vehicle, "gains": gains}
        _save_mission({**mapping, "vehicle": str(Path(vehicle).absolute()), "gains": str(Path(gains).absolute())},
                      o["save"], {k: v for k, v in inputs.items() if v is not None}, bool(o.get("force")))  # fmt: skip
    return m, where


def _given(o: dict, keys) -> list[str]:
    return [_option_name(k) for k in keys if o.get(k) is not None]


def _positional(path: Path) -> str:
    """What the positional file of waypoints/check holds, by its content: 'mission' or
    'points'; an InputError when it cannot be told."""
    from auvpf.config import read_text_file
    from auvpf.run.missions import points_file_kind

    try:
        text = read_text_file(path, "mission or waypoints")
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    kind = points_file_kind(text)
    if kind is None:
        raise InputError([
            f"{path}: cannot tell whether this is a mission or a list of waypoints (expected a mission: a YAML "
            f"mapping with 'kind'; or waypoints: a CSV file whose first line is the header x,y,z, or a YAML list "
            f"of [x, y, z]); for waypoints give it as --points {path}, which reports the problem by line"
        ])  # fmt: skip
    return "mission" if kind == "mission" else "points"


def _mission_or_build(command: str, mission: Path | None, o: dict,
                      kind: str | None) -> tuple[Mission, Callable | None]:  # fmt: skip
    """The mission of a simulating or checking command: the MISSION file (of ``kind``
    if given), or the one built from the options ``o``; for check (kind None) the kind
    built follows from the options (park's --target, or a points file). With it, the
    ``where`` of a built mission (:func:`_build`), None for a file. MISSION may name a
    shipped mission (auvpf check helix)."""
    if mission is not None:
        from auvpf import shipped

        mission = shipped.locate("mission", mission)
    if mission is not None and kind in (None, "waypoints") and _positional(mission) == "points":
        if o["points"] is not None:
            raise click.UsageError(f"give the waypoints once: {mission} or --points {o['points']}")
        o = {**o, "points": mission}
        mission = None
    if mission is not None:
        given = _given(o, _BUILD_KEYS)
        if given:
            what = f"a {kind} MISSION file" if kind else "a MISSION file"
            raise click.UsageError(f"give {what} or the options that build one, not both ({', '.join(given)})")
        m = _load(mission, bool(o.get("quiet")))
        if kind is not None and m.kind != kind:
            raise InputError([f"{mission}: kind: is {m.kind!r} (expected {kind!r} for auvpf {command})"])
        return m, None
    if kind is None:
        park, way = _given(o, _PARK_KEYS), _given(o, _WAYPOINT_KEYS)
        if park and way:
            raise click.UsageError(f"give the options of a parking mission ({', '.join(park)}) or of a waypoints "
                                   f"mission ({', '.join(way)}), not both")  # fmt: skip
        if not park and not way:
            raise click.UsageError("give a MISSION file, a points file, or the options that build a mission "
                                   "(--target ... as for auvpf park, or --points as for auvpf waypoints)")  # fmt: skip
        kind = "parking" if park else "waypoints"
    return _build(command, kind, o)


_RUN_OPTIONS = (vehicle_option, gains_option, save_option, output_option, plots_option, quiet_option, force_option,
                controller_option)  # fmt: skip


def _options(**kw) -> dict:
    return {k: kw.get(k) for k in (*_BUILD_KEYS, "save", "controller", "quiet", "force")}


@main.command()
@click.argument("mission", required=False, type=PathType())
@_stack(
    target_option,
    heading_option,
    pitch_option,
    _vec("--start", "X Y Z", "Start position, m, NED [default: 0 0 0]."),
    attitude_option,
    current_option,
    _duration_option(f"{PARK_DURATION:g}"),
    _name_option("parking"),
    *_RUN_OPTIONS,
)
def park(mission: Path | None, target, heading, pitch, start, attitude, current, duration, name, vehicle, gains, save,
         outdir, plots, quiet, force, controller) -> None:  # fmt: skip
    """Park the vehicle (section 13.6.1): run the parking MISSION file, or build one from
    --target (and the other options)."""
    o = _options(
        target=target,
        heading=heading,
        pitch=pitch,
        start=start,
        attitude=attitude,
        current=current,
        duration=duration,
        name=name,
        vehicle=vehicle,
        gains=gains,
        save=save,
        controller=controller,
        quiet=quiet,
        force=force,
    )
    m = _mission_or_build("park", mission, o, "parking")[0]
    simulate_and_report(_with_controller(m, controller, quiet), outdir, plots, quiet, force)


@main.command()
@click.argument("mission", metavar="[MISSION | POINTS]", required=False, type=PathType())
@_stack(
    points_option,
    radius_option,
    corners_option,
    end_within_option,
    _vec("--start", "X Y Z", "Start position, m, NED [default: the first waypoint]."),
    attitude_option,
    current_option,
    _duration_option(_WAYPOINTS_DURATION),
    _name_option("waypoints"),
    *_RUN_OPTIONS,
)
def waypoints(mission: Path | None, points, radius, corners, end_within, start, attitude, current, duration, name,
              vehicle, gains, save, outdir, plots, quiet, force, controller) -> None:  # fmt: skip
    """Navigate through waypoints (section 13.6.2): run the waypoints MISSION file, or
    build a mission from a POINTS file (a CSV file with the header x,y,z or a YAML list
    of [x, y, z], told apart from a mission by its content; or --points FILE) and the
    other options."""
    o = _options(points=points, radius=radius, corners=corners, end_within=end_within, start=start,
                 attitude=attitude, current=current, duration=duration, name=name, vehicle=vehicle, gains=gains,
                 save=save, controller=controller, quiet=quiet, force=force)  # fmt: skip
    m = _mission_or_build("waypoints", mission, o, "waypoints")[0]
    simulate_and_report(_with_controller(m, controller, quiet), outdir, plots, quiet, force)


@main.command()
@click.argument("mission", metavar="[MISSION | POINTS]", required=False, type=PathType())
@target_option
@heading_option
@pitch_option
@points_option
@radius_option
@corners_option
@_vec("--start", "X Y Z", "Start position, m, NED [default: 0 0 0 for parking, the first waypoint for waypoints].")
@attitude_option
@click.option(
    "--duration",
    type=float,
    default=None,
    help=f"Simulated time, s [default: {PARK_DURATION:g} for parking, {_WAYPOINTS_DURATION} for waypoints].",
)
@click.option(
    "--name",
    default=None,
    help="Mission name [default: park-from-options for parking, waypoints-from-options for waypoints].",
)
@vehicle_option
@gains_option
@save_option
@click.option("--force", is_flag=True, help="Replace an existing --save-mission file.")
def check(mission: Path | None, target, heading, pitch, points, radius, corners, start, attitude, duration, name,
          vehicle, gains, save, force) -> None:  # fmt: skip
    """Print the start conditions of a mission at t0 (13.40, 13.45, 13.77, 13.93, 13.95 and
    the start rule of section 13.5) and the premise of the projection (13.52), each with
    its value, limit, unit and margin and what a run needs of it (its role), the chosen
    s(t0), whether the run turns first, and a one-line verdict. The mission is the
    MISSION file, or one built from the options of auvpf park (--target ...) or auvpf
    waypoints (a POINTS file or --points ...). Exit code 0
    whether the conditions hold or not; 2 for invalid input, or a start that the run-time
    guard would stop at t = 0."""
    o = _options(target=target, heading=heading, pitch=pitch, points=points, radius=radius, corners=corners,
                 start=start, attitude=attitude, duration=duration, name=name, vehicle=vehicle, gains=gains,
                 save=save, force=force)  # fmt: skip
    m, where = _mission_or_build("check", mission, o, None)
    from auvpf.run import feasibility, problem
    from auvpf.run.currents import derive, format_derived

    compile_notice(None)
    try:
        m, derived = derive(m)
        prob, conditions = feasibility.prepare(problem.build_problem(m), m)
    except ConfigError as exc:
        raise InputError(exc.messages) from None
    click.echo(feasibility.format_conditions(conditions, prob, m))
    if derived:
        click.echo(format_derived(derived))
    problems = _start_problems(mission, m, prob, where)
    if problems:
        raise InputError(problems)
