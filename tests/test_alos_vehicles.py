"""alos_pid per vehicle: the mission key ``gains_for`` (the gains of another controller,
used when the mission is switched to it by ``--controller``, ``auvpf compare`` or a suite's
override), its messages, and what the shipped per-vehicle gains do on their missions
(capture of the path, parking that holds). Tolerances are set from the measurements in
docs/comparison.md with a margin."""

import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from auvpf.batch.runner import BatchOutcome
from auvpf.batch.suite import load_suite
from auvpf.config import load_gains, load_mission, with_controller
from auvpf.run.problem import steady_from
from auvpf.run.simulate import run
from helpers import ROOT

GAINS = ROOT / "configs" / "gains"


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "auvpf", *map(str, args)], cwd=cwd, capture_output=True, text=True)


def _dock(tmp_path, **changes) -> str:
    """missions/lauv-dock.yaml with absolute file references, 2 s long, ``changes`` merged."""
    data = yaml.safe_load((ROOT / "missions" / "lauv-dock.yaml").read_text())
    data["vehicle"] = str(ROOT / "configs" / "vehicles" / "lauv.yaml")
    data["gains"] = str(GAINS / "lauv.yaml")
    data["gains_for"] = {"alos_pid": str(GAINS / "alos_pid-lauv.yaml")}
    data["simulation"]["duration"] = 2.0
    data.update(changes)
    path = tmp_path / "dock.yaml"
    text = yaml.safe_dump(data, sort_keys=False)
    path.write_text(text)
    return str(path)


def _entry_line(path: str) -> int:
    """The line of the entry under gains_for in the file written by :func:`_dock`."""
    lines = open(path).read().splitlines()
    return lines.index("gains_for:") + 2


def test_controller_option_takes_the_missions_gains_for(tmp_path):
    path = _dock(tmp_path)
    r = _cli("run", path, "--controller", "alos_pid", "--no-plots", "-q", "-o", "out", cwd=tmp_path)
    assert (r.returncode, r.stdout, r.stderr) == (0, "", "")  # no note: the mission's own alos_pid gains
    resolved = yaml.safe_load((tmp_path / "out" / "resolved.yaml").read_text())
    assert resolved["controller"] == "alos_pid"
    assert resolved["gains"] == load_gains(GAINS / "alos_pid-lauv.yaml").model_dump(mode="json")
    # the do_pan gains are kept under gains_for, so that resolved.yaml runs again as it ran
    assert resolved["gains_for"] == {"do_pan": load_gains(GAINS / "lauv.yaml").model_dump(mode="json")}
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["controller"] == "alos_pid"
    r = _cli("run", tmp_path / "out" / "resolved.yaml", "--no-plots", "-q", "-o", "again", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    a, b = ((tmp_path / d / "trajectory.csv").read_text() for d in ("out", "again"))
    assert a == b


def test_without_gains_for_the_shipped_gains_are_used_and_said():
    m = load_mission(ROOT / "missions" / "helix-turn-first.yaml")
    switched, note = with_controller(m, "alos_pid")
    assert switched.gains == load_gains(GAINS / "alos_pid.yaml")
    assert note == ("controller alos_pid: the mission's gains are for do_pan; running with the shipped "
                    "configs/gains/alos_pid.yaml (auvpf init writes it)")  # fmt: skip
    for name, file in (
        ("lauv-helix-current", "alos_pid-lauv.yaml"),
        ("remus100-survey", "alos_pid-remus100.yaml"),
        ("helix", "alos_pid.yaml"),
        ("parking", "alos_pid.yaml"),
        ("lauv-dock", "alos_pid-lauv.yaml"),
    ):
        switched, note = with_controller(load_mission(ROOT / "missions" / f"{name}.yaml"), "alos_pid")
        assert (switched.gains, note) == (load_gains(GAINS / file), None), name


@pytest.mark.parametrize("entry, message", [
    ({"alos_pid": "GAINS/lauv.yaml"},
     "gains_for.alos_pid: GAINS/lauv.yaml holds gains for controller do_pan, but the key names alos_pid (expected a "
     "gains file with 'controller: alos_pid', as configs/gains/alos_pid.yaml) (line LINE)"),
    ({"alos_pid": "nothing.yaml"},
     "gains_for.alos_pid: file not found: DIR/nothing.yaml (expected an existing gains file or a shipped gains file's "
     "name: alos_pid-lauv, alos_pid-remus100, alos_pid, lauv, remus100, section-13.7, stand-in; "
     "a relative path is from the folder of the file that names it, DIR) (line LINE)"),
    ({"do_pan": "GAINS/lauv.yaml"},
     "gains_for.do_pan: do_pan is the mission's controller, whose gains are 'gains' (expected only other "
     "controllers) (line LINE)"),
    ({"pid": "GAINS/lauv.yaml"}, "gains_for.pid: must be one of 'do_pan', 'alos_pid' (got 'pid') (line LINE)"),
])  # fmt: skip
def test_gains_for_is_checked_with_one_line(tmp_path, entry, message):
    entry = {k: v.replace("GAINS", str(GAINS)) for k, v in entry.items()}
    path = _dock(tmp_path, gains_for=entry)
    r = _cli("validate", path, cwd=tmp_path)
    assert (r.returncode, r.stdout) == (2, "")
    message = message.replace("GAINS", str(GAINS)).replace("DIR", str(tmp_path)).replace("LINE", str(_entry_line(path)))
    assert r.stderr == f"{path}: {message}\n"


def test_a_suites_controller_override_takes_gains_for():
    suite = load_suite(ROOT / "suites" / "compare.yaml")
    seen = {}
    for sc in suite.scenarios:
        if sc.mission.controller == "alos_pid":
            seen[sc.spec.name] = sc.mission.gains
    assert seen["lauv-current-alos_pid"] == load_gains(GAINS / "alos_pid-lauv.yaml")
    assert seen["survey-alos_pid"] == load_gains(GAINS / "alos_pid-remus100.yaml")
    assert seen["helix-alos_pid"] == seen["off-nominal-alos_pid"] == load_gains(GAINS / "alos_pid.yaml")


def test_a_suites_controller_override_without_gains_for_takes_the_shipped_gains(tmp_path):
    """missions/waypoints.yaml names no alos_pid gains: the override switches it as
    --controller does (the shipped alos_pid.yaml), and the batch's output says so."""
    suite = tmp_path / "suite.yaml"
    suite.write_text(f"name: s\nscenarios:\n  - name: wp-alos\n    mission: {ROOT / 'missions' / 'waypoints.yaml'}\n"
                     "    overrides: {controller: alos_pid}\n")  # fmt: skip
    loaded = load_suite(suite)
    m = loaded.scenarios[0].mission
    assert (m.controller, m.gains) == ("alos_pid", load_gains(GAINS / "alos_pid.yaml"))
    assert m.gains_for == {"do_pan": load_gains(GAINS / "stand-in.yaml")}  # kept for a switch back
    note = ("wp-alos: controller alos_pid: the mission's gains are for do_pan; running with the shipped "
            "configs/gains/alos_pid.yaml (auvpf init writes it)")  # fmt: skip
    assert loaded.notes == (note,)
    outcome = BatchOutcome("s", tmp_path, tmp_path / "junit.xml", [], 0, 0, 0.0, loaded.notes)
    assert outcome.lines()[0] == f"s: {note}"


def test_a_mission_file_whose_gains_are_not_of_its_controller_takes_its_gains_for_entry(tmp_path):
    """The gains rule (issue 19): a mission file with controller: alos_pid beside do_pan gains
    and a gains_for entry of alos_pid runs with that entry, as --controller does; validate
    says OK, and the do_pan gains are kept under gains_for."""
    path = _dock(tmp_path, controller="alos_pid")
    r = _cli("validate", path, cwd=tmp_path)
    assert (r.returncode, r.stdout, r.stderr) == (0, f"{path}: OK (mission)\n", "")
    m = load_mission(path)
    assert m.gains == load_gains(GAINS / "alos_pid-lauv.yaml")
    assert m.gains_for == {"do_pan": load_gains(GAINS / "lauv.yaml")}


def _steady(mission_name: str, t_from: float | None = None, t_to: float | None = None):
    """The alos_pid run of a shipped mission: (result, rows of [t_from, t_to], default the steady window)."""
    m, _ = with_controller(load_mission(ROOT / "missions" / f"{mission_name}.yaml"), "alos_pid")
    res = run(m)
    c = {n: i for i, n in enumerate(res.columns)}
    t = res.trajectory[:, c["t"]]
    lo = steady_from(m) if t_from is None else t_from
    hi = t[-1] if t_to is None else t_to
    return res, res.trajectory[(t >= lo) & (t <= hi)], c


@pytest.mark.parametrize("mission, t_from, t_to, within", [
    ("lauv-helix-current", None, None, 0.35),  # measured 0.295 m: a 25 m helix in a 0.25 m/s cross current
    ("remus100-survey", 150.0, 320.0, 0.30),  # measured 0.207 m over the lanes and U-turns before the stop
    ("helix", None, None, 0.15),  # measured 0.118 m: the section 13.7 helix
])  # fmt: skip
def test_each_vehicles_alos_gains_capture_its_path(mission, t_from, t_to, within):
    res, rows, c = _steady(mission, t_from, t_to)
    assert res.status == "ok"
    # the survey (waypoints.end_within: 1 m) ends by arrival at its last waypoint, the helices at their duration
    assert res.arrived == (mission == "remus100-survey")
    assert rows[:, c["dist_path"]].max() <= within


def test_alos_parking_holds_the_pose_it_parks_at():
    """Parking under the chapter's disturbance (missions/parking.yaml): the vehicle stops
    0.54 m beside the approach line (the disturbance's sway force pushed it there while it
    slowed) and stays: over the last 40 % it creeps 0.05 m along the line while its distance to the point changes by
    1 mm."""
    res, rows, c = _steady("parking")
    assert res.status == "ok"
    pos = rows[:, [c["x"], c["y"], c["z"]]]
    assert np.linalg.norm(pos[-1] - [0.0, 0.0, 20.0]) <= 0.6
    assert np.linalg.norm(pos - pos[0], axis=1).max() <= 0.1  # measured 0.051 m: creeping along the line
    gap = np.linalg.norm(pos - [0.0, 0.0, 20.0], axis=1)
    assert gap.max() - gap.min() <= 0.01  # measured 0.0011 m: the distance to the point holds
    assert np.abs(rows[:, [c["u"], c["v"], c["w"]]]).max() <= 0.01


def test_alos_docking_converges_in_its_current():
    """missions/lauv-dock.yaml (a 0.05 m/s current out of the dock): the surge PI holds the
    speed over the ground at zero, and the vehicle stays within 0.01 m of the line."""
    res, rows, c = _steady("lauv-dock")
    assert res.status == "ok"
    assert rows[:, c["dist_path"]].max() <= 0.01 and rows[:, c["d_e"]].max() <= 0.02
