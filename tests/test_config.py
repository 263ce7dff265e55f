"""Mission loading (auvpf.config): the shipped files load, and every kind of bad input
gives its exact one-line message ``FILE: field.path: what is wrong (...) (line N)``."""

from __future__ import annotations

import math
import re
import typing

import pytest
import yaml
from pydantic import BaseModel
from pydantic_core import PydanticCustomError

from auvpf import config
from auvpf.config import (
    BASE_BYTES,
    MEMORY_BUDGET,
    OUTPUT_COLUMNS,
    ROW_PEAK_BYTES,
    ConfigError,
    Helix,
    Mission,
    load_file,
    load_mission,
    mission_from_mapping,
    mission_schema,
    resolved_mission_dict,
)
from auvpf.config.base import Num, Vec3, _Strict
from auvpf.config.messages import _problems, close_key, known_keys
from auvpf.config.simulation import _fits_memory
from helpers import HELIX, ROOT
from mission_files import GAINS, VEHICLE, helix_text, line_of, write_mission


def messages(path) -> list[str]:
    """The messages of the ConfigError that loading ``path`` must raise."""
    with pytest.raises(ConfigError) as info:
        load_mission(path)
    assert str(info.value) == "\n".join(info.value.messages)
    return info.value.messages


# --------------------------------------------------------------------------- good files
def test_shipped_helix_mission_loads_as_section_13_7():
    m = load_mission(HELIX)
    assert m.name == "helix"
    assert m.path.type == "helix" and m.path.radius == 90.0 and m.path.dz_per_rad == 3.0
    assert m.initial.position == [-145.0, -15.0, -5.0]
    assert m.initial.attitude == [0.0, 0.2, 0.5]
    assert m.vehicle.name == "stand-in"
    assert m.gains.k1 == 0.5 and m.gains.K2 == [0.05, 0.05, 0.05]
    assert m.simulation.duration == 400.0 and m.simulation.output_step == 0.1
    assert m.simulation.method == "bs3" and m.simulation.n_outputs == 4000
    assert (m.simulation.rtol, m.simulation.atol) == (1e-6, 1e-6)
    # chapter preset: tau_E,u = 0.2 m11 (1 + 0.1 sin(0.2 t)) -> bound 0.2 * 215 * 1.1 N
    assert m.disturbance_bound()[0] == pytest.approx(0.2 * 215.0 * 1.1, rel=1e-12)


def test_resolved_mission_round_trips_through_yaml_bit_for_bit(tmp_path):
    """resolved.yaml must reload to the very same floats (yaml.safe_dump writes repr)."""
    text = helix_text().replace("  radius: 90.0", "  radius: 90.10000000000001")
    text = text.replace("chi1: 0.8", f"chi1: {0.1 + 0.2!r}").replace("chi3: 0.5", "chi3: 1.0e-07")
    first = resolved_mission_dict(load_mission(write_mission(tmp_path, text)))
    again = write_mission(tmp_path, yaml.safe_dump(first, sort_keys=False), "resolved.yaml")
    second = resolved_mission_dict(load_mission(again))
    assert second == first
    assert second["path"]["radius"].hex() == (90.10000000000001).hex()
    assert second["speed"]["chi1"].hex() == (0.1 + 0.2).hex()
    assert second["speed"]["chi3"] == 1e-7
    assert second["path"]["start_angle"] == math.pi


def test_resolved_mission_omits_an_unset_u_approach_max_and_keeps_a_set_one(tmp_path):
    """Keys added later are left out of resolved.yaml while unset (current, actuators,
    gains_for, gains.u_approach_max), so that the file stays as it was before them; a set
    bound is written and reloads to the same mission."""
    plain = resolved_mission_dict(load_mission(HELIX))
    assert "u_approach_max" not in plain["gains"] and "current" not in plain and "actuators" not in plain
    assert "null" not in yaml.safe_dump(plain["gains"]), "no other gains key is written as null"
    (tmp_path / "gains.yaml").write_text(GAINS.read_text() + "u_approach_max: 8.0\n")
    bounded = load_mission(write_mission(tmp_path, helix_text().replace(GAINS.as_posix(), "gains.yaml")))
    d = resolved_mission_dict(bounded)
    assert d["gains"]["u_approach_max"] == 8.0
    assert {k: v for k, v in d["gains"].items() if k != "u_approach_max"} == plain["gains"]
    again = load_mission(write_mission(tmp_path, yaml.safe_dump(d, sort_keys=False), "resolved.yaml"))
    assert again.gains == bounded.gains
    reloaded = load_mission(write_mission(tmp_path, yaml.safe_dump(plain, sort_keys=False), "plain.yaml"))
    assert reloaded.gains.u_approach_max is None and reloaded.gains == load_mission(HELIX).gains


# --------------------------------------------------------------------------- bad files
def test_unknown_key_is_rejected_with_its_line(tmp_path):
    text = helix_text().replace("  radius: 90.0", "  radius: 90.0\n  radiuss: 3.0")
    path = write_mission(tmp_path, text)
    n = line_of(text, "radiuss")
    assert messages(path) == [f"{path}: path.radiuss: unknown key (did you mean 'radius'?) (line {n})"]


def test_unknown_keys_get_the_close_known_key_of_their_own_mapping(tmp_path):
    """difflib against the keys of the mapping the key is in (issue 9), in missions,
    vehicles and gains; no hint when no key is close."""
    vehicle = tmp_path / "v.yaml"
    vehicle.write_text(VEHICLE.read_text().replace("m11:", "m_11:"))
    gains = tmp_path / "g.yaml"
    gains.write_text(GAINS.read_text().replace("delta_e:", "delta_E:"))
    text = (helix_text().replace("duration: 400.0", "duraton: 400.0").replace("  preset: chapter", "  presett: chapter")
            .replace(VEHICLE.as_posix(), "v.yaml").replace(GAINS.as_posix(), "g.yaml")
            .replace("kind: path_following", "kind: path_following\ninital: {}"))  # fmt: skip
    path = write_mission(tmp_path, text)
    got = messages(path)
    v, g = vehicle.read_text(), gains.read_text()
    assert got[:4] == [
        f"{vehicle}: m_11: unknown key (did you mean 'm11'?) (line {line_of(v, 'm_11:')})",
        f"{vehicle}: m11: missing required field",
        f"{gains}: delta_E: unknown key (did you mean 'delta_e'?) (line {line_of(g, 'delta_E:')})",
        f"{gains}: delta_e: missing required field",
    ]
    assert f"{path}: inital: unknown key (did you mean 'initial'?) (line {line_of(text, 'inital:')})" in got
    assert (
        f"{path}: disturbance.presett: unknown key (did you mean 'preset'?) (line {line_of(text, 'presett:')})" in got
    )
    assert (
        f"{path}: simulation.duraton: unknown key (did you mean 'duration'?) (line {line_of(text, 'duraton:')})" in got
    )


def test_known_keys_follow_unions_lists_and_mappings():
    from auvpf.batch import Suite

    assert "duration" in known_keys(Mission, ("simulation", "bs3"))
    assert "rtol" not in known_keys(Mission, ("simulation", "rk4"))
    assert known_keys(Mission, ("path", "helix")) == list(Helix.model_fields)
    assert "amplitude" in known_keys(Mission, ("disturbance", "axes", "u", "sinusoids", 0))
    assert known_keys(Suite, ("scenarios", 3)) == ["name", "mission", "overrides", "runs", "seed",
                                                         "dispersion", "expectations"]  # fmt: skip


def test_unknown_top_level_key_is_rejected(tmp_path):
    text = helix_text().replace("kind: path_following", "kind: path_following\ncolour: yellow")
    path = write_mission(tmp_path, text)
    n = line_of(text, "colour")
    assert messages(path) == [f"{path}: colour: unknown key (not part of the schema) (line {n})"]


def test_unknown_key_in_a_vehicle_file_names_that_file(tmp_path):
    vehicle = VEHICLE.read_text() + "m77: 1.0\n"
    vpath = tmp_path / "vehicle.yaml"
    vpath.write_text(vehicle)
    text = helix_text().replace(VEHICLE.as_posix(), "vehicle.yaml")
    path = write_mission(tmp_path, text)
    n = len(vehicle.splitlines())
    assert messages(path) == [f"{vpath}: m77: unknown key (not part of the schema) (line {n})"]


def test_wrong_type_is_reported_with_what_was_received(tmp_path):
    text = helix_text().replace("duration: 400.0", "duration: long")
    path = write_mission(tmp_path, text)
    n = line_of(text, "duration:")
    assert messages(path) == [f"{path}: simulation.duration: must be a plain number, in s (got 'long') (line {n})"]


def test_wrong_type_inside_a_list_names_the_item(tmp_path):
    text = helix_text().replace("position: [-145.0,", "position: [west,")
    path = write_mission(tmp_path, text)
    n = line_of(text, "position:")
    assert messages(path) == [f"{path}: initial.position.0: must be a plain number, in m (got 'west') (line {n})"]


def test_missing_field_points_at_its_section(tmp_path):
    text = re.sub(r"(?m)^  chi3:.*\n", "", helix_text())
    path = write_mission(tmp_path, text)
    n = line_of(text, "speed:")
    assert messages(path) == [f"{path}: speed.chi3: missing required field (line {n})"]


def test_missing_vehicle_file_is_reported_with_the_other_problems(tmp_path):
    text = helix_text().replace(VEHICLE.as_posix(), "no-such-vehicle.yaml").replace("chi1: 0.8", "chi1: 0")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: vehicle: file not found: {tmp_path / 'no-such-vehicle.yaml'} "
        f"(expected an existing vehicle file or a shipped vehicle's name: lauv, remus100-fossen, remus100, stand-in; "
        f"a relative path is from the folder of the file that names it, {tmp_path}) (line {line_of(text, 'vehicle:')})",
        f"{path}: speed.chi1: must be > 0 (got 0) (line {line_of(text, 'chi1:')})",
    ]


def test_a_file_name_with_a_control_character_is_escaped_in_its_message(tmp_path):
    """A record separator in a referenced file name would split the message in two lines
    (str.splitlines): it is shown escaped (found by tests/test_fuzz_missions.py)."""
    text = helix_text().replace(VEHICLE.as_posix(), '"\\x1e"')  # YAML's escape of U+001E
    path = write_mission(tmp_path, text)
    msg = messages(path)[0]
    assert msg == (f"{path}: vehicle: file not found: {tmp_path}/\\x1e (expected an existing vehicle file or a "
                   f"shipped vehicle's name: lauv, remus100-fossen, "
                   f"remus100, stand-in; a relative path is from the folder of the file "
                   "that names it, "
                   f"{tmp_path}) (line {line_of(text, 'vehicle:')})")  # fmt: skip
    assert len(msg.splitlines()) == 1


def test_missing_mission_file(tmp_path):
    path = tmp_path / "absent.yaml"
    assert messages(path) == [f"{path}: file not found (expected an existing mission file)"]


def test_yaml_syntax_error_gives_line_and_column(tmp_path):
    path = write_mission(tmp_path, "name: x\nkind: [path_following\n")
    assert messages(path) == [
        f"{path}: YAML syntax error: expected ',' or ']', but got '<stream end>' (line 3, column 1)"
    ]


def test_top_level_must_be_a_mapping(tmp_path):
    path = write_mission(tmp_path, "- 1\n- 2\n")
    assert messages(path) == [f"{path}: (top level): must be a mapping of keys (got a list of 2 entries)"]


def test_vertical_line_path_is_refused(tmp_path):
    text = re.sub(
        r"(?m)^path:\n(?:  .*\n)+",
        "path:\n  type: line\n  start: [0.0, 0.0, 0.0]\n  end: [0.0, 0.0, 10.0]\n",
        helix_text(),
    )
    path = write_mission(tmp_path, text)
    n = line_of(text, "path:")
    assert messages(path) == [
        f"{path}: path: the line is vertical, which breaks Assumption 13.1 (13.14) "
        f"(expected a horizontal component > 0) (line {n})"
    ]


def test_pitch_at_the_singularity_is_refused(tmp_path):
    text = helix_text().replace("attitude: [0.0, 0.2, 0.5]", "attitude: [0.0, 1.6, 0.5]")
    path = write_mission(tmp_path, text)
    n = line_of(text, "attitude:")
    assert messages(path) == [
        f"{path}: initial.attitude: theta = 1.6 rad is at or beyond pi/2, where J2 (13.2) is "
        f"singular (expected |theta| < 1.5708) (line {n})"
    ]


def test_output_step_must_be_a_multiple_of_step(tmp_path):
    text = re.sub(r"(?m)^  step: .*$", "  step: 0.03", helix_text(step=0.0005))
    path = write_mission(tmp_path, text)
    n = line_of(text, "output_step:")
    assert messages(path) == [
        f"{path}: simulation.output_step: must be a whole multiple of step = 0.03 s (got 0.1 s) (line {n})"
    ]


def test_every_problem_is_reported_at_once(tmp_path):
    text = helix_text().replace("radius: 90.0", "radius: 0").replace("duration: 400.0", "duration: -1")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: path.radius: must be > 0 (got 0) (R > 0 keeps the helix regular, Assumption 13.1, "
        f"13.14) (line {line_of(text, 'radius:')})",
        f"{path}: simulation.duration: must be > 0 (got -1) (line {line_of(text, 'duration:')})",
    ]


def test_problems_in_a_referenced_file_and_in_the_mission_come_together(tmp_path):
    (tmp_path / "gains.yaml").write_text("k1: 0.5\n")
    text = helix_text().replace(GAINS.as_posix(), "gains.yaml").replace("radius: 90.0", "radius: -3")
    path = write_mission(tmp_path, text)
    got = messages(path)
    gains = tmp_path / "gains.yaml"
    assert got[0] == f"{gains}: delta_e: missing required field"
    assert all(m.startswith(f"{gains}: ") for m in got[:-1])
    assert got[-1] == (
        f"{path}: path.radius: must be > 0 (got -3) (R > 0 keeps the helix regular, Assumption 13.1, "
        f"13.14) (line {line_of(text, 'radius:')})"
    )


def _sub(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, f"{old!r} should occur once"
    return text.replace(old, new)


def test_empty_file_says_so_and_never_nonetype(tmp_path):
    for text in ("", "# only a comment\n"):
        path = write_mission(tmp_path, text)
        assert messages(path) == [f"{path}: (top level): empty file (expected a mapping of keys)"]


def test_empty_value_is_nothing_not_nonetype(tmp_path):
    text = _sub(helix_text(), "  radius: 90.0", "  radius:")
    path = write_mission(tmp_path, text)
    assert messages(path) == [f"{path}: path.radius: must be a number (got nothing) (line {line_of(text, 'radius:')})"]


@pytest.mark.parametrize(
    "old, new, field, got",
    [
        ("  radius: 90.0", "  radius: true", "path.radius", "true"),
        ("duration: 400.0", "duration: '400'", "simulation.duration", "'400'"),  # text: 'a plain number, in s'
        ("chi1: 0.8", "chi1: [0.8]", "speed.chi1", "a list of 1 entry"),
        ("chi1: 0.8", "chi1: 2024-01-01", "speed.chi1", "date 2024-01-01"),
    ],
)
def test_booleans_strings_and_others_are_not_numbers(tmp_path, old, new, field, got):
    text = _sub(helix_text(), old, new)
    path = write_mission(tmp_path, text)
    n = line_of(text, new.strip())
    plain = "a plain number, in s" if got.startswith("'") else "a number"
    assert messages(path) == [f"{path}: {field}: must be {plain} (got {got}) (line {n})"]


def test_ints_and_exponents_without_a_dot_are_numbers(tmp_path):
    text = _sub(helix_text(step=0.0005), "duration: 400.0", "duration: 4")
    text = _sub(text, "  step: 0.0005", "  step: 5e-4")
    text = _sub(text, "  radius: 90.0", "  radius: 9E1")
    m = load_mission(write_mission(tmp_path, text))
    assert (m.simulation.duration, m.simulation.step, m.path.radius) == (4.0, 5e-4, 90.0)


def test_a_key_given_twice_is_refused_with_both_lines(tmp_path):
    text = _sub(helix_text(), "  radius: 90.0", "  radius: 90.0\n  radius: 80.0")
    path = write_mission(tmp_path, text)
    first = line_of(text, "radius: 90.0")
    assert messages(path) == [
        f"{path}: path.radius: key given twice, on lines {first} and {first + 1} (expected each key once) "
        f"(line {first + 1})"
    ]


def test_a_merge_key_may_be_overridden(tmp_path):
    text = _sub(helix_text(), "speed:", "base: &b {chi1: 0.5}\nspeed:\n  <<: *b")
    path = write_mission(tmp_path, text)
    assert messages(path) == [f"{path}: base: unknown key (not part of the schema) (line {line_of(text, 'base:')})"]


@pytest.mark.parametrize(
    "old, new, field, text_",
    [
        ("  type: helix", "  type: spiral", "path.type", "unknown path type 'spiral' (expected 'helix' or 'line')"),
        ("  type: helix\n", "", "path.type", "missing required field (expected 'helix' or 'line')"),
        (
            "turn: counterclockwise",
            "turn: left",
            "path.turn",
            "must be one of 'clockwise', 'counterclockwise' (got 'left')",
        ),
        (
            "kind: path_following",
            "kind: tour",
            "kind",
            "must be one of 'path_following', 'parking', 'waypoints' (got 'tour')",
        ),
        ("centre: [0.0, 0.0, 0.0]", "centre: [0.0, 0.0]", "path.centre", "must have exactly 3 entries (got 2)"),
        ("centre: [0.0, 0.0, 0.0]", "centre: [0, 0, 0, 0]", "path.centre", "must have exactly 3 entries (got 4)"),
        ("centre: [0.0, 0.0, 0.0]", "centre: 0", "path.centre", "must be a list (got 0)"),
        ("preset: chapter", "preset: storm", "disturbance.preset", "must be one of 'chapter', 'none' (got 'storm')"),
        ("preset: chapter", "preset: chapter\n  scale: .inf", "disturbance.scale", "must be a finite number (got inf)"),
        ("preset: chapter", "preset: chapter\n  scale: .nan", "disturbance.scale", "must be a finite number (got nan)"),
        (
            "preset: chapter",
            "axes: {x: {bias: 1}}",
            "disturbance.axes.x",
            "must be one of 'u', 'v', 'w', 'p', 'q', 'r' (got 'x')",
        ),
        ("name: helix", "name: 'my run'", "name", "must contain only letters, digits, '_', '.' and '-' (got 'my run')"),
        ("name: helix", "name: '..'", "name", "must not be only dots (got '..') (expected a folder name)"),
        ("u0_star: 5.0", "u0_star: 0", "speed.u0_star", "must be non-zero (got 0) (13.44 needs u0* != 0)"),
        ("chi1: 0.8", "chi1: 1", "speed.chi1", "must be < 1 (got 1)"),
    ],
)
def test_each_kind_of_bad_value_has_its_plain_message(tmp_path, old, new, field, text_):
    text = _sub(helix_text(), old, new)
    path = write_mission(tmp_path, text)
    n = line_of(text, new.strip().splitlines()[-1] if new else "path:")
    assert messages(path) == [f"{path}: {field}: {text_} (line {n})"]


def test_vehicle_given_as_something_else(tmp_path):
    text = _sub(helix_text(), VEHICLE.as_posix(), "5")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: vehicle: must be a mapping of vehicle keys or the path of a vehicle file (got 5) "
        f"(line {line_of(text, 'vehicle:')})"
    ]


def _vehicle_file(tmp_path, **values) -> tuple:
    text = VEHICLE.read_text()
    for key, value in values.items():
        text, n = re.subn(rf"(?m)^{key}: .*$", f"{key}: {value}", text)
        assert n == 1, key
    vpath = tmp_path / "vehicle.yaml"
    vpath.write_text(text)
    mission = write_mission(tmp_path, _sub(helix_text(), VEHICLE.as_posix(), "vehicle.yaml"))
    return vpath, text, mission


def test_the_physical_conditions_of_the_proof_each_have_a_message(tmp_path):
    vpath, text, mission = _vehicle_file(tmp_path, m11=0, m55=-80, d11=0, d22=-1, d44=0, d_v3=0, d_w3=-2.5)
    n = lambda key: line_of(text, f"{key}:")  # noqa: E731
    assert messages(mission) == [
        f"{vpath}: m11: must be > 0 (got 0) (masses and inertias are positive, 13.3) (line {n('m11')})",
        f"{vpath}: m55: must be > 0 (got -80) (masses and inertias are positive, 13.3) (line {n('m55')})",
        f"{vpath}: d11: must be > 0 (got 0) (the proof needs d11 > 0, 13.70) (line {n('d11')})",
        f"{vpath}: d22: must be > 0 (got -1) (the proof needs d22 > 0, 13.88) (line {n('d22')})",
        f"{vpath}: d44: must be > 0 (got 0) (the proof needs D20 = diag(d44, d55, d66) > 0, 13.64) (line {n('d44')})",
        f"{vpath}: d_v3: must be > 0 (got 0) (the proof needs d_v3 > 0, 13.87) (line {n('d_v3')})",
        f"{vpath}: d_w3: must be > 0 (got -2.5) (the proof needs d_w3 > 0, 13.87) (line {n('d_w3')})",
    ]


def test_inline_vehicle_problems_carry_the_mission_path_and_line(tmp_path):
    inline = "\n".join(f"  {line}" for line in VEHICLE.read_text().splitlines() if line and not line.startswith("#"))
    text = _sub(helix_text(), f"vehicle: {VEHICLE.as_posix()}", "vehicle:\n" + inline.replace("d66: 50.0", "d66: 0"))
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: vehicle.d66: must be > 0 (got 0) (the proof needs D20 = diag(d44, d55, d66) > 0, 13.64) "
        f"(line {line_of(text, 'd66:')})"
    ]


@pytest.mark.parametrize(
    "sim, field, text_",
    [
        ("step: 0", "simulation.step", "must be > 0 (got 0)"),
        ("step: -0.001", "simulation.step", "must be > 0 (got -0.001)"),
        ("step: 1.0e-9", "simulation.duration",
         "duration/step = 4e+11 RK4 steps is too many (expected at most 2e+08: raise step or shorten duration)"),
        ("duration: 1.0e-5", "simulation.duration", "must be at least one step (got 1e-05 s with step = 0.0005 s)"),
    ],
)  # fmt: skip
def test_simulation_step_and_size(tmp_path, sim, field, text_):
    key = sim.split(":")[0]
    text = re.sub(rf"(?m)^  {key}: .*$", f"  {sim}", helix_text(step=0.0005))
    path = write_mission(tmp_path, text)
    n = line_of(text, "duration:" if field.endswith("duration") else f"  {key}:")
    assert messages(path) == [f"{path}: {field}: {text_} (line {n})"]


def test_outputs_too_large_for_memory_name_rows_and_bytes(tmp_path):
    text = re.sub(r"(?m)^  duration: .*$", "  duration: 90000.0", helix_text())
    text = re.sub(r"(?m)^  output_step: .*$", "  output_step: 0.0005", text)
    path = write_mission(tmp_path, text)
    rows = 180_000_000 + 2
    size = 256 * 2**20 + rows * 1700
    assert messages(path) == [
        f"{path}: simulation.duration: the saved samples need {rows} rows: at 1700 bytes a row (their "
        f"{OUTPUT_COLUMNS} float64 columns and drawing the figures) + 256 MiB, the run needs about "
        f"{size:.3g} bytes ({size / 2**30:.3g} GiB) of memory (expected at most 4 GiB: raise output_step "
        f"or shorten duration) (line {line_of(text, 'duration:')})"
    ]


def test_the_memory_budget_is_the_largest_run_that_fits():
    """The budget counts BASE_BYTES + rows x ROW_PEAK_BYTES against MEMORY_BUDGET: the last
    row count accepted and the first refused."""
    fits = (MEMORY_BUDGET - BASE_BYTES) // ROW_PEAK_BYTES
    _fits_memory(fits)
    with pytest.raises(PydanticCustomError, match="the saved samples need"):
        _fits_memory(fits + 1)
    assert ROW_PEAK_BYTES > OUTPUT_COLUMNS * 8, "the saved arrays and more"


def test_memory_columns_are_the_real_outputs():
    from auvpf import layout
    from auvpf.layout import THETA_NAMES

    assert (
        OUTPUT_COLUMNS == len(layout.TRAJECTORY_COLUMNS) + 1 + len(THETA_NAMES) == 141
    )  # dist_path, current_x..z, tau_*_cmd included


def test_line_through_one_point_is_refused(tmp_path):
    text = re.sub(
        r"(?m)^path:\n(?:  .*\n)+",
        "path:\n  type: line\n  start: [1.0, 2.0, 3.0]\n  end: [1, 2, 3]\n",
        helix_text(),
    )
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: path: start and end coincide (expected two distinct points) (line {line_of(text, 'path:')})"
    ]


def test_errors_inside_a_referenced_file_have_its_own_lines(tmp_path):
    (tmp_path / "gains.yaml").write_text(_sub(GAINS.read_text(), "mu: 0.05", "mu: -0.05"))
    text = _sub(helix_text(), GAINS.as_posix(), "gains.yaml")
    path = write_mission(tmp_path, text)
    gains = tmp_path / "gains.yaml"
    assert messages(path) == [f"{gains}: mu: must be > 0 (got -0.05) (line {line_of(gains.read_text(), 'mu:')})"]


def test_referenced_file_with_a_yaml_error_or_empty(tmp_path):
    (tmp_path / "gains.yaml").write_text("k1: [0.5\n")
    (tmp_path / "vehicle.yaml").write_text("")
    text = _sub(_sub(helix_text(), GAINS.as_posix(), "gains.yaml"), VEHICLE.as_posix(), "vehicle.yaml")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{tmp_path / 'vehicle.yaml'}: (top level): empty file (expected a mapping of keys)",
        f"{tmp_path / 'gains.yaml'}: YAML syntax error: expected ',' or ']', but got '<stream end>' (line 2, column 1)",
    ]


def test_a_vehicle_file_is_not_a_mission(tmp_path):
    with pytest.raises(ConfigError) as info:
        load_mission(VEHICLE)
    assert info.value.messages == [
        f"{VEHICLE}: (top level): this is a vehicle file, not a mission (expected a mission file, with a 'kind' key)"
    ]


def test_load_file_tells_the_kinds_apart(tmp_path):
    assert load_file(HELIX)[0] == "mission"
    assert load_file(VEHICLE)[0] == "vehicle"
    assert load_file(GAINS)[0] == "gains"
    other = write_mission(tmp_path, "colour: red\n")
    with pytest.raises(ConfigError) as info:
        load_file(other)
    assert info.value.messages == [
        f"{other}: (top level): cannot tell what kind of file this is (expected a mission with a 'kind' key, "
        "a vehicle with 'm11', gains with 'k1' or a suite with 'scenarios')"
    ]


# --------------------------------------------------------------------------- schema
def _models() -> list[type[BaseModel]]:
    return [
        obj for name in config.__all__ if isinstance(obj := getattr(config, name), type) and issubclass(obj, BaseModel)
    ]


def _is_model(annotation) -> bool:
    return any(isinstance(a, type) and issubclass(a, BaseModel) for a in (annotation, *typing.get_args(annotation)))


def test_every_leaf_field_has_a_description_in_the_schema():
    """Units and frames live in the field descriptions (STYLE habit 3)."""
    missing = [
        f"{model.__name__}.{name}"
        for model in _models()
        for name, info in model.model_fields.items()
        if name != "type" and not _is_model(info.annotation) and not info.description
    ]
    assert missing == [], f"fields without a description: {missing}"


def test_schema_lists_the_mission_sections():
    schema = mission_schema()
    assert set(schema["properties"]) == set(Mission.model_fields)
    assert schema["additionalProperties"] is False


def test_the_reference_pages_document_every_mission_key():
    """docs/missions.md, vehicles.md and gains.md (generated: tests/test_reference.py)."""
    pages = "".join((ROOT / "docs" / f).read_text(encoding="utf-8") for f in ("missions.md", "vehicles.md", "gains.md"))
    undocumented = sorted({name for model in _models() for name in model.model_fields if f"`{name}`" not in pages})
    assert undocumented == [], f"docs/missions.md, vehicles.md, gains.md do not document: {undocumented}"


def test_schema_allows_a_file_path_for_vehicle_and_gains():
    props = mission_schema()["properties"]
    for key, ref in (("vehicle", "Vehicle"), ("nominal_vehicle", "Vehicle"), ("gains", "Gains")):
        options = props[key]["anyOf"]
        assert {"$ref": f"#/$defs/{ref}"} in options, key
        assert any(o.get("type") == "string" and "relative to the mission file" in o["description"] for o in options)
        assert props[key]["description"], key
    assert {"type": "null"} in props["nominal_vehicle"]["anyOf"]
    assert "Surge mass" in mission_schema()["$defs"]["Vehicle"]["properties"]["m11"]["description"]


def test_a_key_that_is_not_text_is_named_with_its_line(tmp_path):
    text = helix_text().replace("kind: path_following", "kind: path_following\nyes: 1")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: (top level): key true is not text (expected a key name) (line {line_of(text, 'yes:')})"
    ]


def test_union_members_are_merged_into_one_message():
    """For fields that take a number or a word, or a mapping or a list: one message,
    not one per member of the union, and the member that took the value speaks."""
    from typing import Literal

    from pydantic import Field, ValidationError

    class Part(_Strict):
        x: Num = Field(description="x")

    class Model(_Strict):
        s: Num | Literal["auto"] = Field(0.0, description="s")
        u: Part | Vec3 = Field([0, 0, 0], description="u")

    def problems(data):
        with pytest.raises(ValidationError) as info:
            Model.model_validate(data)
        return [(loc, text) for loc, _, text in _problems(info.value, data)]

    assert problems({"s": "x"}) == [(("s",), "must be a number or 'auto' (got 'x')")]
    assert problems({"u": 5}) == [(("u",), "must be a mapping of keys or a list (got 5)")]
    assert problems({"u": {"y": 1}}) == [(("u", "x"), "missing required field"),
                                         (("u", "y"), "unknown key (not part of the schema)")]  # fmt: skip
    assert problems({"u": ["a", 1, 2]}) == [(("u", 0), "must be a number (got 'a')")]


# --------------------------------------------------------------------------- integration method
@pytest.mark.parametrize(
    "old, new, field, text_",
    [
        ("  method: bs3", "  method: euler", "simulation.method",
         "unknown integration method 'euler' (expected 'rk4', 'dopri5' or 'bs3')"),
        ("  rtol: 1.0e-6 ", "  rtol: 0 ", "simulation.rtol", "must be >= 1e-13 (got 0)"),
        ("  rtol: 1.0e-6 ", "  rtol: 1.5 ", "simulation.rtol", "must be < 1 (got 1.5)"),
        ("  atol: 1.0e-6", "  atol: -1.0e-6", "simulation.atol", "must be > 0 (got -1e-06)"),
        ("  method: bs3", "  method: dopri5\n  step: 0.001", "simulation.step",
         "not a key of the adaptive methods bs3 and dopri5 (expected with method: rk4)"),
        ("  method: bs3", "  method: bs3\n  max_steps: 1.5", "simulation.max_steps", "must be an integer (got 1.5)"),
    ],
)  # fmt: skip
def test_adaptive_settings_are_checked(tmp_path, old, new, field, text_):
    text = _sub(helix_text(), old, new)
    path = write_mission(tmp_path, text)
    n = line_of(text, new.strip().splitlines()[-1])
    assert messages(path) == [f"{path}: {field}: {text_} (line {n})"]


@pytest.mark.parametrize(
    "old, new, field, text_",
    [
        ("  method: bs3", "  method: bs3\n  max_steps: 1.5", "simulation.max_steps", "must be an integer (got 1.5)"),
        (
            "  method: bs3",
            "  method: bs3\n  max_steps: 1.0e6",
            "simulation.max_steps",
            "must be an integer (got 1000000.0)",
        ),
        (
            "  method: bs3",
            "  method: bs3\n  max_steps: '100'",
            "simulation.max_steps",
            "must be an integer (got '100')",
        ),
        ("  method: bs3", "  method: bs3\n  max_steps: true", "simulation.max_steps", "must be an integer (got true)"),
    ],
)
def test_an_integer_field_says_integer_through_validate(tmp_path, old, new, field, text_):
    """An int field given a float, a string or a flag: 'must be an integer', not 'a number'."""
    from click.testing import CliRunner

    from auvpf.cli.app import main

    text = _sub(helix_text(), old, new)
    path = write_mission(tmp_path, text)
    res = CliRunner().invoke(main, ["validate", str(path)])
    assert (res.exit_code, res.output) == (
        2,
        f"{path}: {field}: {text_} (line {line_of(text, new.splitlines()[-1])})\n",
    )


def test_rk4_refuses_the_tolerances_of_adaptive_steps(tmp_path):
    text = _sub(helix_text(), "  method: bs3", "  method: rk4\n  step: 0.0005")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: simulation.{key}: not a key of method rk4 (expected with method: bs3 or dopri5) "
        f"(line {line_of(text, f'  {key}:')})"
        for key in ("rtol", "atol")
    ]


def test_an_unknown_speed_law_names_the_law(tmp_path):
    text = _sub(helix_text(), "  u0_star: 5.0", "  law: '13.5'\n  u0_star: 5.0")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: speed.law: unknown speed law '13.5' (expected '13.44' or '13.96') (line {line_of(text, 'law:')})"
    ]


def test_adaptive_defaults_and_output_times():
    text = _sub(helix_text(duration=1.05), "  rtol: 1.0e-6          # per-step error tolerances\n  atol: 1.0e-6\n", "")
    m = mission_from_mapping(yaml.safe_load(text), HELIX)
    sim = m.simulation
    assert (sim.method, sim.rtol, sim.atol, sim.first_step, sim.min_step, sim.max_steps) == (
        "bs3",
        1e-6,
        1e-6,
        1e-4,
        1e-8,
        100_000_000,
    )
    assert sim.n_outputs == 11, "samples at 0, 0.1, ..., 1.0 and the end, 1.05 s"
    assert sim.progress_total == 11


def test_a_file_name_with_a_control_character_keeps_the_message_on_one_line(tmp_path):
    path = write_mission(tmp_path, 'gains: "a\\rb"\n')
    got = messages(path)
    assert got[0] == (f"{path}: gains: file not found: {tmp_path}/a\\rb (expected an existing gains file or a shipped "
                      f"gains file's name: alos_pid-lauv, alos_pid-remus100, alos_pid, lauv, remus100, section-13.7, "
                      "stand-in; "
                      "a relative path is from the folder of the file that names it, "
                      f"{tmp_path}) (line 1)")  # fmt: skip
    assert all("\r" not in m for m in got)


@pytest.mark.parametrize("value", ["0.0", "-8.0"])
def test_u_approach_max_must_be_positive(tmp_path, value):
    """gains.u_approach_max (the optional bound of the approach term of u_d, 13.42): one
    line naming the file, the key, what is wrong and the line; unset, the chapter's term."""
    (tmp_path / "gains.yaml").write_text(GAINS.read_text() + f"u_approach_max: {value}\n")
    path = write_mission(tmp_path, _sub(helix_text(), GAINS.as_posix(), "gains.yaml"))
    gains = tmp_path / "gains.yaml"
    line = line_of(gains.read_text(), "u_approach_max:")
    assert messages(path) == [f"{gains}: u_approach_max: must be > 0 (got {value}) (line {line})"]
    assert load_mission(HELIX).gains.u_approach_max is None


def test_a_number_given_as_text_names_its_unit_and_long_or_short_keys_get_a_hint(tmp_path):
    """'7 min' for a duration says the unit it is read in (s); 'maximum' gets 'max', 'dur' 'duration'."""
    text = helix_text().replace("  duration:", "  dur: 4\n  duration:")
    text += "actuators: {tau_u: {maximum: 100}, tau_q: {max: 5, rate: '3 N m/s'}}\n"
    path = write_mission(tmp_path, text)
    got = messages(path)
    assert f"{path}: simulation.dur: unknown key (did you mean 'duration'?) (line {line_of(text, 'dur: 4')})" in got
    assert (
        f"{path}: actuators.tau_u.maximum: unknown key (did you mean 'max'?) (line {line_of(text, 'actuators')})" in got
    )
    assert (f"{path}: actuators.tau_q.rate: must be a plain number, in N/s (tau_u) or N m/s (moments) "
            f"(got '3 N m/s') (line {line_of(text, 'actuators')})") in got  # fmt: skip
    assert close_key("seed", ["speed", "steps"]) == "speed"  # difflib first (0.89)
    assert close_key("xy", ["x", "y"]) is None  # too short to be a prefix hint
