"""Mission loading (auvpf.config): the shipped files load, and every kind of bad input
gives its exact one-line message ``FILE: field.path: what is wrong (...) (line N)``."""

from __future__ import annotations

import math
import re
import typing

import pytest
import yaml
from pydantic import BaseModel

from auvpf import config
from auvpf.config import ConfigError, load_mission, mission_schema, resolved_mission_dict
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
    assert m.simulation.n_steps * m.simulation.step == pytest.approx(400.0, rel=1e-12)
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


# --------------------------------------------------------------------------- bad files
def test_unknown_key_is_rejected_with_its_line(tmp_path):
    text = helix_text().replace("  radius: 90.0", "  radius: 90.0\n  radiuss: 3.0")
    path = write_mission(tmp_path, text)
    n = line_of(text, "radiuss")
    assert messages(path) == [f"{path}: path.radiuss: unknown key (not part of the schema) (line {n})"]


def test_unknown_top_level_key_is_rejected(tmp_path):
    text = helix_text().replace("kind: path_following", "kind: path_following\ncolour: yellow")
    path = write_mission(tmp_path, text)
    n = line_of(text, "colour")
    assert messages(path) == [f"{path}: colour: unknown key (not part of the schema) (line {n})"]


def test_unknown_key_in_a_vehicle_file_names_that_file(tmp_path):
    vehicle = VEHICLE.read_text() + "m77: 1.0\n"
    vpath = tmp_path / "vehicle.yaml"
    vpath.write_text(vehicle)
    text = helix_text().replace(
        VEHICLE.as_posix(), "vehicle.yaml"
    )
    path = write_mission(tmp_path, text)
    n = len(vehicle.splitlines())
    assert messages(path) == [f"{vpath}: m77: unknown key (not part of the schema) (line {n})"]


def test_wrong_type_is_reported_with_what_was_received(tmp_path):
    text = helix_text().replace("duration: 400.0", "duration: long")
    path = write_mission(tmp_path, text)
    n = line_of(text, "duration:")
    assert messages(path) == [
        f"{path}: simulation.duration: Input should be a valid number, unable to parse string "
        f"as a number (got 'long') (line {n})"
    ]


def test_wrong_type_inside_a_list_names_the_item(tmp_path):
    text = helix_text().replace("position: [-145.0,", "position: [west,")
    path = write_mission(tmp_path, text)
    n = line_of(text, "position:")
    assert messages(path) == [
        f"{path}: initial.position.0: Input should be a valid number, unable to parse string "
        f"as a number (got 'west') (line {n})"
    ]


def test_missing_field_points_at_its_section(tmp_path):
    text = re.sub(r"(?m)^  chi3:.*\n", "", helix_text())
    path = write_mission(tmp_path, text)
    n = line_of(text, "speed:")
    assert messages(path) == [f"{path}: speed.chi3: missing required field (line {n})"]


def test_missing_vehicle_file(tmp_path):
    text = helix_text().replace(
        VEHICLE.as_posix(), "no-such-vehicle.yaml"
    )
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{tmp_path / 'no-such-vehicle.yaml'}: file not found (expected an existing vehicle file)"
    ]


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
    assert messages(path) == [f"{path}: top level must be a mapping of keys (got list)"]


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
        f"{path}: initial.attitude: |theta| must be < pi/2, where J2 (13.2) is singular "
        f"(expected |theta| < 1.5708) (line {n})"
    ]


def test_output_step_must_be_a_multiple_of_step(tmp_path):
    text = re.sub(r"(?m)^  step: .*$", "  step: 0.03", helix_text())
    path = write_mission(tmp_path, text)
    n = line_of(text, "simulation:")
    assert messages(path) == [
        f"{path}: simulation: output_step (0.1 s) must be a whole multiple of step (0.03 s) (line {n})"
    ]


def test_every_problem_is_reported_at_once(tmp_path):
    text = helix_text().replace("radius: 90.0", "radius: 0").replace("duration: 400.0", "duration: -1")
    path = write_mission(tmp_path, text)
    assert messages(path) == [
        f"{path}: path.radius: Input should be greater than 0 (got 0) (line {line_of(text, 'radius:')})",
        f"{path}: simulation.duration: Input should be greater than 0 (got -1) "
        f"(line {line_of(text, 'duration:')})",
    ]


def test_problems_in_a_referenced_file_and_in_the_mission_come_together(tmp_path):
    (tmp_path / "gains.yaml").write_text("k1: 0.5\n")
    text = helix_text().replace(
        GAINS.as_posix(), "gains.yaml"
    ).replace("radius: 90.0", "radius: -3")
    path = write_mission(tmp_path, text)
    got = messages(path)
    gains = tmp_path / "gains.yaml"
    assert got[0] == f"{gains}: delta_e: missing required field"
    assert all(m.startswith(f"{gains}: ") for m in got[:-1])
    assert got[-1] == f"{path}: path.radius: Input should be greater than 0 (got -3) (line {line_of(text, 'radius:')})"


# --------------------------------------------------------------------------- schema
def _models() -> list[type[BaseModel]]:
    return [
        obj
        for name in config.__all__
        if isinstance(obj := getattr(config, name), type) and issubclass(obj, BaseModel)
    ]


def _is_model(annotation) -> bool:
    return any(
        isinstance(a, type) and issubclass(a, BaseModel)
        for a in (annotation, *typing.get_args(annotation))
    )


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
    assert set(schema["properties"]) == set(config.Mission.model_fields)
    assert schema["additionalProperties"] is False


def test_readme_documents_every_mission_key():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    undocumented = sorted(
        {name for model in _models() for name in model.model_fields if f"`{name}`" not in readme}
    )
    assert undocumented == [], f"README.md does not document: {undocumented}"
