"""The suite file: its schema (:class:`Suite`, :class:`Scenario`, :class:`Dispersion`),
the overrides merged into each scenario's mission, and :func:`load_suite`, which validates
the suite, its missions and its expectations at once."""

from __future__ import annotations

import copy
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import AfterValidator, Field, ValidationError

from auvpf import config, shipped
from auvpf.batch.expectations import (
    EXCLUDED_METRICS,
    Expectation,
    _expectation_text,
    _kind,
    _metric_problem,
    parse_expectation,
)
from auvpf.config import DIMENSIONLESS, ConfigError, Mission, StrictModel, field

__all__ = [
    "PROBE_MISSION_STEPS",
    "SCENARIO_NAME_MAX",
    "Dispersion",
    "ExpectationText",
    "Scenario",
    "Suite",
    "suite_schema",
    "LoadedScenario",
    "LoadedSuite",
    "load_suite",
]

PROBE_MISSION_STEPS = 1
"""A probe run (to learn a mission's summary keys) lasts this many output steps."""

SCENARIO_NAME_MAX = 128
"""Longest scenario name, characters: its plot files (``NAME-d_e_max.png``, and their
temporary ``.NAME-d_e_max.png.PID.HEX.tmp``) must stay well under the 255-byte file name
limit of common file systems."""

_NAME = r"^[A-Za-z0-9_.-]+$"


class Dispersion(StrictModel):
    """Monte Carlo dispersion of one scenario (drawn per run; see the module docstring)."""

    parameter_spread: float = field(
        0.15,
        unit=DIMENSIONLESS,
        ge=0,
        lt=1,
        description="Each true vehicle parameter is nominal times U(1 - spread, 1 + spread) "
        "(section 13.7: +-15 %). The controller keeps the nominal vehicle.",
    )
    disturbance_amplitude_spread: float = field(
        0.0,
        unit=DIMENSIONLESS,
        ge=0,
        lt=1,
        description="Each disturbance bias and sinusoid amplitude (N or N m) is scaled by U(1 - spread, 1 + spread).",
    )
    disturbance_phase: bool = Field(
        False, description="Draw the phase of every disturbance sinusoid uniformly in [0, 2 pi), rad."
    )
    position_sigma: float = field(
        0.0, unit="m", ge=0, allow_inf_nan=False,
        description="Standard deviation of the normal offset added to each initial position "
        "coordinate (x, y, z), earth frame NED.",
    )  # fmt: skip
    attitude_sigma: float = field(
        0.0, unit="rad", ge=0, le=0.5,
        description="Standard deviation of the normal offset added to each initial angle "
        "(phi, theta, psi); theta is then clipped to |theta| <= pi/2 - 0.1 rad.",
    )  # fmt: skip
    current_speed_spread: float = field(
        0.0, unit=DIMENSIONLESS, ge=0, lt=1,
        description="The mission's current is scaled by U(1 - spread, 1 + spread): a constant "
        "current's velocity, a gauss_markov current's speed mean and limits.",
    )  # fmt: skip
    current_direction_spread: float = field(
        0.0, unit="rad", ge=0, le=math.pi,
        description="The mission's current is turned about the vertical by U(-spread, spread): a constant "
        "current's horizontal part, a gauss_markov current's azimuth mean and limits.",
    )  # fmt: skip
    current_seed: bool = Field(
        False, description="Draw a new current.seed per run (a new realisation of a gauss_markov current)."
    )

    @property
    def disperses_current(self) -> bool:
        return self.current_speed_spread > 0 or self.current_direction_spread > 0 or self.current_seed

    def current_problem(self, mission: Mission) -> tuple[str, str] | None:
        """(key, message) when this dispersion disperses the current of ``mission``, which
        has none (the first current key set); None otherwise."""
        if not self.disperses_current or mission.current is not None:
            return None
        key = next(k for k in ("current_speed_spread", "current_direction_spread", "current_seed") if getattr(self, k))
        return key, ("the mission has no current to disperse (expected a mission with a 'current' key, or no "
                     "current dispersion)")  # fmt: skip


ExpectationText = Annotated[
    str,
    AfterValidator(_expectation_text),
    Field(
        description="'METRIC OP VALUE', 'pQ(METRIC) OP VALUE' or 'fraction(METRIC OP VALUE) OP NUMBER' "
        "(module auvpf.batch)."
    ),
]


class Scenario(StrictModel):
    """One mission, how often to run it, and what its summary must satisfy."""

    name: str = Field(
        pattern=_NAME,
        max_length=SCENARIO_NAME_MAX,
        description=f"Scenario name (letters, digits, _ . -; at most {SCENARIO_NAME_MAX} characters, as "
        "it names the plot files): the JUnit testcase name and the 'scenario' column of results.csv; "
        "unique in the suite.",
    )
    mission: str = Field(description="Mission file, relative to the suite file, or a shipped mission's name (helix).")
    overrides: dict[str, Any] = Field(
        default_factory=dict,
        description="Nested mapping merged into the mission mapping before validation, in the "
        "mission's own keys and units, e.g. {simulation: {duration: 60.0}} (s).",
    )
    runs: int = field(
        1, unit=DIMENSIONLESS, ge=1, le=100_000,
        description="Number of runs; with a dispersion each one is a Monte Carlo draw.",
    )  # fmt: skip
    seed: int = field(
        0, unit=DIMENSIONLESS, ge=0,
        description="Seed of every draw: run i uses numpy SeedSequence(seed, spawn_key=(i, k)).",
    )  # fmt: skip
    dispersion: Dispersion | None = Field(
        None, description="Monte Carlo dispersion; absent: every run is the nominal mission."
    )
    expectations: list[ExpectationText] = Field(
        default_factory=list,
        description="Checks on each run's summary ('steady.d_e_max <= 1.0', m), on a percentile "
        "over the runs ('p95(steady.d_e_max) <= 0.5'), or on the fraction of the runs, 0 to 1, for "
        "which a check holds ('fraction(status == ok) >= 0.9'); 'status == ok' is implied on every "
        "run unless status is named (a fraction that names status replaces it).",
    )


class Suite(StrictModel):
    """A suite of scenarios (``auvpf batch SUITE``)."""

    name: str | None = Field(
        None, pattern=_NAME, description="Suite name, the JUnit testsuite name; default: the file's stem."
    )
    scenarios: list[Scenario] = Field(min_length=1, description="The scenarios, run in this order.")


def suite_schema() -> dict:
    """JSON Schema of a suite file."""
    return Suite.model_json_schema()


@dataclass(frozen=True)
class LoadedScenario:
    """A validated scenario: its base mission (overrides applied) and parsed expectations.
    ``metrics`` maps every metric path of its summary to ``"number"`` or ``"word"``."""

    spec: Scenario
    mission: Mission
    expectations: tuple[Expectation, ...]
    metrics: dict[str, str]

    @property
    def name(self) -> str:
        return self.spec.name


@dataclass(frozen=True)
class LoadedSuite:
    path: Path
    name: str
    scenarios: tuple[LoadedScenario, ...]
    notes: tuple[str, ...] = ()  # "SCENARIO: note" of each controller override run with shipped gains


def _flatten(tree: dict, prefix: str = "") -> dict[str, Any]:
    """The leaves of nested mappings under dotted paths; a list is a leaf."""
    out: dict[str, Any] = {}
    for key, value in tree.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(_flatten(value, path + "."))
        else:
            out[path] = value
    return out


def _at(tree: Any, path: str) -> Any:
    """The value at a dotted path of nested mappings; None where the path stops."""
    for part in path.split("."):
        if not isinstance(tree, dict) or part not in tree:
            return None
        tree = tree[part]
    return tree


def _probe_metrics(mission: Mission) -> dict[str, str]:
    """Metric paths of ``mission``'s summary and their kinds, from a run of one output step."""
    from auvpf.report import summary as report
    from auvpf.run import simulate

    sim = mission.simulation
    short = mission.model_copy(
        update={"simulation": sim.model_copy(update={"duration": PROBE_MISSION_STEPS * sim.output_step})}
    )
    summary = report.summarise(simulate.run(short))
    return {
        path: _kind(value)
        for path, value in _flatten(summary).items()
        if path.rsplit(".", 1)[-1] not in EXCLUDED_METRICS
    }


def _msg(file: Path, data: Any, loc: tuple, text: str, line: int | None = None) -> str:
    """``FILE: field.path: text (line N)`` (:func:`auvpf.config.located`); the line is
    that of ``loc`` in ``data`` unless given."""
    return config.located(file, ".".join(str(p) for p in loc), text, line or config.line_of(data, loc))


def _merge(base: dict, over: dict, folder: Path, top: bool = True) -> dict:
    """``base`` (a mission mapping, line numbers kept) with ``over`` merged in."""
    out = copy.copy(base)  # a _LinedDict copy keeps its line numbers
    for key, value in over.items():
        old = out.get(key)
        if top and isinstance(value, dict) and isinstance(old, str) and key in config.FILE_PARTS:
            old = config.read_yaml(config.resolve_path(folder, old), config.FILE_PARTS[key])
        out[key] = _merge(old, value, folder, False) if isinstance(value, dict) and isinstance(old, dict) else value
    return out


def _override_paths(over: dict, prefix: tuple = ()) -> list[tuple]:
    paths = []
    for key, value in over.items():
        if isinstance(value, dict) and value:
            paths.extend(_override_paths(value, prefix + (key,)))
        else:
            paths.append(prefix + (key,))
    return paths


_LINE_SUFFIX = re.compile(r" \(line \d+\)$")


def _attribute(messages: list[str], mission_file: Path, overrides: dict, suite_file: Path,
               suite_data: Any, index: int, name: str) -> list[str]:  # fmt: skip
    """Mission messages caused by an override are moved to the suite file."""
    if not overrides:
        return messages
    paths = _override_paths(overrides)
    prefix = f"{mission_file}: "
    out = []
    for message in messages:
        if not message.startswith(prefix):
            out.append(message)
            continue
        where, _, text = message[len(prefix) :].partition(": ")
        parts = tuple(int(p) if p.isdigit() else p for p in where.split("."))
        text = _LINE_SUFFIX.sub("", text)
        if any(parts[: len(p)] == p for p in paths):  # inside an overridden value
            out.append(_msg(suite_file, suite_data, ("scenarios", index, "overrides", *parts), text))
        elif any(p[: len(parts)] == parts for p in paths):  # a check that an override took part in
            out.append(f"{message} (with the overrides of scenario {name!r} in {suite_file})")
        else:
            out.append(message)
    return out


def _load_scenario(spec: Scenario, index: int, suite_file: Path,
                   suite_data: Any) -> tuple[Mission | None, list[str], str | None]:  # fmt: skip
    """The scenario's mission (None if invalid), its problems, and the note of an override
    ``controller: NAME`` that runs it with the shipped gains of NAME (else None). Such an
    override without ``gains`` switches the mission as ``auvpf run --controller`` does
    (:func:`auvpf.config.with_controller`): its ``gains_for`` entry of NAME, or without
    one the shipped gains of NAME."""
    from auvpf.config import with_controller

    mission_file = Path(os.path.normpath(shipped.locate("mission", spec.mission, suite_file.parent)))
    over = spec.overrides
    switch = over.get("controller") if "gains" not in over else None
    if switch not in config.CONTROLLER_KINDS:
        switch = None  # a wrong name is reported under the override by the mission's check
    try:
        raw = config.read_yaml(mission_file, "mission")
        merged = _merge(raw, {k: v for k, v in over.items() if k != "controller"} if switch else over,
                        mission_file.parent)  # fmt: skip
        ctrl, table = merged.get("controller", config.DEFAULT_CONTROLLER), merged.get("gains_for")
        if "gains" in over and isinstance(table, dict) and ctrl in table:
            # overridden gains are the mission's gains of its controller: its gains_for entry goes
            merged["gains_for"] = {k: v for k, v in table.items() if k != ctrl} or None
        rule_notes: list[str] = []
        mission = config.mission_from_mapping(merged, mission_file, notes=rule_notes)
    except ConfigError as exc:
        return None, _attribute(exc.messages, mission_file, over, suite_file, suite_data, index, spec.name), None
    if switch is None:
        return mission, [], "; ".join(rule_notes) or None
    try:
        mission, note = with_controller(mission, switch)
    except ConfigError as exc:
        return None, [_msg(suite_file, suite_data, ("scenarios", index, "overrides", "controller"), m)
                      for m in exc.messages], None  # fmt: skip
    return mission, [], "; ".join([*rule_notes, *([note] if note else [])]) or None


def load_suite(path: str | Path) -> LoadedSuite:
    """Read and validate a suite file, its missions and its expectations; raise
    :class:`auvpf.config.ConfigError` listing every problem. ``path`` may name a shipped
    suite (``ci``)."""
    path = shipped.locate("suite", path)
    data = config.read_yaml(path, "suite")
    errors = [_msg(path, data, loc, text, line) for loc, line, text in config.duplicate_keys(data)]
    try:
        suite = Suite.model_validate(dict(data))
    except ValidationError as exc:
        raise ConfigError(errors + config.format_errors(exc, path, data, model=Suite)) from None
    seen: dict[str, int] = {}
    loaded = []
    probes: dict[str, dict[str, str]] = {}
    notes: list[str] = []
    for i, spec in enumerate(suite.scenarios):
        if spec.name in seen:
            errors.append(_msg(path, data, ("scenarios", i, "name"),
                               f"duplicate scenario name {spec.name!r} (expected a name unused by "
                               f"scenario {seen[spec.name]})"))  # fmt: skip
        seen.setdefault(spec.name, i)
        mission, msgs, note = _load_scenario(spec, i, path, data)
        errors.extend(m for m in msgs if m not in errors)
        if note is not None:
            notes.append(f"{spec.name}: {note}")
        if mission is None:
            continue
        problem = spec.dispersion.current_problem(mission) if spec.dispersion is not None else None
        if problem is not None:
            errors.append(_msg(path, data, ("scenarios", i, "dispersion", problem[0]), problem[1]))
            continue
        kind = (mission.kind, mission.current is not None)  # a current adds its metrics
        if kind not in probes:
            try:
                probes[kind] = _probe_metrics(mission)
            except ConfigError as exc:
                errors.extend(exc.messages)
                continue
            except Exception as exc:  # noqa: BLE001 - reported as a problem of this scenario
                errors.append(_msg(path, data, ("scenarios", i, "mission"),
                                   f"the mission cannot be simulated: {type(exc).__name__}: {exc}"))  # fmt: skip
                continue
        metrics = probes[kind]
        exps = []
        for j, text in enumerate(spec.expectations):
            exp = parse_expectation(text)
            problem = _metric_problem(exp, metrics)
            if problem:
                errors.append(_msg(path, data, ("scenarios", i, "expectations", j), problem))
            exps.append(exp)
        if not any(e.metric == "status" for e in exps):
            exps.insert(0, parse_expectation("status == ok"))
        loaded.append(LoadedScenario(spec, mission, tuple(exps), metrics))
    if errors:
        raise ConfigError(errors)
    return LoadedSuite(path, suite.name or _safe_stem(path), tuple(loaded), tuple(notes))


def _safe_stem(path: Path) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", path.stem) or "suite"
