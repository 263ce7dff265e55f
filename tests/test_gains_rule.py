"""One way to choose gains (issue 19, item 3): whichever way the controller is chosen (the
mission's key, --controller, a suite's override, auvpf compare), its gains come from the
same rule: the mission's gains if they are of that controller, else its gains_for entry,
else its vehicle file's gains_for entry, else the shipped default (docs/gains.md)."""

from __future__ import annotations

import inspect

import pytest
import yaml
from click.testing import CliRunner

from auvpf.cli import main
from auvpf.compare import comparison
from auvpf.config import ConfigError, gains_rule, load_gains, load_mission, with_controller
from auvpf.controllers import CONTROLLERS
from helpers import ROOT

GAINS = ROOT / "configs" / "gains"
VEHICLES = ROOT / "configs" / "vehicles"
LAUV_ALOS = load_gains(GAINS / "alos_pid-lauv.yaml")
REMUS_ALOS = load_gains(GAINS / "alos_pid-remus100.yaml")
STAND_IN_ALOS = load_gains(GAINS / "alos_pid.yaml")


def runner() -> CliRunner:
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


def _mission(tmp_path, vehicle="lauv", **keys):
    """missions/lauv-helix-current.yaml, 0.2 s long, with its vehicle, gains and keys set
    (absolute paths), as a file of tmp_path."""
    data = yaml.safe_load((ROOT / "missions" / "lauv-helix-current.yaml").read_text())
    data.pop("gains_for", None)
    data["vehicle"] = str(VEHICLES / f"{vehicle}.yaml")
    data["gains"] = str(GAINS / f"{vehicle}.yaml")
    data["simulation"] = {**data["simulation"], "duration": 0.2, "output_step": 0.1}
    data.update(keys)
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_the_rule_step_by_step():
    """1. the mission's gains of that controller; 2. its gains_for entry; 3. its vehicle's;
    4. the shipped default, with a note at 3 and 4."""
    lauv = load_mission(ROOT / "missions" / "lauv-helix-current.yaml")
    do_pan = lauv.gains
    assert gains_rule("do_pan", do_pan, None, lauv.nominal) == (do_pan, {}, None)
    got, others, note = gains_rule("alos_pid", do_pan, {"alos_pid": REMUS_ALOS}, lauv.nominal)
    assert got == REMUS_ALOS and others == {"do_pan": do_pan} and note is None
    got, others, note = gains_rule("alos_pid", do_pan, None, lauv.nominal)
    assert got == LAUV_ALOS and others == {"do_pan": do_pan}
    assert note == ("controller alos_pid: the mission's gains are for do_pan; running with its vehicle's "
                    f"gains_for.alos_pid ({GAINS / 'alos_pid-lauv.yaml'})")  # fmt: skip
    got, _, note = gains_rule("alos_pid", do_pan, None, lauv.nominal.model_copy(update={"gains_for": None}))
    assert got == STAND_IN_ALOS
    assert note == ("controller alos_pid: the mission's gains are for do_pan; running with the shipped "
                    f"{CONTROLLERS['alos_pid'].default_gains} (auvpf init writes it)")  # fmt: skip


def test_the_mission_key_takes_the_gains_for_entry(tmp_path):
    """The issue's case: controller: alos_pid beside do_pan gains and a gains_for entry of
    alos_pid is no longer refused; it runs with that entry, as --controller does."""
    path = _mission(tmp_path, controller="alos_pid", gains_for={"alos_pid": str(GAINS / "alos_pid-remus100.yaml")})
    notes: list[str] = []
    m = load_mission(path, notes=notes)
    assert m.controller == "alos_pid" and m.gains == REMUS_ALOS and notes == []
    assert m.gains_for["do_pan"] == load_gains(GAINS / "lauv.yaml")


def test_the_mission_key_without_an_entry_takes_the_vehicles_gains(tmp_path):
    notes: list[str] = []
    m = load_mission(_mission(tmp_path, controller="alos_pid"), notes=notes)
    assert m.gains == LAUV_ALOS and len(notes) == 1 and "its vehicle's gains_for.alos_pid" in notes[0]


def test_controller_option_suite_override_and_compare_give_the_same_gains(tmp_path):
    """--controller (resolved.yaml of the run), a suite's override controller: alos_pid and
    auvpf compare's alos_pid run all take the vehicle's alos_pid gains of step 3."""
    path = _mission(tmp_path)
    res = runner().invoke(main, ["run", str(path), "--controller", "alos_pid", "-o", str(tmp_path / "o"),
                                 "--no-plots"])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert "its vehicle's gains_for.alos_pid" in res.stderr
    resolved = yaml.safe_load((tmp_path / "o" / "resolved.yaml").read_text())
    assert resolved["controller"] == "alos_pid" and resolved["gains"] == LAUV_ALOS.model_dump(mode="json")

    from auvpf.batch import load_suite

    suite = tmp_path / "s.yaml"
    suite.write_text(yaml.safe_dump({"scenarios": [{"name": "a", "mission": str(path),
                                                    "overrides": {"controller": "alos_pid"}}]}))  # fmt: skip
    loaded = load_suite(suite)
    assert loaded.scenarios[0].mission.gains == LAUV_ALOS
    assert any("its vehicle's gains_for.alos_pid" in n for n in loaded.notes)

    tasks, notes = comparison._tasks(load_mission(path), ("do_pan", "alos_pid"), 0, 0, None)
    assert [t.mission.gains for t in tasks] == [load_gains(GAINS / "lauv.yaml"), LAUV_ALOS]
    assert len(notes) == 1


def test_two_sets_of_the_same_gains_are_refused(tmp_path):
    path = _mission(tmp_path, controller="alos_pid", gains_for={"do_pan": str(GAINS / "remus100.yaml")})
    line = path.read_text().splitlines().index(f"gains: {GAINS / 'lauv.yaml'}") + 1
    with pytest.raises(ConfigError) as err:
        load_mission(path)
    assert err.value.messages == [
        f"{path}: gains: these gains are for controller do_pan, but the mission's controller is alos_pid, and "
        f"gains_for.do_pan gives do_pan's gains too (expected gains of alos_pid, or one set of do_pan's) (line {line})"
    ]


def test_a_vehicle_copied_without_its_gains_files_still_serves_missions_with_gains(tmp_path):
    """The vehicle's gains_for files are read when the rule needs one: a copied vehicle file
    whose gains files did not come along is fine until then, and then names the file."""
    (tmp_path / "vehicles").mkdir()
    copy = tmp_path / "vehicles" / "lauv.yaml"
    copy.write_text((VEHICLES / "lauv.yaml").read_text())
    path = _mission(tmp_path, vehicle="lauv")
    data = yaml.safe_load(path.read_text())
    data["vehicle"] = str(copy)
    path.write_text(yaml.safe_dump(data))
    m = load_mission(path)
    with pytest.raises(ConfigError) as err:
        with_controller(m, "alos_pid")
    (msg,) = err.value.messages
    assert msg.startswith("controller alos_pid: its vehicle's gains_for.alos_pid: file not found") or (
        "controller alos_pid: its vehicle's gains_for.alos_pid: " in msg
    ), msg


def test_a_vehicle_that_is_a_list_is_a_message_not_an_attribute_error(tmp_path):
    """Found by test_fuzz_missions (document {'vehicle': [None]}): the gains rule looked
    up the vehicle's gains_for with .get on a list."""
    from auvpf.config import mission_from_mapping

    with pytest.raises(ConfigError) as exc:
        mission_from_mapping({"vehicle": [None]}, tmp_path / "m.yaml")
    assert any(m.startswith(f"{tmp_path / 'm.yaml'}: vehicle: ") for m in exc.value.messages), exc.value.messages
