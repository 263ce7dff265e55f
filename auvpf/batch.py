"""Batch scenario checks: a suite of missions with expectations on their summaries,
Monte Carlo dispersion of the plant, the disturbances and the start, run in local worker
processes or on a Dask distributed cluster (``auvpf batch``).

Suite file
----------
A YAML file, validated like a mission (unknown keys are errors, every problem is reported
at once as ``FILE: field.path: message (line N)``)::

    name: ci                       # optional; default: the file's stem
    scenarios:
      - name: helix-mc             # JUnit testcase name, key of the rows in results.csv
        mission: ../missions/helix.yaml   # relative to the suite file
        overrides: {simulation: {duration: 60.0}}   # merged into the mission mapping
        runs: 20
        seed: 7
        dispersion: {parameter_spread: 0.15, disturbance_amplitude_spread: 0.15,
                     disturbance_phase: true, position_sigma: 5.0, attitude_sigma: 0.05}
        expectations:
          - status == ok
          - steady.d_e_max <= 0.3
          - p95(steady.d_e_max) <= 0.25

``overrides`` is merged key by key into the mission file's mapping before the mission is
validated (a mapping merges into a mapping, anything else replaces); a ``vehicle``,
``nominal_vehicle`` or ``gains`` given as a file path is read first, so that
``{gains: {k1: 0.6}}`` changes one gain. An override that breaks the mission is reported
at ``SUITE: scenarios.N.overrides.PATH``.

Expectations
------------
``METRIC OP VALUE`` or ``pQ(METRIC) OP VALUE``:

* METRIC is a path into the summary dict of :func:`auvpf.report.summarise` (``status``,
  ``steady.d_e_max``, ``max_abs_tau.tau_u``, ...; the paths are those of a short probe run
  of the scenario's mission, so a mission kind's own metrics are accepted; an unknown path
  is a validation error). ``wall_time_s`` is not a metric: it changes from run to run.
* OP is one of ``<=``, ``<``, ``>=``, ``>``, ``==``. VALUE is a number, or a word for a word
  metric such as ``status``, or ``true``/``false`` for a flag such as
  ``waypoints.in_order`` (both compared with ``==`` only). A list or a mapping in the
  summary (``feasibility``) is written to results.csv as JSON and is not compared.
* Without ``pQ( )`` the expectation holds for every run; a null value (a run that stopped
  before the steady window, or that raised) fails it. ``pQ(METRIC)``, 0 <= Q <= 100, is the
  Q-th percentile over the scenario's runs (:func:`numpy.quantile`, linear interpolation);
  it fails when any run has no value.
* Unless an expectation names ``status``, ``status == ok`` is implied.

Monte Carlo draws
-----------------
Run ``i`` of a scenario with seed ``s`` draws from three independent streams,
``numpy.random.default_rng(numpy.random.SeedSequence(s, spawn_key=(i, k)))`` for k = 0
(plant), 1 (disturbance), 2 (initial pose); that is child k of child i of
``SeedSequence(s).spawn(...)``. A run's draws therefore depend neither on the number of
workers, nor on the order in which runs finish, nor on the other runs. Every stream always
draws the same count of variates, so switching one dispersion on or off does not change
the others' draws.

* plant: every vehicle parameter (13.3)-(13.6) times U(1 - parameter_spread, 1 +
  parameter_spread); ``nominal_vehicle`` stays the mission's nominal vehicle, so the
  controller keeps believing nominal (section 13.7: true values within +-15 % of nominal);
* disturbance (13.8), after the preset is expanded: every bias and sinusoid amplitude times
  U(1 - disturbance_amplitude_spread, 1 + ...), and with ``disturbance_phase`` every phase
  U(0, 2 pi) rad. ``assumed_bound`` stays the nominal bound the controller was told (13.9);
* initial pose: eta_1(t0) + N(0, position_sigma^2) per axis, m; eta_2(t0) + N(0,
  attitude_sigma^2) per angle, rad; theta is then clipped to |theta| <= pi/2 - 0.1
  (:data:`THETA_LIMIT`) so that J2 (13.2) stays regular.

Each run is then a fully explicit mission (:func:`auvpf.config.resolved_mission_dict` with
the drawn values); the values it ran with are columns of results.csv.

Outputs (in the output folder)
------------------------------
=================  ========================================================================
results.csv        one row per run, sorted by (scenario in suite order, run): scenario,
                   run, seed, result (pass, fail or error), failed (the expectations that
                   failed, with their values), error (``raised``, ``worker died`` or empty),
                   status, reason, every summary metric (dotted paths, ``wall_time_s``
                   left out; a list or mapping such as ``feasibility`` as compact JSON;
                   a metric of another mission kind empty), then the run's parameters
                   at their mission paths
                   (``vehicle.m11``, ``disturbance.axes.u.bias``, ``initial.position.0``,
                   ...). Floats are printed with ``repr`` (shortest round trip), so the same
                   suite and seeds give the same file byte for byte, whatever the workers.
series.jsonl       one JSON line per run: d_e(t) every :func:`series_step` seconds, and the
                   run's wall time (the one value here that changes between batches)
junit.xml          JUnit XML: one testcase per scenario, a <failure> with the first failed
                   expectation and its value, an <error> when a run raised or its worker
                   died; <system-out> lists every failure and the percentiles
plots/             per scenario: ``NAME-d_e.png``, d_e(t) of all runs with the median and the
                   5-95 % band; ``NAME-d_e_max.png``, the histogram of steady.d_e_max
batch.json         fingerprint of the suite's runs, checked by ``--resume``
=================  ========================================================================

Rows are appended (and flushed) as runs finish; the file is rewritten sorted, atomically,
at the end. A killed batch keeps every finished row; ``resume=True`` runs only the missing
(scenario, run) pairs, after checking that batch.json matches the suite. Pass and fail are
evaluated again over every row at the end, so a changed threshold applies to resumed rows.

Faults
------
A run that raises is recorded (``error: raised``, the exception in ``reason``) and the
batch goes on; a run whose simulation fails (status ``failed``) is an ordinary row. When a
local worker process dies, the runs it and its siblings were running are retried once,
one at a time (so that the run that kills its worker is the one blamed), then recorded as
``error: worker died``. On Dask, a task whose worker dies is rescheduled by the scheduler
up to its ``distributed.scheduler.allowed-failures`` setting (start the scheduler with
``DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=1`` for exactly one retry), then recorded
as ``error: worker died``; tasks are submitted with ``retries=1``.

A local worker process exits within :data:`WATCHDOG_PERIOD_S` of the batch process dying,
even by SIGKILL (:func:`_watch_parent`). A scheduler is checked before anything is
written, within bounded times (:func:`_connect`): its address, its Dask handshake
(:func:`_probe`), the client, and a first worker; each failure is one ConfigError line.

Speed: a local worker process imports auvpf once and runs many missions with the same
compiled (numba, ``cache=True``) functions; a run writes no file and draws no plot.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import io
import json
import math
import multiprocessing
import os
import re
import secrets
import signal
import socket
import struct
import threading
import time
import uuid
import xml.etree.ElementTree as ET
from collections import Counter, deque
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Callable, Iterable, Iterator

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field, ValidationError

from auvpf import config as _config
from auvpf.config import AXES, ConfigError, Mission, Vehicle, resolved_mission_dict

__all__ = [
    "BatchError",
    "BatchOutcome",
    "Dispersion",
    "Expectation",
    "LoadedScenario",
    "LoadedSuite",
    "RESULTS_FILE",
    "SERIES_FILE",
    "JUNIT_FILE",
    "MANIFEST_FILE",
    "PLOTS_DIR",
    "Scenario",
    "ScenarioVerdict",
    "Suite",
    "Task",
    "THETA_LIMIT",
    "VEHICLE_PARAMS",
    "draw_mission",
    "load_suite",
    "make_tasks",
    "parse_expectation",
    "run_suite",
    "run_task",
    "series_step",
    "suite_schema",
]

RESULTS_FILE = "results.csv"
SERIES_FILE = "series.jsonl"
JUNIT_FILE = "junit.xml"
MANIFEST_FILE = "batch.json"
PLOTS_DIR = "plots"

THETA_LIMIT = 0.5 * math.pi - 0.1
"""rad: a drawn initial pitch is clipped to |theta| <= THETA_LIMIT (J2 of 13.2 is
singular at pi/2, and the run guard trips 0.01 rad before)."""

VEHICLE_PARAMS = tuple(k for k in Vehicle.model_fields if k != "name")
"""The vehicle parameters that the plant draw multiplies, in a fixed order."""

EXCLUDED_METRICS = frozenset({"wall_time_s", "compile_time_s"})
"""Summary keys left out of results.csv and of the metrics: clock times, which change from
run to run (results.csv must depend on the suite and the seeds only)."""

FRONT_COLUMNS = ("scenario", "run", "seed", "result", "failed", "error", "status", "reason")
"""The first columns of results.csv; then the summary metrics, then the run's parameters."""

PROBE_MISSION_STEPS = 1
"""A probe run (to learn a mission's summary keys) lasts this many output steps."""

BARREN_POOLS = 3
"""The batch stops when this many local worker pools in a row break before finishing a run
(the workers cannot start, rather than one run killing its worker)."""

CONNECT_TIMEOUT_S = 5.0
"""s: default of ``--connect-timeout``: how long a Dask scheduler has to accept the
connection and send its handshake (and the client to connect)."""

WORKER_TIMEOUT_S = 30.0
"""s: default of ``--worker-timeout``: how long to wait for the scheduler's first worker."""

SCENARIO_NAME_MAX = 128
"""Longest scenario name, characters: its plot files (``NAME-d_e_max.png``, and their
temporary ``.NAME-d_e_max.png.PID.HEX.tmp``) must stay well under the 255-byte file name
limit of common file systems."""

WATCHDOG_PERIOD_S = 0.5
"""s: how often a local worker process checks that the batch process is still alive."""

_NAME = r"^[A-Za-z0-9_.-]+$"


class BatchError(Exception):
    """The batch could not go on for a reason other than its input (for example its outputs
    cannot be written); the CLI maps it to exit code 1."""


# --------------------------------------------------------------------------- expectations
_PATH = r"[A-Za-z_]\w*(?:\.\w+)*"
_EXPR = re.compile(
    rf"^\s*(?:p(?P<pct>\d+(?:\.\d+)?)\(\s*(?P<qmetric>{_PATH})\s*\)|(?P<metric>{_PATH}))"
    r"\s*(?P<op><=|>=|==|<|>)\s*(?P<value>\S+)\s*$"
)
_NUMBER = re.compile(r"^[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?$")
_WORD = re.compile(r"^[A-Za-z_][\w.-]*$")
_OPS: dict[str, Callable[[Any, Any], bool]] = {
    "<=": lambda a, b: a <= b,
    "<": lambda a, b: a < b,
    ">=": lambda a, b: a >= b,
    ">": lambda a, b: a > b,
    "==": lambda a, b: a == b,
}


@dataclass(frozen=True)
class Expectation:
    """One parsed expectation: ``metric op value``, over every run (``quantile`` None) or
    on the ``quantile``-th percentile (0-100) over the runs."""

    text: str
    metric: str
    op: str
    value: float | str
    quantile: float | None = None

    @property
    def numeric(self) -> bool:
        return not isinstance(self.value, str)

    def holds(self, got: float | str | None) -> bool:
        if got is None:
            return False
        if self.numeric:
            if isinstance(got, str):
                return False
            return _OPS[self.op](float(got), self.value)
        return got == self.value


def parse_expectation(text: str) -> Expectation:
    """Parse ``METRIC OP VALUE`` or ``pQ(METRIC) OP VALUE``; raise ValueError saying what
    was expected (the validation message adds the text that was given)."""
    if not isinstance(text, str):
        raise ValueError("an expectation is a string such as 'steady.d_e_max <= 1.0'")
    m = _EXPR.match(text)
    if m is None:
        raise ValueError(
            "expected 'METRIC OP VALUE' or 'pQ(METRIC) OP VALUE', OP one of <=, <, >=, >, ==, "
            "for example 'steady.d_e_max <= 1.0' or 'p95(steady.d_e_max) <= 0.5'"
        )
    op, raw = m["op"], m["value"]
    if _NUMBER.match(raw):
        value: float | str = float(raw)
    elif _WORD.match(raw):
        if op != "==":
            raise ValueError(f"the word {raw!r} can only be compared with ==")
        value = raw
    else:
        raise ValueError(f"the value {raw!r} must be a number or a word")
    if m["pct"] is not None:
        q = float(m["pct"])
        if not 0.0 <= q <= 100.0:
            raise ValueError(f"the percentile p{m['pct']} is out of range (expected 0 <= Q <= 100)")
        if isinstance(value, str):
            raise ValueError("a percentile is a number; compare it with a number")
        return Expectation(f"p{m['pct']}({m['qmetric']}) {op} {raw}", m["qmetric"], op, value, q)
    return Expectation(f"{m['metric']} {op} {raw}", m["metric"], op, value, None)


def _expectation_text(text: Any) -> str:
    return parse_expectation(text).text


# --------------------------------------------------------------------------- suite schema
class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class Dispersion(_Strict):
    """Monte Carlo dispersion of one scenario (drawn per run; see the module docstring)."""

    parameter_spread: float = Field(
        0.15,
        ge=0,
        lt=1,
        description="Each true vehicle parameter is nominal times U(1 - spread, 1 + spread), "
        "dimensionless (section 13.7: +-15 %). The controller keeps the nominal vehicle.",
    )
    disturbance_amplitude_spread: float = Field(
        0.0,
        ge=0,
        lt=1,
        description="Each disturbance bias and sinusoid amplitude (N or N m) is scaled by "
        "U(1 - spread, 1 + spread), dimensionless.",
    )
    disturbance_phase: bool = Field(
        False, description="Draw the phase of every disturbance sinusoid uniformly in [0, 2 pi), rad."
    )
    position_sigma: float = Field(
        0.0, ge=0, allow_inf_nan=False,
        description="Standard deviation of the normal offset added to each initial position "
        "coordinate (x, y, z), earth frame NED, m.",
    )  # fmt: skip
    attitude_sigma: float = Field(
        0.0, ge=0, le=0.5,
        description="Standard deviation of the normal offset added to each initial angle "
        "(phi, theta, psi), rad; theta is then clipped to |theta| <= pi/2 - 0.1 rad.",
    )  # fmt: skip


ExpectationText = Annotated[
    str,
    AfterValidator(_expectation_text),
    Field(description="'METRIC OP VALUE' or 'pQ(METRIC) OP VALUE' (module auvpf.batch)."),
]


class Scenario(_Strict):
    """One mission, how often to run it, and what its summary must satisfy."""

    name: str = Field(
        pattern=_NAME,
        max_length=SCENARIO_NAME_MAX,
        description=f"Scenario name (letters, digits, _ . -; at most {SCENARIO_NAME_MAX} characters, as "
        "it names the plot files): the JUnit testcase name and the 'scenario' column of results.csv; "
        "unique in the suite.",
    )
    mission: str = Field(description="Mission file, relative to the suite file.")
    overrides: dict[str, Any] = Field(
        default_factory=dict,
        description="Nested mapping merged into the mission mapping before validation, in the "
        "mission's own keys and units, e.g. {simulation: {duration: 60.0}} (s).",
    )
    runs: int = Field(
        1, ge=1, le=100_000, description="Number of runs; with a dispersion each one is a Monte Carlo draw."
    )
    seed: int = Field(
        0, ge=0, description="Seed of every draw: run i uses numpy SeedSequence(seed, spawn_key=(i, k))."
    )
    dispersion: Dispersion | None = Field(
        None, description="Monte Carlo dispersion; absent: every run is the nominal mission."
    )
    expectations: list[ExpectationText] = Field(
        default_factory=list,
        description="Checks on each run's summary ('steady.d_e_max <= 1.0', m) or on a percentile "
        "over the runs ('p95(steady.d_e_max) <= 0.5'); 'status == ok' is implied unless status "
        "is named.",
    )


class Suite(_Strict):
    """A suite of scenarios (``auvpf batch SUITE``)."""

    name: str | None = Field(
        None, pattern=_NAME, description="Suite name, the JUnit testsuite name; default: the file's stem."
    )
    scenarios: list[Scenario] = Field(min_length=1, description="The scenarios, run in this order.")


def suite_schema() -> dict:
    """JSON Schema of a suite file."""
    return Suite.model_json_schema()


# --------------------------------------------------------------------------- loading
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


def _kind(value: Any) -> str:
    """How an expectation may compare a summary value: "word", "flag" (true or false),
    "number" (None included: a metric that a short run leaves null) or "data" (a list or
    a mapping, which no expectation compares)."""
    if isinstance(value, bool):
        return "flag"
    if isinstance(value, str):
        return "word"
    if isinstance(value, (list, dict)):
        return "data"
    return "number"


def _probe_metrics(mission: Mission) -> dict[str, str]:
    """Metric paths of ``mission``'s summary and their kinds, from a run of one output step."""
    from auvpf import report, simulate  # deferred: numba is slow to import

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
    """``FILE: field.path: text (line N)``, as auvpf.config writes its messages; the line is
    that of ``loc`` in ``data`` unless given."""
    line = line or _config.line_of(data, loc)
    where = f" (line {line})" if line else ""
    return f"{os.path.normpath(file)}: {'.'.join(str(p) for p in loc)}: {text}{where}"


def _resolve(base: Path, name: str) -> Path:
    p = Path(name)
    return p if p.is_absolute() else base / p


_FILE_PARTS = {"vehicle": "vehicle", "nominal_vehicle": "vehicle", "gains": "gains"}


def _merge(base: dict, over: dict, folder: Path, top: bool = True) -> dict:
    """``base`` (a mission mapping, line numbers kept) with ``over`` merged in."""
    out = copy.copy(base)  # a _LinedDict copy keeps its line numbers
    for key, value in over.items():
        old = out.get(key)
        if top and isinstance(value, dict) and isinstance(old, str) and key in _FILE_PARTS:
            old = _config.read_yaml(_resolve(folder, old), _FILE_PARTS[key])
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


def _load_scenario(spec: Scenario, index: int, suite_file: Path, suite_data: Any) -> tuple[Mission | None, list[str]]:
    mission_file = Path(os.path.normpath(_resolve(suite_file.parent, spec.mission)))
    try:
        raw = _config.read_yaml(mission_file, "mission")
        merged = _merge(raw, spec.overrides, mission_file.parent)
        return _config.mission_from_mapping(merged, mission_file), []
    except ConfigError as exc:
        return None, _attribute(exc.messages, mission_file, spec.overrides, suite_file, suite_data, index, spec.name)


def load_suite(path: str | Path) -> LoadedSuite:
    """Read and validate a suite file, its missions and its expectations; raise
    :class:`auvpf.config.ConfigError` listing every problem."""
    path = Path(path)
    data = _config.read_yaml(path, "suite")
    errors = [_msg(path, data, loc, text, line) for loc, line, text in _duplicate_keys(data)]
    try:
        suite = Suite.model_validate(dict(data))
    except ValidationError as exc:
        raise ConfigError(errors + _config.format_errors(exc, path, data, model=Suite)) from None
    seen: dict[str, int] = {}
    loaded = []
    probes: dict[str, dict[str, str]] = {}
    for i, spec in enumerate(suite.scenarios):
        if spec.name in seen:
            errors.append(_msg(path, data, ("scenarios", i, "name"),
                               f"duplicate scenario name {spec.name!r} (expected a name unused by "
                               f"scenario {seen[spec.name]})"))  # fmt: skip
        seen.setdefault(spec.name, i)
        mission, msgs = _load_scenario(spec, i, path, data)
        errors.extend(m for m in msgs if m not in errors)
        if mission is None:
            continue
        kind = mission.kind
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
    return LoadedSuite(path, suite.name or _safe_stem(path), tuple(loaded))


def _duplicate_keys(data: Any) -> list[tuple[tuple, int, str]]:
    """(loc, line, text) of keys given twice in the suite file, as for missions."""
    return _config.duplicate_keys(data)


def _safe_stem(path: Path) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", path.stem) or "suite"


def _metric_problem(exp: Expectation, metrics: dict[str, str]) -> str:
    kind = metrics.get(exp.metric)
    if kind is None:
        return f"unknown metric {exp.metric!r} (expected one of: {', '.join(metrics)})"
    if kind == "data":
        return f"{exp.metric} is a list or a mapping, which an expectation cannot compare (got {exp.text!r})"
    if kind == "word" and (exp.numeric or exp.quantile is not None):
        return f"{exp.metric} is a word; compare it with == and a word (got {exp.text!r})"
    if kind == "flag" and exp.value not in ("true", "false"):
        return f"{exp.metric} is true or false; compare it with == true or == false (got {exp.text!r})"
    if kind == "number" and not exp.numeric:
        return f"{exp.metric} is a number; compare it with a number (got {exp.text!r})"
    return ""


# --------------------------------------------------------------------------- draws
def _streams(seed: int, run: int) -> list[np.random.Generator]:
    return [np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(run, k))) for k in range(3)]


def draw_mission(mission: Mission, dispersion: Dispersion | None, seed: int, run: int) -> Mission:
    """Run ``run`` of a scenario: ``mission`` made fully explicit, with the draws of the
    module docstring applied when ``dispersion`` is given."""
    d = resolved_mission_dict(mission)
    if dispersion is None:
        return Mission.model_validate(d)
    plant, dist, pose = _streams(seed, run)
    a = dispersion.parameter_spread
    factors = plant.uniform(1.0 - a, 1.0 + a, len(VEHICLE_PARAMS))
    for key, f in zip(VEHICLE_PARAMS, factors):
        d["vehicle"][key] = float(d["vehicle"][key]) * float(f)
    a = dispersion.disturbance_amplitude_spread
    for axis in AXES:
        part = d["disturbance"]["axes"][axis]
        f = float(dist.uniform(1.0 - a, 1.0 + a))
        part["bias"] = float(part["bias"]) * f
        for sn in part["sinusoids"]:
            f, phase = float(dist.uniform(1.0 - a, 1.0 + a)), float(dist.uniform(0.0, 2.0 * math.pi))
            sn["amplitude"] = float(sn["amplitude"]) * f
            if dispersion.disturbance_phase:
                sn["phase"] = phase
    dp, da = pose.standard_normal(3), pose.standard_normal(3)
    ini = d["initial"]
    ini["position"] = [float(x) + dispersion.position_sigma * float(e) for x, e in zip(ini["position"], dp)]
    att = [float(x) + dispersion.attitude_sigma * float(e) for x, e in zip(ini["attitude"], da)]
    att[1] = min(max(att[1], -THETA_LIMIT), THETA_LIMIT)
    ini["attitude"] = att
    return Mission.model_validate(d)


def _parameters(mission: Mission) -> dict[str, Any]:
    """The values that a draw may change, at their mission paths (columns of results.csv)."""
    d = resolved_mission_dict(mission)
    out = {f"vehicle.{k}": d["vehicle"][k] for k in VEHICLE_PARAMS}
    for axis in AXES:
        part = d["disturbance"]["axes"][axis]
        out[f"disturbance.axes.{axis}.bias"] = part["bias"]
        for j, sn in enumerate(part["sinusoids"]):
            out[f"disturbance.axes.{axis}.sinusoids.{j}.amplitude"] = sn["amplitude"]
            out[f"disturbance.axes.{axis}.sinusoids.{j}.phase"] = sn["phase"]
    for name in ("position", "attitude"):
        for j, x in enumerate(d["initial"][name]):
            out[f"initial.{name}.{j}"] = x
    return out


# --------------------------------------------------------------------------- tasks
def series_step(mission: Mission) -> float:
    """Interval of the d_e(t) series kept per run, s: 1 s, shorter for runs under 100 s
    (duration / 100), never below the output step."""
    sim = mission.simulation
    return max(sim.output_step, min(1.0, sim.duration / 100.0))


@dataclass(frozen=True)
class Task:
    """One run: a fully explicit mission and where its row goes."""

    scenario: str
    run: int
    seed: int
    mission: Mission
    series_step: float

    @property
    def key(self) -> tuple[str, int]:
        return (self.scenario, self.run)


def run_task(task: Task) -> dict:
    """Simulate one run (in a worker). Returns ``{"summary", "t", "d_e", "wall_time_s",
    "error", "reason"}``; an exception is returned as ``error="raised"`` with its text, so
    that it is recorded and not retried."""
    start = time.perf_counter()
    try:
        from auvpf import report, simulate

        result = simulate.run(task.mission)
        summary = report.summarise(result)
        cols = list(result.columns)
        stride = max(1, int(round(task.series_step / task.mission.simulation.output_step)))
        traj = result.trajectory[::stride]
        t = [float(x) for x in traj[:, cols.index("t")]]
        d_e = [float(x) for x in traj[:, cols.index("d_e")]]
        return {"summary": summary, "t": t, "d_e": d_e, "wall_time_s": time.perf_counter() - start,
                "error": "", "reason": ""}  # fmt: skip
    except Exception as exc:  # noqa: BLE001 - a failing run is recorded, the batch goes on
        return _error_outcome("raised", f"{type(exc).__name__}: {exc}", time.perf_counter() - start)


def _error_outcome(kind: str, reason: str, wall: float = 0.0) -> dict:
    return {"summary": None, "t": [], "d_e": [], "wall_time_s": wall, "error": kind, "reason": reason}


def make_tasks(suite: LoadedSuite) -> tuple[list[Task], dict[tuple[str, int], dict]]:
    """Every run of the suite, in order; and outcomes of runs whose draw was not a valid
    mission (recorded as errors without running)."""
    tasks, invalid = [], {}
    for sc in suite.scenarios:
        step = series_step(sc.mission)
        for i in range(sc.spec.runs):
            try:
                m = draw_mission(sc.mission, sc.spec.dispersion, sc.spec.seed, i)
            except ValidationError as exc:
                invalid[(sc.name, i)] = _error_outcome("raised", f"invalid drawn mission: {exc}")
                m = sc.mission
            tasks.append(Task(sc.name, i, sc.spec.seed, m, step))
    return tasks, invalid


# --------------------------------------------------------------------------- executors
OnDone = Callable[[Task, dict], None]


def _init_worker(parent: int) -> None:
    """Worker start: ignore Ctrl-C (the parent stops the batch), keep numpy's
    RuntimeWarnings off stderr (as the parent does), watch the parent process ``parent``
    (:func:`_watch_parent`), and import the core once."""
    import warnings

    warnings.filterwarnings("ignore", category=RuntimeWarning)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent,), name="auvpf-parent-watchdog", daemon=True).start()
    from auvpf import report, simulate  # noqa: F401


def _watch_parent(parent: int) -> None:
    """Exit this worker process within :data:`WATCHDOG_PERIOD_S` of its batch process
    ``parent`` dying, even by SIGKILL (which runs no clean-up in the parent): the worker is
    then re-parented, so ``os.getppid()`` changes. A worker busy in the compiled loop
    exits too, since the loop releases the GIL. Once the parent and every worker are gone,
    multiprocessing's resource tracker sees its pipe close and exits as well."""
    while os.getppid() == parent:
        time.sleep(WATCHDOG_PERIOD_S)
    os._exit(3)


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _execute_local(tasks: list[Task], workers: int, on_done: OnDone, runner: Callable = run_task) -> None:
    """Run ``tasks`` in ``workers`` spawned processes; call ``on_done`` (in this thread) as
    each finishes. At most ``workers`` tasks are in flight. When a worker dies the pool
    breaks and every task in flight is retried once, alone, in a new pool."""
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    ctx = multiprocessing.get_context("spawn")
    queue, retry = deque(tasks), deque()
    deaths: Counter = Counter()
    running: dict = {}
    pool = None
    finished_in_pool, barren_pools = 0, 0  # pools in a row that broke before finishing a run

    def died(task: Task, detail: str) -> None:
        deaths[task.key] += 1
        if deaths[task.key] < 2:
            retry.append(task)
        else:
            on_done(task, _error_outcome("worker died", f"its worker process died twice ({detail})"))

    try:
        while queue or retry or running:
            if pool is None:
                pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                                           initargs=(os.getpid(),))  # fmt: skip
            if retry:
                if not running:
                    task = retry.popleft()
                    running[pool.submit(runner, task)] = task
            else:
                while queue and len(running) < workers:
                    task = queue.popleft()
                    running[pool.submit(runner, task)] = task
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            broken = any(isinstance(f.exception(), BrokenProcessPool) for f in done)
            if broken:
                done, _ = wait(running)  # the others are broken too, or just finished
                pool.shutdown(wait=True, cancel_futures=True)
                pool = None
            for fut in done:
                task = running.pop(fut)
                exc = fut.exception()
                if isinstance(exc, BrokenProcessPool):
                    died(task, str(exc) or "the process pool broke")
                    continue
                finished_in_pool += 1
                if exc is not None:
                    on_done(task, _error_outcome("raised", f"{type(exc).__name__}: {exc}"))
                else:
                    on_done(task, fut.result())
            if broken:
                barren_pools = barren_pools + 1 if finished_in_pool == 0 else 0
                finished_in_pool = 0
                if barren_pools >= BARREN_POOLS:
                    raise BatchError(
                        f"{BARREN_POOLS} worker pools in a row died before finishing any run: the worker "
                        "processes cannot start or run auvpf (finished rows are kept; fix the cause and "
                        "use --resume)"
                    )
    finally:
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)


_ADDRESS = re.compile(r"^(?:tcp://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):([0-9]{1,5})$")
"""A Dask scheduler address: ``tcp://HOST:PORT`` or ``HOST:PORT`` (an IPv6 host in brackets)."""


def _scheduler_address(address: str) -> tuple[str, int]:
    """(host, port) of a ``--scheduler`` address; ConfigError if it is not one."""
    m = _ADDRESS.match(address)
    if m is None or not 0 < int(m[2]) < 65536:
        raise ConfigError([f"--scheduler {address!r}: not a Dask scheduler address "
                           "(expected tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786)"])  # fmt: skip
    return m[1].strip("[]"), int(m[2])


def _probe(address: str, host: str, port: int, timeout: float) -> None:
    """Check, within ``timeout`` s in all, that a Dask scheduler listens at (host, port):
    it sends its handshake as soon as it accepts a connection (distributed's TCP comm: an
    8-byte little-endian byte count, then msgpack frames naming ``pickle-protocol``). A
    server that says nothing (a web server waits for a request), or something else (an
    HTTP error page, whose first 8 bytes would read as a 3 EiB message), is refused here,
    before distributed would wait on it without bound or try to allocate that much."""
    where = f"--scheduler {address}"
    deadline = time.monotonic() + timeout
    data, need = b"", 8
    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            while len(data) < need:
                left = deadline - time.monotonic()
                if left <= 0.0:
                    raise TimeoutError
                sock.settimeout(left)
                chunk = sock.recv(need - len(data))
                if not chunk:
                    raise ConfigError([f"{where}: the server there closed the connection without a Dask "
                                       "handshake (expected a Dask scheduler)"])  # fmt: skip
                data += chunk
                if need == 8 and len(data) == 8:
                    size = struct.unpack("<Q", data)[0]
                    if size > 1 << 16:
                        raise ConfigError([f"{where}: the server there is not a Dask scheduler (it answered "
                                           f"{data!r}...)"])  # fmt: skip
                    need += size
    except TimeoutError:
        raise ConfigError([f"{where}: no Dask scheduler answered there within {timeout:g} s (a server that "
                           "is not a Dask scheduler, or none reachable; see --connect-timeout)"]) from None  # fmt: skip
    except OSError as exc:
        raise ConfigError([f"{where}: cannot connect to a Dask scheduler there "
                           f"({exc.strerror or type(exc).__name__})"]) from None  # fmt: skip
    if b"pickle-protocol" not in data:
        raise ConfigError([f"{where}: the server there is not a Dask scheduler (its first message is not a "
                           "Dask handshake)"])  # fmt: skip


def _close_quietly(client: Any, timeout: float) -> None:
    try:
        client.close(timeout=timeout)
    except Exception:  # noqa: BLE001 - closing a client that failed; the failure is reported
        pass


def _connect(address: str, timeout: float | None = None, worker_timeout: float | None = None) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address`` with at least one worker.

    ConfigError (exit 2, one line) if dask.distributed is not installed, if ``address`` is
    not a scheduler address, if no Dask scheduler answers there within ``timeout`` s
    (default :data:`CONNECT_TIMEOUT_S`; :func:`_probe`), or if no worker joins within
    ``worker_timeout`` s (default :data:`WORKER_TIMEOUT_S`): "the scheduler has no
    workers". A client made half-way is closed before the error is raised."""
    timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
    worker_timeout = WORKER_TIMEOUT_S if worker_timeout is None else worker_timeout
    host, port = _scheduler_address(address)
    try:
        import distributed
    except ImportError:
        raise ConfigError(
            [f"--scheduler {address}: needs dask.distributed, which is not installed "
             "(pip install 'auvpf[distributed]')"]  # fmt: skip
        ) from None
    _probe(address, host, port, timeout)
    made: list[Any] = []

    class Client(distributed.Client):  # keeps a handle on itself, to close it if it fails half-way
        def start(self, **kwargs: Any) -> Any:
            made.append(self)
            return super().start(**kwargs)

    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - any failure to connect is an unusable scheduler
        for half in made:
            _close_quietly(half, timeout)
        raise ConfigError(
            [f"--scheduler {address}: cannot connect to a Dask scheduler there ({type(exc).__name__}: {exc})"]
        ) from None
    try:
        client.wait_for_workers(1, timeout=worker_timeout)
    except Exception:  # noqa: BLE001 - a timeout, or the scheduler went away
        _close_quietly(client, timeout)
        raise ConfigError([f"--scheduler {address}: the scheduler has no workers (none joined within "
                           f"{worker_timeout:g} s; start some, or see --worker-timeout)"]) from None  # fmt: skip
    return client


def _execute_dask(tasks: list[Task], client: Any, on_done: OnDone, runner: Callable = run_task) -> None:
    """Run ``tasks`` through ``client`` (see :func:`_connect`); call ``on_done`` as each
    finishes."""
    import distributed

    token = uuid.uuid4().hex[:8]
    futures = {
        client.submit(runner, t, pure=False, retries=1, key=f"auvpf-batch-{t.scenario}-{t.run}-{token}"): t
        for t in tasks
    }
    for fut in distributed.as_completed(futures, loop=client.loop):
        task = futures[fut]
        try:
            outcome = fut.result()
        except distributed.KilledWorker as exc:
            outcome = _error_outcome("worker died", f"its Dask worker died ({exc})")
        except Exception as exc:  # noqa: BLE001 - recorded, the batch goes on
            outcome = _error_outcome("raised", f"{type(exc).__name__}: {exc}")
        on_done(task, outcome)
        fut.release()


# --------------------------------------------------------------------------- rows
def _fmt(value: Any) -> str:
    """The text of a value in results.csv: repr for floats (shortest exact form)."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return " | ".join(value.splitlines())  # one line per row
    if isinstance(value, (list, dict)):
        return json.dumps(value, separators=(",", ":"))  # floats as repr, like the rest
    return str(value)


def _header(suite: LoadedSuite) -> list[str]:
    metrics: dict[str, None] = {}
    for sc in suite.scenarios:
        metrics.update(dict.fromkeys(k for k in sc.metrics if k not in FRONT_COLUMNS))
    params: dict[str, None] = {}
    for sc in suite.scenarios:
        params.update(dict.fromkeys(_parameters(sc.mission)))
    return [*FRONT_COLUMNS, *metrics, *params]


def _row(task: Task, outcome: dict, header: list[str]) -> dict[str, str]:
    values: dict[str, Any] = {"scenario": task.scenario, "run": task.run, "seed": task.seed,
                              "error": outcome["error"]}  # fmt: skip
    summary = outcome["summary"]
    if summary is None:
        values["status"], values["reason"] = "failed", outcome["reason"]
    else:
        values.update((c, _at(summary, c)) for c in header[len(FRONT_COLUMNS) :] if c not in values)
        values["status"], values["reason"] = summary.get("status"), summary.get("reason")
    values.update(_parameters(task.mission))
    return {c: _fmt(values.get(c)) for c in header}


def _value(row: dict[str, str], metric: str, kind: str) -> float | str | None:
    """A metric of a row of results.csv: a float or None (empty) for a number, the text for
    a word (None if the column is absent)."""
    if metric not in row:
        return None
    text = row[metric]
    if kind in ("word", "flag"):
        return text
    try:
        return float(text) if text != "" else None
    except ValueError:
        return None


def _show(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def _judge_row(row: dict[str, str], sc: LoadedScenario) -> None:
    """Fill ``result`` and ``failed`` of one row from the per-run expectations."""
    failed = []
    for exp in sc.expectations:
        if exp.quantile is None:
            got = _value(row, exp.metric, sc.metrics.get(exp.metric, "number"))
            if not exp.holds(got):
                failed.append(f"{exp.text}: got {_show(got)}")
    row["failed"] = "; ".join(failed)
    row["result"] = "error" if row["error"] else ("fail" if failed else "pass")


@dataclass
class ScenarioVerdict:
    """The outcome of one scenario over all its runs."""

    name: str
    runs: int
    failures: list[str] = field(default_factory=list)  # failed expectations, with values
    errors: list[str] = field(default_factory=list)  # runs that raised or whose worker died
    percentiles: dict[str, float | None] = field(default_factory=dict)
    failed_runs: int = 0
    time_s: float = 0.0

    @property
    def passed(self) -> bool:
        return not self.failures and not self.errors

    def lines(self) -> list[str]:
        out = [f"{self.name}: {'pass' if self.passed else 'FAIL'}, {self.runs} run(s), {self.failed_runs} failed"]
        out += [f"  percentile: {k} = {_show(v)}" for k, v in self.percentiles.items()]
        out += [f"  error: {e}" for e in self.errors]
        out += [f"  failed: {f}" for f in self.failures]
        return out


def _verdict(sc: LoadedScenario, rows: list[dict[str, str]], times: dict[int, float]) -> ScenarioVerdict:
    v = ScenarioVerdict(sc.name, sc.spec.runs, time_s=sum(times.values()))
    by_run = {int(r["run"]): r for r in rows}
    missing = [i for i in range(sc.spec.runs) if i not in by_run]
    if missing:
        v.errors.append(f"{len(missing)} run(s) have no result (first: run {missing[0]})")
    for r in rows:
        _judge_row(r, sc)
    v.failed_runs = sum(1 for r in rows if r["result"] != "pass") + len(missing)
    errored = [r for r in rows if r["error"]]
    if errored:
        first = errored[0]
        more = f"; {len(errored)} of {sc.spec.runs} runs" if len(errored) > 1 else ""
        v.errors.append(f"run {first['run']}: {first['error']}: {first['reason']}{more}")
    for exp in sc.expectations:
        kind = sc.metrics.get(exp.metric, "number")
        if exp.quantile is None:
            bad = [(r, _value(r, exp.metric, kind)) for r in rows if not exp.holds(_value(r, exp.metric, kind))]
            if bad:
                r, got = bad[0]
                more = f"; {len(bad)} of {sc.spec.runs} runs fail" if len(bad) > 1 else ""
                v.failures.append(f"{exp.text}: got {_show(got)} (run {r['run']}{more})")
            continue
        values = [_value(r, exp.metric, kind) for r in rows]
        present = [x for x in values if isinstance(x, float)]
        absent = sc.spec.runs - len(present)
        q = float(np.quantile(present, exp.quantile / 100.0)) if present and not absent else None
        v.percentiles[exp.text.split(" ", 1)[0]] = q
        if q is None:
            v.failures.append(f"{exp.text}: got null ({absent} of {sc.spec.runs} runs have no value)")
        elif not exp.holds(q):
            v.failures.append(f"{exp.text}: got {_show(q)} (over {sc.spec.runs} runs)")
    return v


# --------------------------------------------------------------------------- files
def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        with open(tmp, "xb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _csv_text(header: list[str], rows: Iterable[dict[str, str]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow([r[c] for c in header])
    return buf.getvalue()


def _complete_lines(data: bytes) -> bytes:
    """``data`` without a last line cut short by a kill."""
    return data if data.endswith(b"\n") else data[: data.rfind(b"\n") + 1]


def _read_complete_text(path: Path) -> str:
    """The complete lines of a file that --resume reads, as UTF-8 text; ConfigError naming
    the file and the line when a byte is not UTF-8 (the file is damaged)."""
    data = _complete_lines(path.read_bytes())
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ConfigError(
            [f"{path}: line {line}, column {column}: --resume: byte 0x{data[exc.start]:02x} is not UTF-8 text "
             "(the file is damaged; use --force to start the batch again)"]  # fmt: skip
        ) from None


def _read_rows(path: Path, header: list[str]) -> list[dict[str, str]]:
    if not path.exists():
        return []
    text = _read_complete_text(path)
    reader = csv.reader(io.StringIO(text))
    first = next(reader, None)
    if first is None:
        return []
    if first != header:
        raise ConfigError([f"{path}: its columns differ from this suite's (run without --resume to start again)"])
    return [dict(zip(header, r)) for r in reader if len(r) == len(header) and r[1].isdigit()]


def _read_series(path: Path) -> dict[tuple[str, int], dict]:
    out: dict[tuple[str, int], dict] = {}
    if not path.exists():
        return out
    for line in _read_complete_text(path).splitlines():
        try:
            rec = json.loads(line)
            out.setdefault((rec["scenario"], int(rec["run"])), rec)
        except (ValueError, KeyError, TypeError):
            continue
    return out


def _series_line(task: Task, outcome: dict) -> str:
    rec = {"scenario": task.scenario, "run": task.run, "wall_time_s": outcome["wall_time_s"],
           "t": outcome["t"], "d_e": outcome["d_e"]}  # fmt: skip
    return json.dumps(rec, allow_nan=True) + "\n"


def _fingerprint(tasks: list[Task], header: list[str]) -> str:
    """sha256 of the columns and of every run's explicit mission: what --resume checks."""
    payload = {
        "header": header,
        "runs": [[t.scenario, t.run, t.seed, t.series_step, resolved_mission_dict(t.mission)] for t in tasks],
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode("utf-8")).hexdigest()


class _Store:
    """results.csv, series.jsonl and batch.json of one batch: rows appended and flushed as
    runs finish, rewritten sorted (atomically) at the start and at the end."""

    def __init__(self, outdir: Path, tasks: list[Task], header: list[str], scenarios: dict[str, LoadedScenario]):
        self.outdir = outdir
        self.results = outdir / RESULTS_FILE
        self.series_path = outdir / SERIES_FILE
        self.manifest = outdir / MANIFEST_FILE
        self.tasks = tasks
        self.header = header
        self.scenarios = scenarios
        self.order = {t.key: n for n, t in enumerate(tasks)}
        self.rows: dict[tuple[str, int], dict[str, str]] = {}
        self.series: dict[tuple[str, int], dict] = {}
        self.ran = 0
        self._files: list = []

    def task(self, key: tuple[str, int]) -> Task:
        return self.tasks[self.order[key]]

    def open(self, resume: bool) -> None:
        """Start afresh, or keep the finished rows of an earlier batch of the same suite."""
        fingerprint = _fingerprint(self.tasks, self.header)
        self.outdir.mkdir(parents=True, exist_ok=True)
        if resume and (self.results.exists() or self.manifest.exists()):
            try:
                old = json.loads(self.manifest.read_text(encoding="utf-8"))["fingerprint"]
            except (OSError, ValueError, KeyError, TypeError):
                old = None
            if old != fingerprint:
                raise ConfigError(
                    [f"{self.outdir}: --resume: the results there are not from this suite (its runs "
                     f"or missions differ, or {MANIFEST_FILE} is missing); run without --resume to "
                     "start again, or choose another -o"]  # fmt: skip
                )
            for r in _read_rows(self.results, self.header):
                key = (r["scenario"], int(r["run"]))
                if key in self.order and r["status"] != "interrupted":  # an interrupted run is run again
                    self.rows.setdefault(key, r)
            self.series = {k: v for k, v in _read_series(self.series_path).items() if k in self.rows}
        manifest = {"suite_runs": len(self.tasks), "fingerprint": fingerprint}
        _atomic_write(self.manifest, (json.dumps(manifest) + "\n").encode("utf-8"))
        self.rewrite()
        rfh = open(self.results, "a", encoding="utf-8", newline="")
        self._files = [rfh, open(self.series_path, "a", encoding="utf-8")]
        self._writer = csv.writer(rfh, lineterminator="\n")

    def add(self, task: Task, outcome: dict) -> None:
        row = _row(task, outcome, self.header)
        _judge_row(row, self.scenarios[task.scenario])
        rfh, sfh = self._files
        self._writer.writerow([row[c] for c in self.header])
        rfh.flush()
        line = _series_line(task, outcome)
        sfh.write(line)
        sfh.flush()
        self.rows[task.key] = row
        self.series[task.key] = json.loads(line)
        self.ran += 1

    def close(self) -> None:
        for fh in self._files:
            fh.close()
        self._files = []

    def _sorted(self, keys: Iterable[tuple[str, int]]) -> list[tuple[str, int]]:
        return sorted(keys, key=self.order.__getitem__)

    def rewrite(self) -> None:
        rows = [self.rows[k] for k in self._sorted(self.rows)]
        _atomic_write(self.results, _csv_text(self.header, rows).encode("utf-8"))
        lines = "".join(json.dumps(self.series[k]) + "\n" for k in self._sorted(self.series))
        _atomic_write(self.series_path, lines.encode("utf-8"))

    def rows_of(self, sc: LoadedScenario) -> list[dict[str, str]]:
        return [self.rows[(sc.name, i)] for i in range(sc.spec.runs) if (sc.name, i) in self.rows]

    def series_of(self, sc: LoadedScenario) -> dict[int, dict]:
        return {i: self.series[(sc.name, i)] for i in range(sc.spec.runs) if (sc.name, i) in self.series}

    def times_of(self, sc: LoadedScenario) -> dict[int, float]:
        return {i: float(rec.get("wall_time_s") or 0.0) for i, rec in self.series_of(sc).items()}


# --------------------------------------------------------------------------- JUnit, plots
def write_junit(path: Path, suite_name: str, verdicts: list[ScenarioVerdict], time_s: float) -> None:
    """JUnit XML: one testcase per scenario (see the module docstring)."""
    n_fail = sum(1 for v in verdicts if v.failures and not v.errors)
    n_err = sum(1 for v in verdicts if v.errors)
    counts = {"tests": str(len(verdicts)), "failures": str(n_fail), "errors": str(n_err)}
    root = ET.Element("testsuites", name=suite_name, **counts, time=f"{time_s:.3f}")
    ts = ET.SubElement(root, "testsuite", name=suite_name, **counts, skipped="0", time=f"{time_s:.3f}")
    for v in verdicts:
        tc = ET.SubElement(ts, "testcase", classname="auvpf.batch", name=v.name, time=f"{v.time_s:.3f}")
        if v.errors:
            el = ET.SubElement(tc, "error", message=v.errors[0], type="RunError")
            el.text = "\n".join(v.errors + v.failures)
        elif v.failures:
            el = ET.SubElement(tc, "failure", message=v.failures[0], type="ExpectationFailed")
            el.text = "\n".join(v.failures)
        ET.SubElement(tc, "system-out").text = "\n".join(v.lines())
    ET.indent(root)
    buf = io.BytesIO()
    ET.ElementTree(root).write(buf, encoding="utf-8", xml_declaration=True)
    _atomic_write(path, buf.getvalue() + b"\n")


def _save_figure(fig: Any, path: Path) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    _atomic_write(path, buf.getvalue())


def _histogram_scale(vals: list[float]) -> tuple[float, float, str]:
    """(ref, scale, unit) to draw ``vals`` (m) as (v - ref) * scale in ``unit``: the values
    themselves in m when they spread over more than 1e-3 of their size, else their
    differences from the smallest, in mm, µm or nm, so that a spread of a few µm reads
    as numbers, not as one bar and an offset label."""
    if len(vals) < 2:
        return 0.0, 1.0, "m"
    lo, hi = min(vals), max(vals)
    spread = hi - lo
    if spread > 1e-3 * max(abs(hi), abs(lo)) or spread == 0.0:
        return 0.0, 1.0, "m"
    for scale, unit in ((1e3, "mm"), (1e6, "µm"), (1e9, "nm")):
        if spread * scale >= 1.0:
            return lo, scale, unit
    return lo, 1e12, "pm"


def write_plots(folder: Path, sc: LoadedScenario, rows: list[dict[str, str]], series: dict[int, dict]) -> None:
    """``NAME-d_e.png`` (every run's d_e(t), median, 5-95 % band) and ``NAME-d_e_max.png``
    (histogram of steady.d_e_max, with the thresholds of the expectations on it)."""
    from matplotlib.figure import Figure  # deferred: matplotlib is slow to import

    folder.mkdir(parents=True, exist_ok=True)
    recs = [series[i] for i in sorted(series) if series[i]["t"]]
    fig = Figure(figsize=(8.0, 4.5), dpi=110)
    fig.subplots_adjust(left=0.1, right=0.97, bottom=0.12, top=0.9)
    ax = fig.add_subplot()
    if recs:
        n = max(len(r["t"]) for r in recs)
        t = np.array(max(recs, key=lambda r: len(r["t"]))["t"])
        d = np.full((len(recs), n), np.nan)
        for k, r in enumerate(recs):
            d[k, : len(r["d_e"])] = r["d_e"]
        for k in range(len(recs)):
            ax.plot(t, d[k], color="0.6", lw=0.5, alpha=0.6)
        have = np.sum(np.isfinite(d), axis=0) > 0
        lo, med, hi = (np.full(n, np.nan) for _ in range(3))
        lo[have], med[have], hi[have] = np.nanpercentile(d[:, have], [5.0, 50.0, 95.0], axis=0)
        ax.fill_between(t, lo, hi, color="C0", alpha=0.3, lw=0, label="5-95 % band")
        ax.plot(t, med, color="C0", lw=1.5, label="median")
        if np.nanmin(d) > 0:
            ax.set_yscale("log")
        ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, frameon=False, fontsize="small")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("$d_e$ [m]")
    ax.set_title(f"{sc.name}: $d_e(t)$ of {len(recs)} run(s)", loc="left", fontsize="medium")
    ax.grid(True, alpha=0.3, which="both")
    _save_figure(fig, folder / f"{sc.name}-d_e.png")

    fig = Figure(figsize=(7.0, 5.0), dpi=110)
    fig.subplots_adjust(left=0.12, right=0.97, bottom=0.12, top=0.78)
    ax = fig.add_subplot()
    vals = [x for x in (_value(r, "steady.d_e_max", "number") for r in rows) if x is not None]
    ref, scale, unit = _histogram_scale(vals)
    shown = [(v - ref) * scale for v in vals]
    lo, hi = (min(shown), max(shown)) if shown else (0.0, 1.0)
    # The bars' width: their spread, or for equal values a tenth of their size (1 if 0).
    width = (hi - lo) or (0.1 * abs(hi) or 1.0)
    near = (lo - 3.0 * width, hi + 3.0 * width)  # a threshold farther would squeeze the bars flat
    lines = []
    for exp in sc.expectations:
        if exp.metric == "steady.d_e_max" and exp.numeric:
            x = (float(exp.value) - ref) * scale
            lines.append((exp.text, x, near[0] <= x <= near[1]))
    left = min([lo - 0.1 * width] + [x for _, x, on in lines if on])
    right = max([hi + 0.1 * width] + [x for _, x, on in lines if on])
    pad = 0.05 * (right - left)
    ax.set_xlim(left - pad, right + pad)
    if shown:
        edges = (lo, hi) if hi > lo else (lo - 0.1 * width, hi + 0.1 * width)
        ax.hist(shown, bins=min(30, max(5, len(shown) // 3)) if hi > lo else 1, range=edges, color="C0", alpha=0.8)
    for text, x, on in lines:
        if on:
            ax.axvline(x, color="C3", ls="--", lw=1.0, label=text)
        else:
            side = "right" if x > right else "left"
            ax.plot([], [], " ", label=f"{text} (off the axis, to the {side})")
    if any(e.metric == "steady.d_e_max" for e in sc.expectations):  # above the axes, off the bars
        ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=1, frameon=False, fontsize="small")
    ax.ticklabel_format(axis="x", useOffset=False, style="plain")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_xlabel(f"steady.d_e_max - {ref:.10g} m [{unit}]" if ref else f"steady.d_e_max [{unit}]")
    ax.set_ylabel("runs")
    if vals:
        spread = (f"from {min(vals):.10g} m to {max(vals):.10g} m (spread {max(vals) - min(vals):.3g} m)"
                  if len(vals) > 1 else f"{vals[0]:.10g} m")  # fmt: skip
    else:
        spread = "no values"
    fig.suptitle(f"{sc.name}: steady.d_e_max over {len(vals)} run(s)\n{spread}", x=0.12, ha="left",
                 fontsize="medium")  # fmt: skip
    ax.grid(True, alpha=0.3)
    _save_figure(fig, folder / f"{sc.name}-d_e_max.png")


# --------------------------------------------------------------------------- the batch
@dataclass
class BatchOutcome:
    """What :func:`run_suite` did: one verdict per scenario, and where the files are."""

    suite: str
    outdir: Path
    junit: Path
    verdicts: list[ScenarioVerdict]
    runs: int
    ran: int
    wall_time_s: float

    @property
    def passed(self) -> bool:
        return all(v.passed for v in self.verdicts)

    def lines(self) -> list[str]:
        out = [line for v in self.verdicts for line in v.lines()]
        n_ok = sum(v.passed for v in self.verdicts)
        out.append(
            f"{self.suite}: {n_ok}/{len(self.verdicts)} scenario(s) passed, {self.runs} run(s) "
            f"({self.ran} run now) in {self.wall_time_s:.1f} s -> {self.outdir}"
        )
        return out


def run_suite(
    suite_path: str | Path,
    outdir: str | Path | None = None,
    *,
    junit: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    connect_timeout: float | None = None,
    worker_timeout: float | None = None,
    resume: bool = False,
    force: bool = False,
    plots: bool = True,
    progress: Callable[[int, int], None] | None = None,
    runner: Callable[[Task], dict] = run_task,
) -> BatchOutcome:
    """Run every scenario of the suite file and write the outputs of the module docstring
    into ``outdir`` (default ``runs/batch/<suite name>/``), the JUnit XML into ``junit``
    (default ``outdir/junit.xml``).

    An output folder that already holds a batch (results.csv or batch.json) is refused
    unless ``resume`` (complete it) or ``force`` (start it again). Runs go to ``workers``
    local processes (default: the CPUs this process may use), or to the Dask scheduler at
    ``scheduler``, which must answer within ``connect_timeout`` s and have a worker within
    ``worker_timeout`` s (:func:`_connect`). ``progress(done, total)`` is called as runs finish.
    ``runner`` simulates one :class:`Task` (a picklable module-level function; the tests
    replace it to inject faults). Raises :class:`auvpf.config.ConfigError` for invalid
    input (the suite, its missions, a resume that does not match, an unusable scheduler)
    and :class:`BatchError` when the outputs cannot be written."""
    start = time.perf_counter()
    suite = load_suite(suite_path)
    outdir = Path(outdir) if outdir is not None else Path("runs") / "batch" / suite.name
    junit = Path(junit) if junit is not None else outdir / JUNIT_FILE
    with _claim(outdir):
        return _run_claimed(suite, outdir, junit, start, workers=workers, scheduler=scheduler,
                            connect_timeout=connect_timeout, worker_timeout=worker_timeout, resume=resume,
                            force=force, plots=plots, progress=progress, runner=runner)  # fmt: skip


@contextmanager
def _claim(outdir: Path) -> Iterator[None]:
    """Hold the lock of the batch's output folder (:func:`auvpf.folders.claim`: the
    temporary files of a killed batch there and in plots/ are removed) while the block
    runs: ConfigError if another batch or run holds it, BatchError if it cannot be made."""
    from auvpf import folders

    with ExitStack() as stack:
        try:
            if outdir.exists() and not outdir.is_dir():
                raise ConfigError([f"auvpf: output folder {outdir} is not a folder (expected a folder or a new path)"])
            stack.enter_context(folders.claim(outdir, subfolders=(PLOTS_DIR,)))
        except folders.FolderBusy as exc:
            raise ConfigError([f"auvpf: {exc}"]) from None
        except OSError as exc:
            raise BatchError(f"output folder {outdir}: cannot use it: {exc.strerror or exc}") from None
        yield


def _run_claimed(suite: LoadedSuite, outdir: Path, junit: Path, start: float, *, workers: int | None,
                 scheduler: str | None, connect_timeout: float | None, worker_timeout: float | None,
                 resume: bool, force: bool, plots: bool,
                 progress: Callable[[int, int], None] | None,
                 runner: Callable[[Task], dict]) -> BatchOutcome:  # fmt: skip
    """The body of :func:`run_suite`, with the output folder claimed."""
    if workers is not None and workers < 1:
        raise ConfigError([f"--workers: must be >= 1 (got {workers})"])
    if not resume and not force and any((outdir / f).exists() for f in (RESULTS_FILE, MANIFEST_FILE)):
        raise ConfigError(
            [f"auvpf: output folder {outdir} already holds a batch (use --resume to complete it, "
             "--force to start it again, or -o DIR)"]  # fmt: skip
        )
    tasks, invalid = make_tasks(suite)
    if scheduler is not None:  # before any file is written
        client = _connect(scheduler, connect_timeout, worker_timeout)
    else:
        client = None
    try:
        store = _Store(outdir, tasks, _header(suite), {sc.name: sc for sc in suite.scenarios})
        store.open(resume)
        try:
            if progress is not None:
                progress(len(store.rows), len(tasks))

            def on_done(task: Task, outcome: dict) -> None:
                store.add(task, outcome)
                if progress is not None:
                    progress(len(store.rows), len(tasks))

            for key, outcome in invalid.items():
                if key not in store.rows:
                    on_done(store.task(key), outcome)
            todo = [t for t in tasks if t.key not in store.rows]
            if todo and client is not None:
                _execute_dask(todo, client, on_done, runner)
            elif todo:
                _execute_local(todo, min(workers or default_workers(), len(todo)), on_done, runner)
        finally:
            store.close()
        verdicts = [_verdict(sc, store.rows_of(sc), store.times_of(sc)) for sc in suite.scenarios]
        store.rewrite()
        if plots:
            folder = outdir / PLOTS_DIR
            if folder.is_dir():
                for old in folder.glob("*.png"):
                    old.unlink()
            for sc in suite.scenarios:
                write_plots(folder, sc, store.rows_of(sc), store.series_of(sc))
        junit.parent.mkdir(parents=True, exist_ok=True)
        wall = time.perf_counter() - start
        write_junit(junit, suite.name, verdicts, wall)
    except OSError as exc:
        raise BatchError(f"{outdir}: cannot write the outputs: {exc.strerror or exc}") from None
    finally:
        if client is not None:
            client.close()
    return BatchOutcome(suite.name, outdir, junit, verdicts, len(tasks), store.ran, wall)
