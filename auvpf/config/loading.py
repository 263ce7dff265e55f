"""Loading mission, vehicle and gains files: the references between them (a file path,
relative to the file that names it, or an inline mapping), the gains rule that gives
every choice of controller its gains (:func:`gains_rule`), the resolved mission that
repeats a run (:func:`resolved_mission_dict`) and the JSON Schema of a mission file.
The conversion from these models to the packed arrays of the numerical core happens in
one place only: :func:`auvpf.run.problem.build_problem`."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import (
    BaseModel,
    ValidationError,
)

from auvpf import shipped
from auvpf.config.actuators import INPUTS
from auvpf.config.base import AXES, ConfigError
from auvpf.config.gains import CONTROLLER_KINDS, DEFAULT_CONTROLLER, GAINS_MODELS, AlosPidGains, Gains, gains_model
from auvpf.config.messages import _PARTS, Where, _messages, _problems
from auvpf.config.mission import Mission
from auvpf.config.sensing import SENSOR_GROUPS, SensingPreset
from auvpf.config.torpedo import TorpedoVehicle
from auvpf.config.vehicle import Vehicle
from auvpf.config.yamlfile import _display, _duplicates, _LinedDict, _read_yaml

__all__ = [
    "resolve_path",
    "load_vehicle",
    "load_gains",
    "gains_rule",
    "with_controller",
    "switch_controller",
    "OVERRIDE_OPTIONS",
    "radian_warnings",
    "with_overrides",
    "mission_from_mapping",
    "load_mission",
    "file_kind",
    "load_file",
    "resolved_mission_dict",
    "mission_schema",
    "vehicle_schema",
    "gains_schema",
]


def resolve_path(base: Path, name: str) -> Path:
    """The file ``name`` of a mission or a suite: as it is when absolute, else relative to
    the folder ``base`` (the folder of the file that names it)."""
    path = Path(name)
    return path if path.is_absolute() else base / path


# --------------------------------------------------------------------------- loading
def _load_model(path: Path, model: type[BaseModel], what: str) -> BaseModel:
    """Read ``path`` and validate it as ``model``; :class:`ConfigError` lists every problem.
    A gains file is validated as the gains model of its key ``controller``
    (:data:`auvpf.config.gains.GAINS_MODELS`; without the key, the default controller's)."""
    data = _read_yaml(path, what)
    if model is Gains and isinstance(data, dict) and data.get("controller") in CONTROLLER_KINDS:
        model = gains_model(data["controller"])
    if model is Vehicle and isinstance(data, dict) and data.get("plant") == "torpedo":
        model = TorpedoVehicle  # the full plant's vehicle file (auvpf.config.torpedo)
    problems = _duplicates(data)
    errors: list[str] = []
    values = dict(data) if isinstance(data, dict) else data
    if model in (Vehicle, TorpedoVehicle) and isinstance(data, dict):  # its gains_for: relative to the vehicle file
        values = _vehicle_gains_paths(values, path.parent)
    try:
        obj = model.model_validate(values)
    except ValidationError as exc:
        problems += _problems(exc, data, skip=_Placeholder, model=model)
        obj = None
    errors += _messages(problems, _display(path))
    if errors:
        raise ConfigError(errors)
    return obj


def load_vehicle(path: str | Path) -> Vehicle | TorpedoVehicle:
    """Read and validate a vehicle file (a path, or a shipped vehicle's name: ``remus100``;
    the chapter's diagonal one, or the full plant's with ``plant: torpedo``); raise
    :class:`ConfigError` listing every problem."""
    return _load_model(shipped.locate("vehicle", path), Vehicle, "vehicle")


def load_gains(path: str | Path) -> Gains | AlosPidGains:
    """Read and validate a gains file (a path, or a shipped gains file's name: ``remus100``);
    raise :class:`ConfigError` listing every problem."""
    return _load_model(shipped.locate("gains", path), Gains, "gains")


def _load_part(value: str, base: Path, model: type[BaseModel], what: str, field: str | tuple,
               line: int | None, mission_file: str, where: Where | None = None,
               ) -> tuple[BaseModel | None, list[str]]:  # fmt: skip
    """Validate the file that a mission's ``field`` refers to: (model or None, messages).
    ``value`` is a path, relative to ``base`` (the folder of the file that names it), or
    the name of a shipped file of its kind (``remus100``, :func:`auvpf.shipped.locate`)."""
    path = shipped.locate(what, value, base)
    shown = _display(path)
    try:
        is_file = path.is_file()
        exists = path.exists()
    except (OSError, ValueError):
        is_file = exists = False
    if not exists or not is_file:
        noun = "gains file" if what == "gains" else what
        text = (f"file not found: {shown} (expected an existing {what} file or a shipped {noun}'s name: "
                f"{shipped.names_text(what)}{_relative_text(value, base, where)})" if not exists
                else f"not a file: {shown} (expected a {what} file)")  # fmt: skip
        loc = field if isinstance(field, tuple) else (field,)
        return None, _messages([(loc, line, text)], mission_file, where=where)
    try:
        return _load_model(path, model, what), []
    except ConfigError as exc:
        return None, exc.messages


def _relative_text(value: str, base: Path, where: Where | None) -> str:
    """For a relative path that is not found: the folder it was resolved against."""
    if Path(value).is_absolute():
        return ""
    if where is not None:  # a mission built from options
        return f"; a relative path is from the current folder, {_display(Path.cwd())}"
    return f"; a relative path is from the folder of the file that names it, {_display(base.absolute())}"


_Placeholder = object()  # stands in for a referenced file that could not be loaded


def _kind_text(value: str, got: str, wanted: str) -> str:
    """The problem of a gains file for another controller than the mission's."""
    if wanted != DEFAULT_CONTROLLER:
        how = f"a gains file with 'controller: {wanted}', as {gains_model(wanted).DEFAULT_FILE}"
    else:
        others = " or ".join(f"'controller: {k}'" for k in CONTROLLER_KINDS if k != DEFAULT_CONTROLLER)
        how = f"a {wanted} gains file, without {others}, as {gains_model(wanted).DEFAULT_FILE}"
    return f"{value} holds gains for controller {got}, but the mission's controller is {wanted} (expected {how})"


def _kind_text_for(value: str, got: str, wanted: str) -> str:
    """The problem of a ``gains_for`` entry whose file holds another controller's gains."""
    return _kind_text(value, got, wanted).replace("the mission's controller is", "the key names")


def _kind_of(gains: Any) -> str:
    """The controller of a gains model or of a gains mapping (its key ``controller``)."""
    if isinstance(gains, BaseModel):
        return gains.controller
    return gains.get("controller", DEFAULT_CONTROLLER) if isinstance(gains, dict) else DEFAULT_CONTROLLER


def gains_rule(controller: str, gains: Any, gains_for: dict | None, vehicle: Any) -> tuple[Any, dict, str | None]:
    """The gains of ``controller``, by the one rule that every way of choosing a controller
    follows (the mission key ``controller``, ``--controller``, a suite's override
    ``controller``, ``auvpf compare``):

    1. the mission's ``gains``, if they are of that controller;
    2. else the mission's ``gains_for`` entry of that controller;
    3. else the ``gains_for`` entry of its vehicle (``vehicle``: the nominal vehicle, a
       Vehicle model or mapping): the gains tuned for that vehicle, as the shipped
       vehicle files give them;
    4. else the shipped gains of that controller (its gains model's ``DEFAULT_FILE``,
       tuned for the stand-in vehicle).

    ``gains`` and the entries of ``gains_for`` are models or mappings (None: none).
    Returns (the gains, the gains of the other controllers, the replaced ``gains`` kept
    under their controller, and a note for the user, None at steps 1 and 2).
    ConfigError (one line) when the shipped file of step 4 is missing."""
    others = dict(gains_for or {})
    if gains is not None and _kind_of(gains) == controller:
        return gains, others, None
    if gains is not None:
        others.setdefault(_kind_of(gains), gains)  # kept for a switch back
    mine = (f"the mission's gains are for {_kind_of(gains)}" if gains is not None
            else "the mission gives no gains")  # fmt: skip
    if controller in others:
        return others.pop(controller), others, None
    # a vehicle that is neither (vehicle: [null]) has its own error; no table of it here
    vehicle_table = vehicle.gains_for if isinstance(vehicle, Vehicle) else (
        vehicle.get("gains_for") if isinstance(vehicle, dict) else None)  # fmt: skip
    if isinstance(vehicle_table, dict) and vehicle_table.get(controller) is not None:
        entry = vehicle_table[controller]
        source = f"its vehicle's gains_for.{controller}"
        if isinstance(entry, str):  # a file, read now
            try:
                entry = load_gains(entry)
            except ConfigError as exc:
                raise ConfigError([f"controller {controller}: {source}: {exc.messages[0]}"]) from None
            if entry.controller != controller:
                raise ConfigError([f"controller {controller}: {source}: these gains are for controller "
                                   f"{entry.controller} (expected gains of {controller})"])  # fmt: skip
            source += f" ({_display(Path(vehicle_table[controller]))})"
        return entry, others, f"controller {controller}: {mine}; running with {source}"
    default = gains_model(controller).DEFAULT_FILE
    path = shipped.data_file(default)
    if path is None:
        raise ConfigError([
            f"controller {controller}: the default gains file {shipped.data_root() / default} is missing from "
            "this installation of auvpf (reinstall auvpf, or set controller and gains in the mission)"
        ])  # fmt: skip
    return (
        load_gains(path),
        others,
        f"controller {controller}: {mine}; running with the shipped {default} (auvpf init writes it)",
    )


def with_controller(mission: Mission, controller: str) -> tuple[Mission, str | None]:
    """``mission`` run by ``controller`` (a name of :data:`CONTROLLER_KINDS`), its gains by
    :func:`gains_rule`, and the rule's note (None when there is nothing to say): what
    ``--controller``, a suite's override ``controller`` and ``auvpf compare`` do.
    ConfigError (one line a problem) when the mission cannot take the controller."""
    if controller == mission.controller:
        return mission, None
    gains, _, note = gains_rule(controller, mission.gains, mission.gains_for, mission.nominal)
    try:
        return switch_controller(mission, controller, gains), note
    except ValidationError as exc:  # worded and filed under its field as a mission file's problems are
        problems = _problems(exc, {}, model=Mission)
        raise ConfigError(_messages(problems, f"{mission.name}: with controller {controller}")) from None


def switch_controller(mission: Mission, controller: str, gains: BaseModel | None = None) -> Mission:
    """``mission`` run by ``controller`` (a name of :data:`CONTROLLER_KINDS`): its gains
    kept when they are of that controller's kind, else ``gains`` (validated gains of that
    kind; required then), the replaced gains kept in ``gains_for`` under their controller.
    Validated again as a whole (ValidationError if it does not hold). The gains rule is
    :func:`with_controller`'s."""
    if controller == mission.controller:
        return mission
    others = dict(mission.gains_for or {})
    if mission.gains.controller != controller:
        if gains is None or gains.controller != controller:
            raise ValueError(f"switch_controller: gains of kind {controller} needed")
        others.pop(controller, None)
        others[mission.gains.controller] = mission.gains  # kept, for a switch back
    else:
        gains = mission.gains
    fields = {k: getattr(mission, k) for k in type(mission).model_fields}
    return Mission.model_validate({**fields, "controller": controller, "gains": gains, "gains_for": others or None})


_FULL_PLANT = (
    "{} is a full-plant vehicle file (plant: torpedo), which auvpf drive and auvpf nominal take; a "
    "mission takes the chapter's diagonal model (expected a vehicle file with the keys m11 ... d66, as "
    "auvpf nominal VEHICLE --speed U prints)"
)


def radian_warnings(model: BaseModel, loc: tuple = ()) -> list[tuple[tuple, str]]:
    """(field path, warning) for every angle of ``model`` (a field whose unit is ``rad``,
    :func:`auvpf.config.base.field`, the attitudes, headings and angles of every part)
    larger than 2 pi in magnitude: most likely degrees, as angles are in radians."""
    from auvpf.config.base import unit_of

    out: list[tuple[tuple, str]] = []
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        here = (*loc, name)
        if isinstance(value, BaseModel):
            out += radian_warnings(value, here)
        elif isinstance(value, dict):
            for k, v in value.items():
                if isinstance(v, BaseModel):
                    out += radian_warnings(v, (*here, k))
        elif unit_of(info) == "rad":  # not a path parameter s, rad on a helix but m on a line
            items = list(enumerate(value)) if isinstance(value, (list, tuple)) else [(None, value)]
            for i, v in items:
                if isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) > 2 * math.pi:
                    at = here if i is None else (*here, i)
                    out.append((at, f"{v:g} rad is more than 2 pi: angles are in radians ({v:g} degrees would "
                                    f"be {math.radians(v):.6g} rad)"))  # fmt: skip
    return out


OVERRIDE_OPTIONS = {"duration": "--duration", "current": "--current", "vehicle": "--vehicle"}
"""The overrides of :func:`with_overrides` and the option of ``auvpf run`` that gives each."""

_OVERRIDE_FIELDS = {("simulation", "duration"): "duration", ("current",): "current", ("vehicle",): "vehicle",
                    ("nominal_vehicle",): "vehicle"}  # fmt: skip


def with_overrides(mission: Mission, *, duration: float | None = None,
                   current: tuple[float, float, float] | list[float] | None = None,
                   vehicle: Vehicle | str | Path | None = None,
                   options: dict[str, str] | None = None) -> Mission:  # fmt: skip
    """``mission`` with some of its keys replaced, validated again as a whole (so that
    resolved.yaml records them and repeats the run): ``duration`` (s) its
    simulation.duration; ``current`` (north, east, down, m/s, NED) a constant current in
    place of its current, which the controller is not told about; ``vehicle`` (a Vehicle,
    a vehicle file or a shipped vehicle's name) its vehicle, which the controller then
    believes too (nominal_vehicle is dropped); its gains stay. None: kept.
    :class:`ConfigError` names the override as ``options`` calls it (default
    :data:`OVERRIDE_OPTIONS`, the options of ``auvpf run``)."""
    names = {**OVERRIDE_OPTIONS, **(options or {})}
    fields = {k: getattr(mission, k) for k in type(mission).model_fields}
    if duration is not None:
        fields["simulation"] = {**mission.simulation.model_dump(), "duration": duration}
    if current is not None:
        fields["current"] = {"model": "constant", "velocity": [float(v) for v in current]}
    if vehicle is not None:
        if not isinstance(vehicle, Vehicle):
            if not shipped.locate("vehicle", vehicle).exists():
                raise ConfigError([f"{names['vehicle']}: {_display(Path(vehicle))}: no such file, nor a shipped "
                                   f"vehicle (expected a vehicle file, or the name of a shipped one: "
                                   f"{shipped.names_text('vehicle')})"])  # fmt: skip
            try:
                vehicle = load_vehicle(vehicle)
            except ConfigError as exc:
                raise ConfigError([f"{names['vehicle']}: {m}" for m in exc.messages]) from None
        fields["vehicle"], fields["nominal_vehicle"] = vehicle, None

    def where(loc: tuple, text: str) -> str:
        for n in range(len(loc), 0, -1):
            if tuple(loc[:n]) in _OVERRIDE_FIELDS:
                return names[_OVERRIDE_FIELDS[tuple(loc[:n])]]
        return f"{mission.name}: " + ".".join(str(p) for p in loc)

    try:
        return Mission.model_validate(fields)
    except ValidationError as exc:
        shape = {k: v for k, v in fields.items() if isinstance(v, dict)}  # the overridden mappings, for the paths
        raise ConfigError(_messages(_problems(exc, shape, model=Mission), mission.name, where=where)) from None


def mission_from_mapping(data: dict, file: Path, where: Where | None = None, notes: list[str] | None = None) -> Mission:
    """Validate a mission mapping whose file references are relative to ``file``;
    raise :class:`ConfigError` listing every problem, those of referenced files first.
    ``where`` (a mission built from options) names each problem's option instead of
    ``FILE: field.path``. The gains of the mission's controller follow :func:`gains_rule`;
    where the rule says so, its note is appended to ``notes``."""
    file = Path(file)
    shown = _display(file)
    errors: list[str] = []
    base = file.parent
    resolved = dict(data)
    lines = data.lines if isinstance(data, _LinedDict) else {}
    for key, what in _PARTS.items():
        value = resolved.get(key)
        if isinstance(value, str):
            model = Vehicle if what == "vehicle" else Gains
            got, msgs = _load_part(value, base, model, what, key, lines.get(key), shown, where)
            if isinstance(got, TorpedoVehicle):
                msgs, got = _messages([((key,), lines.get(key), _FULL_PLANT.format(value))], shown, where=where), None
            errors.extend(msgs)
            # keep the key present so that "missing" is not reported on top
            resolved[key] = _Placeholder if got is None else got
        elif what == "vehicle" and isinstance(value, dict) and value.get("plant") == "torpedo":
            errors.extend(_messages([((key,), lines.get(key), _FULL_PLANT.format("the mapping"))], shown, where=where))
            resolved[key] = _Placeholder
        elif what == "vehicle" and isinstance(value, dict):  # inline: its gains_for relative to this file
            resolved[key] = _vehicle_gains_paths(value, base)
    table, msgs = _load_gains_table(data, base, shown, where)
    errors.extend(msgs)
    if table is not None:
        resolved["gains_for"] = table
    errors.extend(_apply_gains_rule(data, resolved, lines, shown, where, notes))
    problems = _duplicates(data)
    try:
        mission = Mission.model_validate(resolved)
    except ValidationError as exc:
        problems += _problems(exc, data, skip=_Placeholder, model=Mission)
        mission = None
    errors.extend(_messages(problems, shown, where=where))
    if errors:
        raise ConfigError(errors)
    return mission


def _apply_gains_rule(data: dict, resolved: dict, lines: dict, shown: str, where: Where | None,
                      notes: list[str] | None) -> list[str]:  # fmt: skip
    """Give ``resolved`` the gains of its controller by :func:`gains_rule` (messages of what
    stops it). Nothing is done while a part it needs could not be read (those problems
    are reported already) or the controller is unknown (the schema reports it)."""
    wanted = data.get("controller", DEFAULT_CONTROLLER)
    gains, table = resolved.get("gains"), resolved.get("gains_for")
    vehicle = resolved.get("nominal_vehicle") or resolved.get("vehicle")
    if wanted not in CONTROLLER_KINDS or gains is _Placeholder or vehicle is _Placeholder:
        return []
    if isinstance(table, dict) and (any(v is _Placeholder for v in table.values())
                                    or any(k not in CONTROLLER_KINDS for k in table)):  # fmt: skip
        return []
    if not (gains is None or isinstance(gains, (dict, BaseModel))) or not (table is None or isinstance(table, dict)):
        return []  # not a mapping: the schema says so
    kind = _kind_of(gains) if gains is not None else None
    if where is not None and kind is not None and kind != wanted and isinstance(data.get("gains"), str):
        # built from options: --gains names the file to use; of another controller it is a mistake
        text = _kind_text(data["gains"], kind, wanted)
        resolved["gains"] = _Placeholder  # reported here, not again by the schema
        return _messages([(("gains",), lines.get("gains"), text)], shown, where=where)
    if kind is not None and kind != wanted and kind in (table or {}):
        text = (
            f"these gains are for controller {kind}, but the mission's controller is {wanted}, and "
            f"gains_for.{kind} gives {kind}'s gains too (expected gains of {wanted}, or one set of {kind}'s)"
        )
        resolved["gains"] = _Placeholder  # reported here, not again by the schema
        return _messages([(("gains",), lines.get("gains"), text)], shown, where=where)
    try:
        gains, others, note = gains_rule(wanted, gains, table, vehicle)
    except ConfigError as exc:
        resolved["gains"] = _Placeholder
        return _messages([(("controller",), lines.get("controller"), exc.messages[0])], shown, where=where)
    resolved["gains"], resolved["gains_for"] = gains, others or None
    if note is not None and notes is not None:
        notes.append(note)
    return []


def _vehicle_gains_paths(vehicle: dict, base: Path) -> dict:
    """A vehicle mapping with the files of its ``gains_for`` made absolute (relative to
    ``base``, the folder of the file that holds the vehicle). They are read when the gains
    rule needs one (:func:`gains_rule`, step 3), so that a vehicle file copied without its
    gains files still serves every mission that gives its own gains."""
    table = vehicle.get("gains_for")
    if not isinstance(table, dict):
        return vehicle
    paths = {k: str(resolve_path(base, v)) if isinstance(v, str) else v for k, v in table.items()}
    return {**vehicle, "gains_for": paths}


def _load_gains_table(owner: dict, base: Path, shown: str, where: Where | None,
                      prefix: tuple = ()) -> tuple[dict | None, list[str]]:  # fmt: skip
    """The ``gains_for`` table of ``owner`` (a mission or a vehicle mapping) with the files
    it names loaded (relative to ``base``), and the messages of those that fail (their
    entries are placeholders); (None, []) without a table."""
    spec = owner.get("gains_for")
    if not isinstance(spec, dict):
        return None, []
    errors: list[str] = []
    table = dict(spec)
    inner = spec.lines if isinstance(spec, _LinedDict) else {}
    for name, value in spec.items():
        if isinstance(value, str):
            loc = (*prefix, "gains_for", name)
            got, msgs = _load_part(value, base, Gains, "gains", loc, inner.get(name), shown, where)
            if got is not None and name in CONTROLLER_KINDS and got.controller != name:
                msgs = _messages([(loc, inner.get(name), _kind_text_for(value, got.controller, name))],
                                 shown, where=where)  # fmt: skip
                got = None
            errors.extend(msgs)
            table[name] = _Placeholder if got is None else got
    return table, errors


def load_mission(path: str | Path, notes: list[str] | None = None) -> Mission:
    """Read and validate a mission file; raise :class:`ConfigError` listing every problem.
    The notes of the gains rule (:func:`gains_rule`) are appended to ``notes``."""
    path = shipped.locate("mission", path)
    data = _read_yaml(path, "mission")
    kind = file_kind(data)
    if kind in ("vehicle", "gains"):
        raise ConfigError([
            f"{_display(path)}: (top level): this is a {kind} file, not a mission "
            "(expected a mission file, with a 'kind' key)"
        ])  # fmt: skip
    mission = mission_from_mapping(data, path, notes=notes)
    if notes is not None:
        notes += [f"{'.'.join(map(str, loc))}: {text}" for loc, text in radian_warnings(mission)]
    return mission


def file_kind(data: dict) -> str | None:
    """What a top-level mapping is taken for: ``"mission"`` if it has a ``kind`` key,
    else ``"vehicle"`` if it has ``m11`` or ``plant: torpedo``, ``"gains"`` if it has ``k1``,
    ``"sensing preset"`` if its keys are all sensor groups (config.sensing), else None."""
    if "kind" in data:
        return "mission"
    if "m11" in data or data.get("plant") == "torpedo":
        return "vehicle"
    if "k1" in data or data.get("controller") in CONTROLLER_KINDS:
        return "gains"
    if data and all(key in SENSOR_GROUPS for key in data):
        return "sensing preset"
    return None


def load_file(path: str | Path) -> tuple[str, BaseModel]:
    """Read a mission, vehicle or gains file, telling them apart by :func:`file_kind`:
    (kind, validated model). :class:`ConfigError` lists every problem."""
    path = shipped.locate_any(path, ("mission", "vehicle", "gains"))
    data = _read_yaml(path, "mission, vehicle or gains")
    kind = file_kind(data)
    if kind == "mission":
        return kind, mission_from_mapping(data, path)
    if kind is None:
        raise ConfigError([
            f"{_display(path)}: (top level): cannot tell what kind of file this is "
            "(expected a mission with a 'kind' key, a vehicle with 'm11', gains with 'k1' or a suite with "
            "'scenarios')"
        ])  # fmt: skip
    if kind == "sensing preset":
        return kind, _load_model(path, SensingPreset, kind)
    return kind, _load_model(path, Vehicle if kind == "vehicle" else Gains, kind)  # Gains or AlosPidGains


def resolved_mission_dict(mission: Mission) -> dict:
    """The mission with every default filled in, files inlined and presets expanded,
    so that running it again reproduces the run bit for bit. Unset options are written as
    None (null), except the keys added later (``current``, ``actuators``, ``gains_for``,
    ``gains.u_approach_max``), which are left out while unset: the file stays as it was
    before they existed."""
    d = mission.model_dump(mode="json")
    d["nominal_vehicle"] = mission.nominal.model_dump(mode="json")
    axes = mission.disturbance_axes()
    d["disturbance"] = {
        "preset": None,
        "scale": mission.disturbance.scale,
        "axes": {a: axes[a].model_dump(mode="json") for a in AXES},
        "assumed_bound": mission.disturbance_bound(),
    }
    if d.get("current") is None:  # still water: the file stays as it was before currents existed
        d.pop("current", None)
    if d["gains"].get("u_approach_max", 0.0) is None:  # 13.42 as printed: as before the key existed
        del d["gains"]["u_approach_max"]
    if d.get("gains_for") is None:  # resolved.yaml as before the key existed
        d.pop("gains_for", None)
    if d.get("current") is not None and d["current"].get("envelope", 0.0) is None:  # issue 20, unset
        del d["current"]["envelope"]
    for key in ("s_law", "cone_angles"):  # the law of s' (issue 20), left out while unset
        if d["speed"].get(key, 0.0) is None:
            del d["speed"][key]
    if mission.sensing is None:
        del d["sensing"]  # continuous control: resolved.yaml as without the key
    if mission.actuators is None:
        del d["actuators"]  # ideal actuators: resolved.yaml as without the key
    else:
        for name, a in zip(INPUTS, mission.actuators.inputs(), strict=True):
            if a.min is None and a.max is not None:
                d["actuators"][name]["min"] = -a.max  # the default, written out
    return d


_FILE_FORM = {
    "vehicle": "Path of a vehicle YAML file with the keys of Vehicle, relative to the mission file.",
    "gains": "Path of a gains YAML file with the keys of "
    + " or ".join(f"{m.__name__} ({m.KIND})" for m in GAINS_MODELS)
    + ", relative to the mission file.",
}


def mission_schema() -> dict:
    """JSON Schema of a mission file. ``vehicle``, ``nominal_vehicle`` and ``gains`` may
    each be an inline mapping or the path of a YAML file (a string): the schema that
    pydantic generates from :class:`Mission` is widened to say so."""
    schema = Mission.model_json_schema()
    props = schema["properties"]
    for key, what in _PARTS.items():
        prop = props[key]
        prop.pop("discriminator", None)
        options = prop.pop("anyOf", None) or prop.pop("oneOf", None) or [{"$ref": prop.pop("$ref")}]
        string = {"type": "string", "description": _FILE_FORM[what]}
        options = (
            [o for o in options if o.get("type") != "null"] + [string] + [o for o in options if o.get("type") == "null"]
        )
        prop["anyOf"] = options
    each = schema["properties"]["gains_for"]["anyOf"][0]["additionalProperties"]
    each.pop("discriminator", None)
    each["oneOf" if "oneOf" in each else "anyOf"].append({"type": "string", "description": _FILE_FORM["gains"]})
    return schema


def vehicle_schema() -> dict:
    """JSON Schema of a vehicle file (:class:`Vehicle`)."""
    return Vehicle.model_json_schema()


def gains_schema() -> dict:
    """JSON Schema of a gains file: one of the gains models of
    :data:`auvpf.config.gains.GAINS_MODELS`, told apart by the key ``controller``
    (absent: the default controller's)."""
    from pydantic import TypeAdapter

    from auvpf.config.gains import GainsSpec

    schema = TypeAdapter(GainsSpec).json_schema()
    schema["title"] = "Gains file"
    schema["description"] = (
        "The constants of one controller: "
        + " or ".join(f"{m.__name__} (controller: {m.KIND})" for m in GAINS_MODELS)
        + f"; without the key controller, {DEFAULT_CONTROLLER}."
    )
    return schema
