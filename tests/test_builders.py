"""Missions built from options (issue 9): auvpf park, auvpf waypoints and auvpf check
with the builder options, their defaults as --help prints them, points files given by
position, and messages that name the option or the points file and its line.

Most tests use ``auvpf check --save-mission``, which builds and validates the mission
without simulating it."""

from __future__ import annotations

import inspect
import json
import math
import os
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from auvpf import shipped
from auvpf.cli.app import main
from auvpf.config import DEFAULT_CONTROLLER, load_mission
from auvpf.controllers import CONTROLLERS
from auvpf.run.missions import BUILT_NAMES
from helpers import ROOT


def runner() -> CliRunner:
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


def built(tmp_path, *args) -> dict:
    """The mission that ``auvpf check ARGS`` builds, as saved by --save-mission."""
    save = tmp_path / f"built-{len(list(tmp_path.glob('built-*.yaml')))}.yaml"  # --save-mission never overwrites
    res = runner().invoke(main, ["check", *args, "--save-mission", str(save)])
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines()[-1].startswith("verdict: ")
    return yaml.safe_load(save.read_text())


def help_text(command: str) -> str:
    return " ".join(runner().invoke(main, [command, "--help"]).stdout.split())


# --------------------------------------------------------------------------- defaults
def test_park_heading_defaults_to_the_bearing_and_pitch_to_0(tmp_path):
    m = built(tmp_path, "--start", "0", "0", "5", "--target", "50", "20", "10")
    assert m["parking"]["attitude"] == [0.0, 0.0, pytest.approx(math.atan2(20.0, 50.0), abs=1e-15)]
    assert m["parking"]["position"] == [50.0, 20.0, 10.0] and m["initial"]["position"] == [0.0, 0.0, 5.0]
    assert m["simulation"]["duration"] == 300.0 and m["name"] == "park-from-options"
    m = built(tmp_path, "--target", "-10", "-10", "0", "--heading", "0.4", "--pitch", "0.1")
    assert m["parking"]["attitude"] == [0.0, 0.1, 0.4] and m["initial"]["position"] == [0.0, 0.0, 0.0]


def test_help_prints_the_defaults_that_are_used(tmp_path):
    park = help_text("park")
    for text in ("--heading FLOAT Parking heading psi_p, rad [default: the horizontal bearing from the start to "
                 "--target, atan2(y_p - y, x_p - x)]", "--pitch FLOAT Parking pitch theta_p, rad, positive nose up "
                 "[default: 0]", "--start X Y Z Start position, m, NED [default: 0 0 0]", "--duration FLOAT "
                 "Simulated time, s [default: 300]", f"[default: {BUILT_NAMES['parking']}]"):  # fmt: skip
        assert text in park
    way = help_text("waypoints")
    for text in (
        "--start X Y Z Start position, m, NED [default: the first waypoint]",
        "[default: the route length at 1.5 m/s plus 120 s]",
        f"[default: {BUILT_NAMES['waypoints']}]",
    ):
        assert text in way
    pts = tmp_path / "pts.csv"
    pts.write_text("x,y,z\n5,-3,2\n40,0,5\n")
    m = built(tmp_path, str(pts))
    assert m["initial"]["position"] == [5.0, -3.0, 2.0], "the start is the first waypoint, as --help says"
    route = math.dist((5, -3, 2), (40, 0, 5))
    assert m["simulation"]["duration"] == round(route / 1.5 + 120.0, 1)
    assert m["name"] == "waypoints-from-options"


def test_duration_and_name_on_both(tmp_path):
    m = built(tmp_path, "--target", "30", "0", "5", "--duration", "42", "--name", "dock")
    assert (m["name"], m["simulation"]["duration"]) == ("dock", 42.0)
    pts = tmp_path / "pts.csv"
    pts.write_text("x,y,z\n0,0,0\n40,0,5\n")
    m = built(tmp_path, "--points", str(pts), "--duration", "7.5", "--name", "route")
    assert (m["name"], m["simulation"]["duration"]) == ("route", 7.5)


def test_built_names_do_not_take_the_output_folder_of_an_example():
    names = {load_mission(p).name for p in (ROOT / "missions").glob("*.yaml")}
    assert names and not names & set(BUILT_NAMES.values())


def test_park_then_the_parking_example_run_in_the_same_folder(tmp_path):
    """The folder of `auvpf park` is not that of missions/parking.yaml (issue 9)."""
    res = runner().invoke(main, ["park", "--target", "20", "5", "5", "--duration", "2", "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    short = tmp_path / "parking.yaml"
    short.write_text((shipped.data_root() / "missions" / "parking.yaml").read_text()
                     .replace("../configs/", f"{shipped.data_root() / 'configs'}/")
                     .replace("duration: 300", "duration: 2"))  # fmt: skip
    res = runner().invoke(main, ["run", str(short), "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    assert json.loads(open("runs/park-from-options/summary.json").read())["mission"] == "park-from-options"
    assert json.loads(open("runs/parking/summary.json").read())["mission"] == "parking"


# --------------------------------------------------------------------------- points files
def test_waypoints_points_file_as_the_positional_argument(tmp_path):
    csv = tmp_path / "pts.csv"
    csv.write_text("x, y, z\n0,0,0\n40,0,5\n\n40,40,10\n")
    lst = tmp_path / "pts.yaml"
    lst.write_text("# a route\n- [0, 0, 0]\n- [40, 0, 5]\n- [40, 40, 10.0]\n")
    a, b, c = built(tmp_path, str(csv)), built(tmp_path, str(lst)), built(tmp_path, "--points", str(lst))
    assert a["waypoints"]["points"] == b["waypoints"]["points"] == c["waypoints"]["points"] == [
        [0.0, 0.0, 0.0], [40.0, 0.0, 5.0], [40.0, 40.0, 10.0]]  # fmt: skip
    res = runner().invoke(main, ["waypoints", str(csv), "--duration", "3", "-o", str(tmp_path / "w"), "--no-plots",
                                 "-q"])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert json.loads((tmp_path / "w" / "summary.json").read_text())["mission"] == "waypoints-from-options"
    res = runner().invoke(main, ["waypoints", str(ROOT / "missions" / "waypoints.yaml"), "--duration", "3"])
    assert res.exit_code == 2, "a mission file is a mission: no builder options with it"
    assert "give a waypoints MISSION file or the options that build one, not both (--duration)" in res.stderr


def test_an_ambiguous_file_names_the_option_to_use(tmp_path):
    pts = tmp_path / "pts.txt"
    pts.write_text("0,0,0\n40,0,5\n")
    res = runner().invoke(main, ["waypoints", str(pts)])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr == (
        f"{pts}: cannot tell whether this is a mission or a list of waypoints (expected a mission: a YAML mapping "
        "with 'kind'; or waypoints: a CSV file whose first line is the header x,y,z, or a YAML list of [x, y, z]); "
        f"for waypoints give it as --points {pts}, which reports the problem by line\n"
    )
    res = runner().invoke(main, ["waypoints", "--points", str(pts)])
    assert res.stderr == (f"{pts}: line 1: not a points file: expected the CSV header 'x,y,z' or a YAML list of "
                          "[x, y, z] (got '0,0,0')\n")  # fmt: skip
    res = runner().invoke(main, ["waypoints", str(tmp_path / "pts.csv"), "--points", str(pts)])
    assert res.exit_code == 2, "a points file by position is not also --points"


def test_points_file_problems_name_the_file_and_each_line(tmp_path):
    csv = tmp_path / "pts.csv"
    csv.write_text("x,y,z\n0,0,0\n1,a,2\n3,4\n5,6,inf\n")
    res = runner().invoke(main, ["waypoints", str(csv)])
    assert res.exit_code == 2
    assert res.stderr.splitlines() == [
        f"{csv}: line 3: expected three finite numbers x,y,z (got '1,a,2')",
        f"{csv}: line 4: expected three finite numbers x,y,z (got '3,4')",
        f"{csv}: line 5: expected three finite numbers x,y,z (got '5,6,inf')",
    ]
    lst = tmp_path / "pts.yaml"
    lst.write_text("- [0, 0, 0]\n- [40, true, 5]\n-\n  - 1\n  - 2\n")
    res = runner().invoke(main, ["waypoints", str(lst)])
    assert res.stderr.splitlines() == [
        f"{lst}: line 2: expected [x, y, z], three finite numbers (got [40, True, 5])",
        f"{lst}: line 4: expected [x, y, z], three finite numbers (got [1, 2])",
    ]
    one = tmp_path / "one.csv"
    one.write_text("x,y,z\n0,0,0\n")
    res = runner().invoke(main, ["waypoints", str(one)])
    assert res.stderr == f"{one}: at least two waypoints are needed (got 1)\n"
    res = runner().invoke(main, ["waypoints", "--points", str(tmp_path / "nope.csv")])
    assert res.stderr == f"{tmp_path / 'nope.csv'}: file not found (expected an existing waypoints file)\n"
    res = runner().invoke(main, ["waypoints", str(tmp_path / "nope.csv")])
    assert res.stderr == f"{tmp_path / 'nope.csv'}: file not found (expected an existing mission or waypoints file)\n"


def test_a_problem_of_the_path_names_the_line_of_its_waypoint(tmp_path):
    lst = tmp_path / "pts.yaml"
    lst.write_text("- [0, 0, 0]\n- [40, 0, 5]\n\n- [40, 0, 30]\n")
    res = runner().invoke(main, ["check", str(lst)])
    assert res.exit_code == 2
    assert res.stderr.startswith(f"{lst}: line 2: the leg from waypoint 1 to waypoint 2 is vertical")


# --------------------------------------------------------------------------- option problems
def test_option_problems_name_the_option_all_at_once(tmp_path):
    res = runner().invoke(main, ["park", "--target", "50", "20", "10", "--pitch", "1.6", "--duration", "-1",
                                 "--name", "a b", "--vehicle", "nope.yaml"])  # fmt: skip
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr.splitlines() == [
        "--vehicle: file not found: nope.yaml (expected an existing vehicle file or a shipped vehicle's name: "
        f"lauv, remus100-fossen, remus100, stand-in; a relative path is from the current folder, {Path.cwd()})",
        "--name: must contain only letters, digits, '_', '.' and '-' (got 'a b')",
        "--pitch: parking pitch |theta_p| must be < pi/2 - 0.05 (got 1.6): a vertical approach line breaks "
        "Assumption 13.1",
        "--duration: must be > 0 (got -1.0)",
    ]
    res = runner().invoke(main, ["park", "--target", "50", "20", "10", "--heading", "nan", "--start", "0", "0", "inf"])
    assert res.stderr.splitlines() == ["--heading: must be a finite number (got nan)",
                                       "--start: must be a finite number (got inf)"]  # fmt: skip
    res = runner().invoke(main, ["park", "--target", "0", "0", "10", "--start", "0", "0", "2"])
    assert res.stderr == ("--heading: required when --target is straight above or below the start (no horizontal "
                          "bearing to default to)\n")  # fmt: skip


def test_no_message_names_a_file_that_does_not_exist(tmp_path):
    """Messages of built missions name options or real files (issue 9: today
    .../park-options.yaml)."""
    cases = [
        ["park", "--target", "50", "20", "10", "--pitch", "2"],
        ["park", "--target", "50", "20", "10", "--attitude", "0", "1.6", "0"],
        ["waypoints", "--points", str(tmp_path / "p.csv"), "--radius", "0", "--start", "0", "0", "inf"],
    ]
    (tmp_path / "p.csv").write_text("x,y,z\n0,0,0\n40,0,5\n")
    for args in cases:
        res = runner().invoke(main, args)
        assert res.exit_code == 2, res.output
        for line in res.stderr.splitlines():
            head = line.split(": ", 1)[0]
            assert head.startswith("--") or os.path.exists(head), line


# --------------------------------------------------------------------------- check
def test_check_takes_the_builder_options_of_both_kinds(tmp_path):
    res = runner().invoke(main, ["check", "--start", "0", "0", "5", "--target", "50", "20", "10"])
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines()[-1].startswith("verdict: the run can start")
    pts = tmp_path / "pts.csv"
    pts.write_text("x,y,z\n0,0,0\n40,0,5\n")
    res = runner().invoke(main, ["check", "--target", "1", "2", "3", "--points", str(pts)])
    assert res.exit_code == 2
    assert ("give the options of a parking mission (--target) or of a waypoints mission (--points), not both"
            in res.stderr)  # fmt: skip
    res = runner().invoke(main, ["check", "--start", "1", "2", "3"])
    assert (
        res.exit_code == 2 and "give a MISSION file, a points file, or the options that build a mission" in res.stderr
    )
    res = runner().invoke(main, ["check", str(ROOT / "missions" / "parking.yaml"), "--pitch", "0"])
    assert res.exit_code == 2 and "give a MISSION file or the options that build one, not both (--pitch)" in res.stderr


# --------------------------------------------------------------------------- the default heading
def _park(target, psi0):
    from pathlib import Path

    from auvpf.config import mission_from_mapping
    from auvpf.run.missions import parking_mission_mapping

    heading = math.atan2(target[1], target[0])  # the default: the bearing from the start (0, 0, 0)
    vehicle = shipped.data_file(shipped.DEFAULT_VEHICLE)
    gains = shipped.data_file(CONTROLLERS[DEFAULT_CONTROLLER].default_gains)
    mapping = parking_mission_mapping((0.0, 0.0, 0.0), (0.0, 0.0, psi0), target, heading, 0.0, vehicle, gains)
    return mission_from_mapping(mapping, Path("options"))


def _target(d, dz, bearing):
    return (d * math.cos(bearing), d * math.sin(bearing), dz)


def test_the_default_heading_leaves_a_start_at_every_distance_and_facing():
    """With the default heading the start lies in the vertical plane of the approach line;
    s(t0) = auto still finds a start that a run can take (a_e >= a_e^0, 13.95; 13.40),
    whichever way the vehicle faces and however far the target is."""
    from auvpf.run import feasibility
    from auvpf.run.problem import build_problem

    for d in (10.0, 20.0, 20.5, 25.0, 60.0):
        for dz in (0.0, 5.0):
            for bearing in (0.4, 2.0, -2.5):
                for psi0 in (0.0, 3.0):
                    m = _park(_target(d, dz, bearing), psi0)
                    _, conds = feasibility.prepare(build_problem(m), m)
                    bad = [c["name"] for c in conds if c["role"] == "required" and not c["holds"]]
                    assert not bad, (d, dz, bearing, psi0, bad)


@pytest.mark.parametrize("d,dz,bearing,psi0", [(20.5, 5.0, 0.0, 3.0), (20.0, 0.0, 2.0, 3.0), (60.0, 0.0, 2.0, 0.0)])
def test_park_with_the_default_heading_parks(d, dz, bearing, psi0):
    """Starts that failed before (a_e = 0 at t0, or a turn towards a point 1 m away)."""
    from auvpf.run.missions import parking_metrics
    from auvpf.run.simulate import run

    r = run(_park(_target(d, dz, bearing), psi0))
    assert r.status == "ok", r.reason
    assert parking_metrics(r)["final_position_error"] < 0.5


# --------------------------------------------------------------------------- mission-level messages (issue 9/11 trial)
def test_a_built_mission_names_the_option_of_a_mission_level_problem(tmp_path):
    """A corner that cannot be taken names --radius (before: 'auvpf waypoints: : waypoints:
    ...', an empty field and the mission key); a steep corner curve names the points file
    and the line of its waypoint, and says what would work."""
    (tmp_path / "route.csv").write_text("x,y,z\n0,0,0\n20,0,0\n20,20,0\n")
    res = runner().invoke(main, ["waypoints", str(tmp_path / "route.csv"), "--radius", "0", "-o", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert res.stderr == ("--radius: waypoint 1: a turn of 90.0 degrees cannot be taken at radius 0 m (expected a "
                          "radius >= 0.5 m = 2.5 delta_e, or turns of at most 45 degrees; docs/controller.md "
                          "section 6.3)\n")  # fmt: skip
    (tmp_path / "r6.csv").write_text("x,y,z\n0,0,0\n20,0,0\n0,0,0.1\n")
    res = runner().invoke(main, ["check", str(tmp_path / "r6.csv")])
    assert res.exit_code == 2 and not (tmp_path / "o").exists()
    assert res.stderr.startswith(f"{tmp_path / 'r6.csv'}: line 3: waypoint 1: the corner curve reaches a "
                                 "flight-path angle of 90.0 degrees (its legs 0.0 and 0.3 degrees), more than the 45 "
                                 "degrees")  # fmt: skip
    assert "--corners cut" in res.stderr and res.stderr.count("\n") == 1


def test_a_mission_file_files_mission_level_problems_under_their_field_and_line(tmp_path):
    """Before: 'FILE: (top level): waypoints: ...' with no line number."""
    text = (
        f"name: w\nkind: waypoints\nvehicle: {ROOT / 'configs/vehicles/stand-in.yaml'}\n"
        f"gains: {ROOT / 'configs/gains/stand-in.yaml'}\nwaypoints:\n  points: [[0, 0, 0], [50, 0, 0], [50, 50, 0]]\n"
        "  radius: 0\ninitial: {position: [0, 0, 0], attitude: [0, 0, 0]}\n"
        "speed: {law: '13.96', u0_star: 2.0, chi1: 0.1, chi2: 0.5}\n"
        "simulation: {step: 0.002, output_step: 0.1, duration: 100}\n"
    )
    path = tmp_path / "w.yaml"
    path.write_text(text)
    res = runner().invoke(main, ["validate", str(path)])
    assert res.exit_code == 2
    assert res.stderr == (f"{path}: waypoints.radius: waypoint 1: a turn of 90.0 degrees cannot be taken at radius "
                          "0 m (expected a radius >= 0.5 m = 2.5 delta_e, or turns of at most 45 degrees; "
                          "docs/controller.md section 6.3) (line 7)\n")  # fmt: skip
    path.write_text(
        text.replace("radius: 0", "radius: 4").replace("attitude: [0, 0, 0]}", "attitude: [0, 0, 0], s: 5000}")
    )
    res = runner().invoke(main, ["validate", str(path)])
    assert res.exit_code == 2
    assert res.stderr.startswith(f"{path}: initial.s: 5000 m is outside the waypoint chain (expected 0 <= s <= ")
    assert res.stderr.endswith(" (line 8)\n")


def test_a_file_of_another_kind_is_named_in_one_line(tmp_path):
    """A mission given to batch, a suite or a points file given to run: one line that says
    what the file is and which command takes it (before: 9 'unknown key' lines, 7 'missing
    required field' lines, 'must be a mapping of keys')."""
    (tmp_path / "route.csv").write_text("x,y,z\n0,0,0\n20,0,0\n")
    mission, suite, points = ROOT / "missions/helix.yaml", ROOT / "suites/ci.yaml", tmp_path / "route.csv"
    cases = [
        (["batch", str(mission), "-o", str(tmp_path / "b")], f"{mission}: (top level): this is a mission file, not a "
                                                            f"suite: use auvpf run {mission}"),
        (["run", str(suite)], f"{suite}: (top level): this is a suite file, not a mission: use auvpf batch {suite}"),
        (["run", str(points)], f"{points}: (top level): this is a points file, not a mission: use auvpf waypoints "
                               f"{points}"),
    ]  # fmt: skip
    for args, line in cases:
        res = runner().invoke(main, args)
        assert res.exit_code == 2 and res.stderr == line + "\n", res.output
    assert not (tmp_path / "b").exists()


def test_near_typos_of_the_chapters_names_get_a_hint(tmp_path):
    from auvpf.config.messages import close_key

    keys = ["m11", "m22", "m33", "d11", "k1", "duration"]
    assert close_key("m1l", keys) == "m11" and close_key("M11", keys) == "m11" and close_key("dll", keys) == "d11"
    assert close_key("m2", keys) == "m22" and close_key("duraton", keys) == "duration"
    assert close_key("zeta", keys) is None
    text = (ROOT / "configs/vehicles/stand-in.yaml").read_text().replace("\nm11:", "\nm1l:")
    (tmp_path / "v.yaml").write_text(text)
    res = runner().invoke(main, ["check", "--target", "50", "20", "10", "--vehicle", str(tmp_path / "v.yaml")])
    assert res.exit_code == 2
    assert "v.yaml: m1l: unknown key (did you mean 'm11'?)" in res.stderr


def test_park_and_waypoints_messages_name_what_the_user_can_change(tmp_path):
    res = runner().invoke(main, ["park", "--target", "50", "20", "10", "--start", "50", "20", "10"])
    assert res.exit_code == 2
    assert res.stderr == ("--start: the start (50, 20, 10) is the parking position --target (expected a start away "
                          "from the target: the vehicle parks there from a path that leads to it)\n")  # fmt: skip
    (tmp_path / "route.csv").write_text("x,y,z\n0,0,0\n20,0,0\n")
    for args in (["park", "--target", "50", "20", "10"], ["waypoints", str(tmp_path / "route.csv")]):
        res = runner().invoke(main, [*args, "--duration", "1e12"])
        assert res.exit_code == 2
        assert res.stderr == ("--duration: duration/step = 5e+14 RK4 steps is too many (expected at most 2e+08: a "
                              "shorter --duration: a mission built from options steps at 0.002 s)\n")  # fmt: skip


def test_save_mission_refuses_a_missing_folder_and_says_where_it_saved(tmp_path):
    target = tmp_path / "missing" / "x.yaml"
    res = runner().invoke(main, ["check", "--target", "50", "20", "10", "--save-mission", str(target)])
    assert res.exit_code == 2
    assert res.stderr == (f"auvpf: --save-mission {target}: the folder {target.parent} does not exist (expected a "
                          "file in an existing folder; nothing written)\n")  # fmt: skip
    assert not target.parent.exists()
    saved = tmp_path / "x.yaml"
    res = runner().invoke(main, ["check", "--target", "50", "20", "10", "--save-mission", str(saved)])
    assert res.exit_code == 0 and saved.is_file()
    assert res.stderr.endswith(f"auvpf: mission saved to {saved} (rerun it with auvpf run {saved})\n")


def test_waypoints_end_within_ends_the_run_at_the_last_waypoint(tmp_path):
    """--end-within M sets waypoints.end_within: the run ends ok within M m of the last
    waypoint, and the summary line says when; 0 is refused by the option itself."""
    (tmp_path / "route.csv").write_text("x,y,z\n0,0,0\n40,0,0\n40,40,2\n")
    out = tmp_path / "o"
    res = runner().invoke(main, ["waypoints", str(tmp_path / "route.csv"), "--end-within", "1", "--no-plots",
                                 "-o", str(out)])  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads((out / "summary.json").read_text())
    wp = summary["waypoints"]
    assert summary["status"] == "ok" and wp["arrived"] and wp["end_within_m"] == 1.0 and wp["in_order"]
    assert wp["final_distance_to_last"] <= 1.0 and summary["t_end"] < 150.0
    line = res.stdout.splitlines()[-1]
    assert f"; arrived within 1 m of the last waypoint at t = {summary['t_end']:.4g} s;" in line
    assert yaml.safe_load((out / "resolved.yaml").read_text())["waypoints"]["end_within"] == 1.0
    res = runner().invoke(
        main, ["waypoints", str(tmp_path / "route.csv"), "--end-within", "0", "-o", str(tmp_path / "z")]
    )
    assert res.exit_code == 2 and "Invalid value for '--end-within': 0.0 is not in the range x>0." in res.stderr
    assert not (tmp_path / "z").exists()


def test_current_option_adds_a_constant_current_to_a_built_mission(tmp_path):
    """--current N E D (park and waypoints) writes current: {model: constant, velocity};
    the run's summary reports it, and with a mission file the option is refused."""
    out = tmp_path / "o"
    res = runner().invoke(main, ["park", "--start", "0", "0", "5", "--target", "50", "20", "10", "--current", "0.1",
                                 "0.05", "0", "--duration", "4", "--no-plots", "-q", "-o", str(out)])  # fmt: skip
    assert res.exit_code == 0, res.output
    current = yaml.safe_load((out / "resolved.yaml").read_text())["current"]
    assert current == {"model": "constant", "velocity": [0.1, 0.05, 0.0], "depth_profile": None}
    summary = json.loads((out / "summary.json").read_text())
    assert (
        summary["current"]["mean"] == pytest.approx([0.1, 0.05, 0.0], abs=1e-15)
        and summary["current"]["model"] == "constant"
    )
    (tmp_path / "route.csv").write_text("x,y,z\n0,0,0\n40,0,0\n")
    m = runner().invoke(
        main,
        [
            "waypoints",
            str(tmp_path / "route.csv"),
            "--current",
            "0",
            "0.2",
            "0",
            "--duration",
            "2",
            "--no-plots",
            "-q",
            "-o",
            str(tmp_path / "w"),
        ],
    )
    assert m.exit_code == 0, m.output
    assert json.loads((tmp_path / "w" / "summary.json").read_text())["current"]["mean"] == pytest.approx(
        [0.0, 0.2, 0.0], abs=1e-15
    )
    res = runner().invoke(main, ["park", str(ROOT / "missions/parking.yaml"), "--current", "0", "0.2", "0",
                                 "-o", str(tmp_path / "z")])  # fmt: skip
    assert res.exit_code == 2 and not (tmp_path / "z").exists()
    assert res.stderr.endswith(
        "Error: give a parking MISSION file or the options that build one, not both (--current)\n"
    )
