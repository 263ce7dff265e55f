"""What a new user meets first (issue 24): the overrides of ``auvpf run``, shipped files
named without a path, ``auvpf list``, ``validate`` on a points file, and the messages of a
relative path that is not found."""

from __future__ import annotations

import re

import yaml
from click.testing import CliRunner

from auvpf import shipped
from auvpf.cli.app import main
from auvpf.config import (
    ConfigError,
    load_mission,
    load_vehicle,
    radian_warnings,
    resolved_mission_dict,
    with_overrides,
)
from mission_files import helix_text, write_mission


def _invoke(*args: str):
    return CliRunner().invoke(main, list(args))


# --------------------------------------------------------------------------- overrides
def test_run_overrides_are_recorded_in_resolved_yaml_and_rerun_the_same(tmp_path):
    out = tmp_path / "run"
    res = _invoke("run", "helix", "--duration", "0.5", "--current", "0.1", "-0.2", "0", "--vehicle", "remus100",
                  "-o", str(out), "--no-plots", "-q")  # fmt: skip
    assert res.exit_code == 0, res.output
    resolved = yaml.safe_load((out / "resolved.yaml").read_text())
    assert resolved["simulation"]["duration"] == 0.5
    assert resolved["current"]["model"] == "constant" and resolved["current"]["velocity"] == [0.1, -0.2, 0.0]
    remus = load_vehicle(shipped.data_root() / "configs/vehicles/remus100.yaml")
    assert resolved["vehicle"]["m11"] == remus.m11 and resolved["nominal_vehicle"]["m11"] == remus.m11
    summary = yaml.safe_load((out / "summary.json").read_text())
    assert summary["t_end"] == 0.5 and summary["current"]["model"] == "constant"
    again = tmp_path / "again"
    res = _invoke("run", str(out / "resolved.yaml"), "-o", str(again), "--no-plots", "-q")
    assert res.exit_code == 0, res.output
    assert (again / "trajectory.csv").read_bytes() == (out / "trajectory.csv").read_bytes()


def test_run_override_problems_name_the_option(tmp_path):
    res = _invoke("run", "helix", "--duration", "-1", "-o", str(tmp_path / "a"))
    assert (res.exit_code, res.stderr) == (2, "--duration: must be > 0 (got -1.0)\n")
    res = _invoke("run", "helix", "--current", "nan", "0", "0", "-o", str(tmp_path / "a"))
    assert (res.exit_code, res.stderr) == (2, "--current: must be a finite number (got nan)\n")
    res = _invoke("run", "helix", "--vehicle", "remus10", "-o", str(tmp_path / "a"))
    assert res.exit_code == 2
    assert res.stderr == (
        "--vehicle: remus10: no such file, nor a shipped vehicle (expected a vehicle file, or the name of a "
        "shipped one: lauv, remus100-fossen, remus100, stand-in)\n"
    )
    assert not (tmp_path / "a").exists()


def test_with_overrides_keeps_the_mission_and_validates_the_whole():
    m = load_mission("helix")
    assert with_overrides(m) == m
    longer = with_overrides(m, duration=2 * m.simulation.duration)
    assert longer.simulation.duration == 2 * m.simulation.duration and longer.vehicle == m.vehicle
    assert resolved_mission_dict(longer)["simulation"] == {
        **resolved_mission_dict(m)["simulation"],
        "duration": 2 * m.simulation.duration,
    }
    try:
        with_overrides(m, duration=1e12, options={"duration": "duration="})
    except ConfigError as exc:
        assert exc.messages[0].startswith("duration=: the saved samples need")
    else:
        raise AssertionError("a duration beyond the memory budget was taken")


# --------------------------------------------------------------------------- shipped names
def test_shipped_files_are_taken_by_name_everywhere(tmp_path):
    mission = tmp_path / "m.yaml"
    text, n = re.subn(r"(?m)^vehicle: .*$", "vehicle: remus100", helix_text(duration=0.2))
    assert n == 1
    mission.write_text(text)
    assert load_mission(mission).vehicle == load_vehicle("remus100")
    res = _invoke("validate", "helix", "remus100", "ci", str(mission))
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines() == [
        "helix: OK (mission)",
        "remus100: OK (vehicle)",
        "ci: OK (suite)",
        f"{mission}: OK (mission)",
    ]


def test_check_park_and_waypoints_take_a_shipped_missions_name():
    res = _invoke("check", "helix")
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines()[-1].startswith("verdict: the run can start")
    res = _invoke("park", "waypoints", "-o", "unused")
    assert (res.exit_code, res.stderr.split(": kind: ")[1]) == (
        2,
        "is 'waypoints' (expected 'parking' for auvpf park)\n",
    )


def test_a_file_of_that_name_comes_before_the_shipped_one(tmp_path, monkeypatch):
    """A path that exists is always the file meant; the name is only a fallback."""
    own = write_mission(tmp_path, helix_text(duration=0.3), name="helix")
    assert shipped.locate("mission", own) == own
    assert shipped.locate("mission", "helix") == shipped.data_root() / "missions/helix.yaml"
    assert shipped.locate("mission", "no-such") == shipped.Path("no-such")


def test_list_shows_every_shipped_file_by_name():
    res = _invoke("list")
    assert res.exit_code == 0
    for kind in shipped.KIND_FOLDERS:
        for name in shipped.named(kind):
            assert f"\n  {name} " in res.stdout
    res = _invoke("list", "vehicle")
    assert res.stdout.splitlines()[0] == "vehicles (configs/vehicles/):"
    names = [line.split()[0] for line in res.stdout.splitlines()[1:]]
    assert names == ["lauv", "remus100-fossen", "remus100", "stand-in"]


# --------------------------------------------------------------------------- messages
def test_validate_recognises_a_points_file(tmp_path):
    route = tmp_path / "route.csv"
    route.write_text("x,y,z\n0,0,10\n50,0,10\n50,50,12\n")
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,z\n0,0,a\n")
    res = _invoke("validate", str(route), str(bad))
    assert res.exit_code == 2
    assert res.stdout == f"{route}: OK (points, 3 waypoints: auvpf waypoints {route})\n"
    assert res.stderr == f"{bad}: line 2: expected three finite numbers x,y,z (got '0,0,a')\n"


def test_a_relative_path_not_found_names_the_folder_it_was_resolved_against(tmp_path):
    folder = tmp_path / "copied"
    folder.mkdir()
    text, n = re.subn(r"(?m)^vehicle: .*$", "vehicle: ../configs/vehicles/stand-in.yaml", helix_text(duration=0.2))
    mission = write_mission(folder, text)
    res = _invoke("validate", str(mission))
    assert res.exit_code == 2
    assert res.stderr.startswith(
        f"{mission}: vehicle: file not found: {tmp_path}/configs/vehicles/stand-in.yaml (expected an existing "
        "vehicle file or a shipped vehicle's name: lauv, remus100-fossen, "
        "remus100, stand-in; a relative path is from the folder of "
        f"the file that names it, {folder}) (line "
    )


def test_a_built_missions_relative_vehicle_is_from_the_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = _invoke("check", "--target", "50", "0", "10", "--vehicle", "configs/nope.yaml")
    assert res.exit_code == 2
    assert res.stderr == (
        "--vehicle: file not found: configs/nope.yaml (expected an existing vehicle file or a shipped vehicle's "
        f"name: lauv, remus100-fossen, remus100, stand-in; a relative path is from the current folder, {tmp_path})\n"
    )


def test_an_angle_above_two_pi_warns_that_angles_are_in_radians(tmp_path):
    text, n = re.subn(r"(?m)^(  attitude: ).*$", r"\g<1>[0.0, 0.0, 90.0]", helix_text(duration=0.2))
    assert n == 1
    mission = write_mission(tmp_path, text)
    warning = "initial.attitude.2: 90 rad is more than 2 pi: angles are in radians (90 degrees would be 1.5708 rad)"
    res = _invoke("validate", str(mission))
    assert (res.exit_code, res.stdout, res.stderr) == (0, f"{mission}: OK (mission)\n", f"{mission}: {warning}\n")
    notes: list[str] = []
    load_mission(mission, notes=notes)
    assert notes == [warning]
    far = with_overrides(load_mission(mission), duration=0.2)
    far = far.model_copy(update={"initial": far.initial.model_copy(update={"s": 20.0, "attitude": [0.0, 0.0, 1.0]})})
    assert radian_warnings(far) == []  # s is a path parameter (rad on a helix, several turns), not an angle
    res = _invoke("check", "--target", "50", "0", "10", "--heading", "90")
    assert res.exit_code == 0
    assert res.stderr.startswith("auvpf: --heading: 90 rad is more than 2 pi: angles are in radians")


def test_every_command_has_a_whole_summary_on_one_line():
    from auvpf.cli import SHORT_HELP

    assert set(SHORT_HELP) == set(main.commands)
    res = _invoke("--help")
    lines = res.stdout.split("Commands:\n")[1].splitlines()
    assert [line.split(None, 1)[1] for line in lines] == [SHORT_HELP[name] for name in sorted(SHORT_HELP)]
    assert all(len(line) <= 80 for line in lines)
