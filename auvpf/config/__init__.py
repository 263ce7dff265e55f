"""Mission, vehicle and gain files: pydantic schemas and YAML loading.

This is the outside world of auvpf, one module per concept: :mod:`.vehicle`,
:mod:`.gains`, :mod:`.path`, :mod:`.speed`, :mod:`.disturbance`, :mod:`.current`,
:mod:`.actuators`, :mod:`.sensing`, :mod:`.simulation` and :mod:`.mission` hold the schemas, with
:mod:`.torpedo` (the full plant's vehicle file, ``auvpf drive``) and :mod:`.schedule`
(its input schedule); :mod:`.nominal` derives the chapter's diagonal model from a full
one (``auvpf nominal``);
:mod:`.base` their common base and number types; :mod:`.yamlfile` the reading of YAML
files within limits; :mod:`.messages` the wording of every problem; :mod:`.loading`
the loading of files and the references between them. The names below are the public
ones; the rest live in their modules. Every field carries its unit and frame in its
description, so that they appear in the JSON Schema (`auvpf schema mission`).
Conventions: SI units, radians, earth frame north-east-down (z down), theta positive
nose up, body frame x forward, y starboard, z down.

Loading rules
-------------
* Unknown keys are rejected everywhere (``extra="forbid"``), and so is a key given
  twice in one mapping.
* Numbers are strict: an int or a float, finite; a boolean (``true``) or a string
  (``'400'``) is not a number.
* ``vehicle``, ``nominal_vehicle`` and ``gains`` are either an inline mapping or a
  path to a YAML file, relative to the mission file. Problems inside a referenced
  file are reported with that file's name and line numbers.
* The physical conditions that the chapter's proof uses are checked here: positive
  masses and inertias (13.3), positive linear damping (D20 > 0 in 13.64, d11 in
  13.70, d22, d33 in 13.88), d_v3, d_w3 > 0 (13.87), and a regular path (13.14).
* The run must fit: at most :data:`MAX_STEPS` RK4 steps, and a peak memory, counted
  from the saved rows (:data:`ROW_PEAK_BYTES`, :data:`BASE_BYTES`), of at most
  :data:`MEMORY_BUDGET` bytes.
* Input files are read within limits, enforced while reading and parsing (never after):
  a regular file (not a folder, FIFO or device) of at most :data:`MAX_FILE_BYTES`
  bytes, at most :data:`MAX_YAML_NODES` YAML values (:data:`MAX_VALUES` once aliases
  are expanded), :data:`MAX_YAML_DEPTH` levels of nesting and :data:`MAX_SCALAR_CHARS`
  characters in one value (:func:`read_text_file`, :func:`parse_yaml`).
* Every problem is reported at once, one line each, as
  ``FILE: field.path: what is wrong (what was expected) (line N)``, collected in a
  :class:`ConfigError`. The line is that of the key in the YAML text, where known.

The conversion from these models to the packed arrays of the numerical core happens
in one place only: :func:`auvpf.run.problem.build_problem`."""

from auvpf.config.actuators import INPUTS, ActuatorInput, Actuators
from auvpf.config.base import AXES, DIMENSIONLESS, ConfigError, StrictModel, field, printable, unit_of
from auvpf.config.disturbance import AxisDisturbance, Disturbance, Sinusoid
from auvpf.config.gains import (
    CONTROLLER_KINDS,
    DEFAULT_CONTROLLER,
    AlosPidGains,
    AutopilotBand,
    Gains,
    ReferenceFilter,
    SurgeBand,
)
from auvpf.config.loading import (
    file_kind,
    gains_rule,
    gains_schema,
    load_file,
    load_gains,
    load_mission,
    load_vehicle,
    mission_from_mapping,
    mission_schema,
    radian_warnings,
    resolve_path,
    resolved_mission_dict,
    switch_controller,
    vehicle_schema,
    with_controller,
    with_overrides,
)
from auvpf.config.messages import FILE_PARTS, format_errors, located
from auvpf.config.mission import Initial, Mission
from auvpf.config.nominal import derive_nominal
from auvpf.config.path import DEFAULT_CORNER_RADIUS, MAX_COORDINATE, MAX_WAYPOINTS, Helix, Line, Parking, Waypoints
from auvpf.config.schedule import Schedule, load_schedule
from auvpf.config.sensing import SENSOR_GROUPS, Sensing, SensorGroup, preset_names
from auvpf.config.simulation import (
    BASE_BYTES,
    MAX_STEPS,
    MEMORY_BUDGET,
    OUTPUT_COLUMNS,
    ROW_PEAK_BYTES,
    AdaptiveSimulation,
    Simulation,
)
from auvpf.config.speed import ArrivalSpeed, Speed
from auvpf.config.torpedo import TorpedoVehicle
from auvpf.config.vehicle import Vehicle
from auvpf.config.yamlfile import (
    MAX_FILE_BYTES,
    MAX_SCALAR_CHARS,
    MAX_VALUES,
    MAX_YAML_DEPTH,
    MAX_YAML_NODES,
    duplicate_keys,
    line_of,
    parse_yaml,
    read_text_file,
    read_yaml,
)

__all__ = [
    "read_yaml",
    "read_text_file",
    "parse_yaml",
    "line_of",
    "format_errors",
    "duplicate_keys",
    "located",
    "resolve_path",
    "StrictModel",
    "DIMENSIONLESS",
    "field",
    "unit_of",
    "FILE_PARTS",
    "ConfigError",
    "DEFAULT_CORNER_RADIUS",
    "MAX_COORDINATE",
    "MAX_WAYPOINTS",
    "printable",
    "Vehicle",
    "TorpedoVehicle",
    "derive_nominal",
    "Schedule",
    "load_schedule",
    "Gains",
    "AlosPidGains",
    "AutopilotBand",
    "SurgeBand",
    "ReferenceFilter",
    "CONTROLLER_KINDS",
    "DEFAULT_CONTROLLER",
    "switch_controller",
    "with_controller",
    "gains_rule",
    "Helix",
    "Line",
    "Initial",
    "Speed",
    "ArrivalSpeed",
    "Parking",
    "Waypoints",
    "Sinusoid",
    "AxisDisturbance",
    "Disturbance",
    "Simulation",
    "AdaptiveSimulation",
    "Mission",
    "AXES",
    "INPUTS",
    "ActuatorInput",
    "Actuators",
    "SENSOR_GROUPS",
    "SensorGroup",
    "Sensing",
    "preset_names",
    "MAX_FILE_BYTES",
    "MAX_YAML_NODES",
    "MAX_VALUES",
    "MAX_YAML_DEPTH",
    "MAX_SCALAR_CHARS",
    "MAX_STEPS",
    "MEMORY_BUDGET",
    "OUTPUT_COLUMNS",
    "ROW_PEAK_BYTES",
    "BASE_BYTES",
    "file_kind",
    "load_file",
    "load_mission",
    "load_vehicle",
    "load_gains",
    "mission_from_mapping",
    "mission_schema",
    "vehicle_schema",
    "with_overrides",
    "radian_warnings",
    "gains_schema",
    "resolved_mission_dict",
]
