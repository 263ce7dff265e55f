"""``auvpf compare``: one mission with each of several controllers, side by side (issue 14).

:func:`compare` runs the mission once per controller as given (the *nominal* run) and,
with ``runs`` N, a Monte Carlo of N runs per controller with the **same draws** for
each (:func:`auvpf.batch.draw_mission` with a :class:`auvpf.batch.Dispersion`, by default
the batch dispersion's defaults: every true vehicle parameter x U(1 +- 0.15), the
controller keeps the nominal vehicle; ``--dispersion KEY=VALUE`` sets its keys, parsed by
:func:`parse_dispersion`; run i of every controller draws from the same
``SeedSequence(seed, spawn_key=(i, k))``). The runs go to the batch package's local
worker processes (:mod:`auvpf.batch.local`).

Every metric compared is a common one, defined the same way for every controller
(:data:`METRICS`: the true distance to the path, the depth and heading errors against
its nearest point, the control effort and the input peaks, from
:func:`auvpf.report.summary.summarise`); d_e and the estimates belong to the chapter's
controller and are not compared.

Outputs (in the output folder, default ``runs/compare/<mission name>/``), written as
``auvpf run`` writes its own: the folder locked (:func:`auvpf.folders.claim`), every file
staged and moved into place together (:func:`auvpf.folders.commit`), comparison.json last:

====================  ======================================================================
comparison.csv        one row per controller and run (``nominal``, then 0 .. N-1): the
                      controller, run, seed, status, reason, then every metric of
                      :data:`METRICS` and the wall time
comparison.json       the mission, the controllers, runs, seed and dispersion (every key of
                      :class:`auvpf.batch.Dispersion`; null without runs), the metrics (unit, which
                      way is better), the table printed (per metric and controller: the
                      nominal value, or with runs the median and 95th percentile over the
                      runs that ended ok) and every row
trajectories.png      the path and each controller's trajectory (nominal runs), from above
                      and in 3-D (east, north, z down, equal aspect)
errors.png            distance to the path (log scale), depth error and heading error
                      against t, one curve per controller
inputs.png            tau_u, tau_p, tau_q, tau_r against t per controller, and the limits
                      of the mission's actuators where it has them
distributions.png     with runs: per controller the distribution of the steady distance to
                      the path (max) and of the energy, side by side (box and the runs)
====================  ======================================================================

Which is better: for each metric the controller whose value (median with runs; ties
broken by the 95th percentile) is lowest; none when a controller has no value (every
run failed) or the values are equal."""

from __future__ import annotations

import io
import json
import math
import os
import time
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from auvpf.batch.suite import _at
from auvpf.config import ConfigError, Mission

__all__ = [
    "CSV_FILE",
    "JSON_FILE",
    "FIGURES",
    "OUTPUT_FILES",
    "Metric",
    "METRICS",
    "controller_names",
    "default_controllers",
    "parse_controllers",
    "parse_dispersion",
    "NOMINAL",
    "run_compare_task",
    "Comparison",
    "compare",
]

CSV_FILE = "comparison.csv"


JSON_FILE = "comparison.json"


FIGURES = ("trajectories.png", "errors.png", "inputs.png", "distributions.png")


OUTPUT_FILES = (CSV_FILE, JSON_FILE, *FIGURES)
"""Every file :func:`compare` may write: a folder holding any of them holds a comparison."""


_TAUS = ("tau_u", "tau_p", "tau_q", "tau_r")


_TAU_UNITS = ("N", "N m", "N m", "N m")


_TAU_SQ_UNITS = ("N^2 s", "N^2 m^2 s", "N^2 m^2 s", "N^2 m^2 s")


@dataclass(frozen=True)
class Metric:
    """One compared metric: its path in summary.json, a label, its unit; lower is better
    (of its absolute value for a signed one)."""

    key: str
    label: str
    unit: str
    kinds: tuple[str, ...] = ("path_following", "parking", "waypoints")
    actuators: bool = False  # only for a mission with the actuators key (saturation, commands)

    def applies(self, mission: Mission) -> bool:
        """Whether the metric is defined for ``mission`` (its kind, its actuators)."""
        return mission.kind in self.kinds and (not self.actuators or getattr(mission, "actuators", None) is not None)


METRICS: tuple[Metric, ...] = (
    Metric("steady.dist_path_max", "steady distance to the path, max", "m"),
    Metric("steady.dist_path_mean", "steady distance to the path, mean", "m"),
    Metric("steady.depth_error_abs_max", "steady |depth error|, max", "m"),
    Metric("steady.depth_error_rms", "steady depth error, rms", "m"),
    Metric("steady.heading_error_abs_max", "steady |heading error|, max", "rad"),
    Metric("steady.heading_error_rms", "steady heading error, rms", "rad"),
    Metric("effort.energy_J", "energy, int |tau_u u| dt", "J"),
    Metric("effort.steady.power_mean_W", "steady mean power |tau_u u|", "W"),
    *(Metric(f"effort.tau_sq_int.{n}", f"int {n}^2 dt", u) for n, u in zip(_TAUS, _TAU_SQ_UNITS, strict=True)),
    *(Metric(f"max_abs_tau.{n}", f"max |{n}|", u) for n, u in zip(_TAUS, _TAU_UNITS, strict=True)),
    *(
        Metric(f"max_abs_tau_cmd.{n}", f"max |{n} commanded|", u, actuators=True)
        for n, u in zip(_TAUS, _TAU_UNITS, strict=True)
    ),
    *(Metric(f"saturation.{n}.fraction", f"time at a limit, {n}", "fraction", actuators=True) for n in _TAUS),
    Metric("waypoints.worst_closest_approach", "worst closest approach to a waypoint", "m", ("waypoints",)),
    Metric("waypoints.not_reached_count", "waypoints not reached", "count", ("waypoints",)),
    Metric("parking.final_position_error", "final position error", "m", ("parking",)),
    Metric("parking.final_heading_error_abs", "final |heading error|", "rad", ("parking",)),
)
"""The common metrics, in the order of comparison.csv and of the printed table. Every one
is lower-is-better. The commanded peaks and the fractions of the time at a limit exist with the mission's
``actuators`` key only. The waypoint and parking ones are derived from summary.json's
``waypoints`` (the largest ``closest_approach``, the length of ``not_reached``) and
``parking`` (``final_position_error``, |``final_heading_error``|)."""


def controller_names() -> tuple[str, ...]:
    """The controller kinds of :data:`auvpf.controllers.CONTROLLERS`, in registry order."""
    from auvpf.controllers import CONTROLLERS

    return CONTROLLERS.names


def default_controllers() -> tuple[str, ...]:
    """Every controller kind there is (``--controllers`` when not given)."""
    return controller_names()


def parse_controllers(text: str) -> tuple[str, ...]:
    """The names of ``--controllers`` (comma-separated), checked: ConfigError with one
    line for an empty entry, an unknown name or a name given twice."""
    known = controller_names()
    names = tuple(n.strip() for n in text.split(","))
    problems = []
    for n in names:
        if not n:
            problems.append(f"--controllers: an empty name in {text!r} (expected names separated by commas, "
                            f"from: {', '.join(known)})")  # fmt: skip
        elif n not in known:
            problems.append(f"--controllers: unknown controller {n!r} (expected one of: {', '.join(known)})")
    seen = set()
    for n in names:
        if n and n in seen and n in known:
            problems.append(f"--controllers: {n!r} is given twice (expected each controller once)")
        seen.add(n)
    if problems:
        raise ConfigError(list(dict.fromkeys(problems)))
    return names


def parse_dispersion(items: Sequence[str], mission: Mission) -> Any:
    """The :class:`auvpf.batch.Dispersion` of ``--dispersion KEY=VALUE`` options (a key
    not given keeps its default, as in a suite scenario; VALUE read as a YAML scalar, so
    ``true``, ``0.05``), validated by that model; ConfigError with one line per problem,
    each naming the option and the key: an item without ``=``, an unknown key, a key given
    twice, a value the model refuses, a current dispersion for a mission without one."""
    from pydantic import ValidationError

    from auvpf.batch import Dispersion
    from auvpf.config import parse_yaml
    from auvpf.config.messages import _problems, close_key

    keys = list(Dispersion.model_fields)
    data: dict[str, Any] = {}
    raw: dict[str, str] = {}
    problems = []
    for item in items:
        key, eq, text = (part.strip() for part in item.partition("="))
        if not eq or not key:
            problems.append(f"--dispersion {item!r}: expected KEY=VALUE, for example parameter_spread=0.05")
        elif key not in keys:
            close = close_key(key, keys)
            hint = f"did you mean {close!r}? " if close else ""
            problems.append(f"--dispersion {key}: unknown key ({hint}expected one of: {', '.join(keys)})")
        elif key in data:
            problems.append(f"--dispersion {key}: given twice (expected each key once)")
        else:
            try:
                data[key] = parse_yaml(text, f"--dispersion {key}", "value") if text else None
            except ConfigError:
                data[key] = text  # not a YAML scalar: the model says what it expected
            raw[key] = text
    if not problems:
        try:
            dispersion = Dispersion.model_validate(data)
        except ValidationError as exc:
            problems += [f"--dispersion {'.'.join(map(str, loc))}: {text}"
                         for loc, _, text in _problems(exc, data, model=Dispersion)]  # fmt: skip
        else:
            problem = dispersion.current_problem(mission)
            if problem is not None:
                problems.append(f"--dispersion {problem[0]}: {problem[1]}")
    if problems:
        raise ConfigError(problems)
    return dispersion


# --------------------------------------------------------------------------- the runs
NOMINAL = -1
"""The run index of a nominal run (the mission as given); Monte Carlo runs are 0 .. N-1."""


_SERIES = ("t", "x", "y", "z", "dist_path", *_TAUS)


_MAX_SERIES_ROWS = 20000


def _derived(summary: dict) -> dict:
    """summary.json with the derived waypoint and parking metrics of :data:`METRICS`."""
    s = dict(summary)
    wp = s.get("waypoints")
    if isinstance(wp, dict):
        approaches = [w.get("closest_approach") for w in wp.get("waypoints", [])]
        approaches = [a for a in approaches if a is not None]
        s["waypoints"] = {**wp, "worst_closest_approach": max(approaches) if approaches else None,
                          "not_reached_count": len(wp.get("not_reached", []))}  # fmt: skip
    pk = s.get("parking")
    if isinstance(pk, dict):
        h = pk.get("final_heading_error")
        s["parking"] = {**pk, "final_heading_error_abs": abs(h) if h is not None else None}
    return s


def run_compare_task(task: Any) -> dict:
    """Simulate one run of a comparison (in a worker; ``task`` a :class:`auvpf.batch.Task`,
    ``task.run`` :data:`NOMINAL` for a nominal run). Returns ``{"summary", "series",
    "wall_time_s", "error", "reason"}``; ``series`` (nominal runs only) holds the columns
    the figures draw, at most :data:`_MAX_SERIES_ROWS` rows. An exception is returned
    as ``error="raised"`` with its text."""
    start = time.perf_counter()
    try:
        from auvpf.report.figures.common import _flow_speed
        from auvpf.report.summary import summarise
        from auvpf.run import simulate

        result = simulate.run(task.mission)
        summary = _derived(summarise(result))
        series = None
        if task.run == NOMINAL:
            traj = result.trajectory
            stride = max(1, -(-len(traj) // _MAX_SERIES_ROWS))
            cols = list(result.columns)
            series = {n: traj[::stride, cols.index(n)].copy() for n in _SERIES}
            for j, n in enumerate(simulate.PATH_ERROR_COLUMNS):
                series[n] = result.path_errors[::stride, j].copy()
            if task.mission.current is not None:  # the current at the vehicle, for the plan view's arrow
                for n in ("current_x", "current_y"):
                    series[n] = traj[::stride, cols.index(n)].copy()
            for n in _TAUS:  # the commanded inputs, where the actuators make them differ
                if f"{n}_cmd" in cols:
                    series[f"{n}_cmd"] = traj[::stride, cols.index(f"{n}_cmd")].copy()
            flow = ("u", "theta", "psi", "current_x", "current_y", "current_z")
            series["u_flow"] = np.array(_flow_speed({n: traj[::stride, cols.index(n)] for n in flow
                                                           if n in cols}))  # fmt: skip
        return {"summary": summary, "series": series, "wall_time_s": time.perf_counter() - start,
                "error": "", "reason": ""}  # fmt: skip
    except Exception as exc:  # noqa: BLE001 - a failing run is reported as failed
        return {"summary": None, "series": None, "wall_time_s": time.perf_counter() - start,
                "error": "raised", "reason": f"{type(exc).__name__}: {exc}"}  # fmt: skip


@dataclass
class Comparison:
    """What :func:`compare` did: the rows (one per controller and run), the table, where."""

    mission: str
    kind: str
    controllers: tuple[str, ...]
    runs: int
    seed: int
    outdir: Path
    rows: list[dict]
    table: list[dict]
    wall_time_s: float
    series: dict = field(default_factory=dict)
    notes: list = field(
        default_factory=list
    )  # controllers without gains in the mission (gains or gains_for): run with shipped gains
    dispersion: Any = None  # the auvpf.batch.Dispersion of the runs (None without runs)

    @property
    def failed(self) -> list[dict]:
        return [r for r in self.rows if r["status"] != "ok"]

    def lines(self) -> list[str]:
        """The table printed by ``auvpf compare``: per metric, each controller's value (the
        nominal run; with runs the median / 95th percentile over the draws that ended ok
        for every controller) and which is better; then the failed runs and the folder."""
        mc = self.runs > 0
        head = ["metric", "unit", *self.controllers, "better"]
        body = []
        for t in self.table:
            cells = [_cell(t["values"][c], mc) for c in self.controllers]
            body.append([t["label"], t["unit"], *cells, t["better"] or "-"])
        ok = ["runs ok", "", *(self._ok_text(c) for c in self.controllers), ""]
        rows = [head, ok, *body]
        widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
        out = [
            "  ".join(
                v.ljust(w) if i < 2 else v.rjust(w) for i, (v, w) in enumerate(zip(r, widths, strict=True))
            ).rstrip()
            for r in rows
        ]
        n = self.table[0]["values"] if self.table else {}
        common = next((v["n"] for v in n.values() if v), 0) if mc else 0
        what = (f"median / p95 over the {common} of {self.runs} runs (seed {self.seed}{self._dispersion_text()}) "
                f"that ended ok for {'every controller' if len(self.controllers) > 1 else 'it'}"
                if mc else "nominal run")  # fmt: skip
        out.insert(0, f"{self.mission}: {' vs '.join(self.controllers)}, {what}")
        out[1:1] = [f"{self.mission}: {n}" for n in self.notes]
        for r in self.failed:
            run = "nominal run" if r["run"] == "nominal" else f"run {r['run']}"
            out.append(f"{self.mission}: {r['controller']}: {run} {r['status']}: {r['reason']}")
        out.append(f"{self.mission}: {len(self.rows)} run(s) in {self.wall_time_s:.1f} s -> {self.outdir}")
        return out

    def _dispersion_text(self) -> str:
        """``; dispersion KEY=VALUE ...``: the keys that differ from their defaults ("" for
        the default dispersion)."""
        from auvpf.batch import Dispersion

        if self.dispersion is None:
            return ""
        default = Dispersion().model_dump()
        changed = [f"{k}={_value_text(v)}" for k, v in self.dispersion.model_dump().items() if v != default[k]]
        return f"; dispersion {' '.join(changed)}" if changed else ""

    def _ok_text(self, c: str) -> str:
        mine = [r for r in self.rows if r["controller"] == c and (r["run"] != "nominal" or self.runs == 0)]
        return f"{sum(r['status'] == 'ok' for r in mine)}/{len(mine)}"


def _value_text(v: Any) -> str:
    """A dispersion value as written on the command line: true/false, a float's repr."""
    return ("true" if v else "false") if isinstance(v, bool) else repr(v)


def _cell(v: dict | None, mc: bool) -> str:
    if v is None:
        return "failed"
    if mc:
        return f"{_g(v['median'])} / {_g(v['p95'])}"
    return _g(v["value"])


def _g(x: float | None) -> str:
    return "-" if x is None else f"{x:.4g}"


def _tasks(mission: Mission, controllers: Sequence[str], runs: int, seed: int,
           dispersion: Any) -> tuple[list, list[str]]:  # fmt: skip
    """The nominal run of each controller, then its Monte Carlo runs (the same draws with
    ``dispersion``); and the notes of the controllers run with shipped gains."""
    from pydantic import ValidationError

    from auvpf.batch import Task, draw_mission, series_step
    from auvpf.config import with_controller

    tasks, notes = [], []
    for c in controllers:
        m, note = with_controller(mission, c)
        if note:
            notes.append(note)
        tasks.append(Task(c, NOMINAL, seed, m, series_step(m)))
        for i in range(runs):
            try:
                drawn = draw_mission(m, dispersion, seed, i)
            except ValidationError as exc:  # a draw the mission cannot take: that run fails
                drawn = exc
            tasks.append(Task(c, i, seed, drawn, series_step(m)))
    return tasks, notes


def _row(task: Any, outcome: dict, mission: Mission) -> dict:
    s = outcome["summary"]
    status = s["status"] if s is not None else "failed"
    reason = s["reason"] if s is not None else outcome["reason"]
    row = {"controller": task.scenario, "run": "nominal" if task.run == NOMINAL else task.run, "seed": task.seed,
           "status": status, "reason": reason}  # fmt: skip
    for m in METRICS:
        if m.applies(mission):
            row[m.key] = _at(s, m.key) if s is not None else None
    row["wall_time_s"] = outcome["wall_time_s"]
    return row


def _table(rows: list[dict], controllers: Sequence[str], runs: int, mission: Mission) -> list[dict]:
    """Per metric: each controller's value (nominal; with runs, the median and 95th
    percentile over the draws whose runs ended ok for every controller, so that each
    statistic is over the same draws) and the better controller."""
    table = []
    ok = {(r["controller"], r["run"]) for r in rows if r["status"] == "ok"}
    common = [i for i in range(runs) if all((c, i) in ok for c in controllers)]
    for m in METRICS:
        if not m.applies(mission):
            continue
        values: dict[str, dict | None] = {}
        for c in controllers:
            wanted = ["nominal"] if runs == 0 else common
            mine = [r for r in rows if r["controller"] == c and r["run"] in wanted]
            vals = [float(r[m.key]) for r in mine if r["status"] == "ok" and r[m.key] is not None]
            if runs == 0:
                values[c] = {"value": vals[0]} if vals else None
            else:
                values[c] = ({"median": float(np.median(vals)), "p95": float(np.quantile(vals, 0.95)), "n": len(vals)}
                             if vals else None)  # fmt: skip
        table.append({"key": m.key, "label": m.label, "unit": m.unit, "values": values,
                      "better": _better(values, runs > 0)})  # fmt: skip
    return table


def _better(values: dict[str, dict | None], mc: bool) -> str | None:
    if len(values) < 2 or any(v is None for v in values.values()):
        return None
    keyed = {c: ((v["median"], v["p95"]) if mc else (v["value"],)) for c, v in values.items()}
    best = min(keyed.values())
    winners = [c for c, k in keyed.items() if k == best]
    return winners[0] if len(winners) == 1 else None


def compare(mission: Mission, controllers: Sequence[str], outdir: Path, *, runs: int = 0, seed: int = 0,
            dispersion: Any = None, workers: int | None = None, force: bool = False, plots: bool = True,
            progress: Callable[[int, int], None] | None = None,
            runner: Callable[[Any], dict] = run_compare_task) -> Comparison:  # fmt: skip
    """Run ``mission`` with each controller (and ``runs`` Monte Carlo runs each, seed
    ``seed``, drawn with ``dispersion``, an :class:`auvpf.batch.Dispersion`, default
    ``Dispersion()``) and write the outputs of the module docstring into ``outdir``. ConfigError
    for bad input (a controller the mission cannot take, a folder that holds a comparison
    without ``force`` or is in use); OSError when the outputs cannot be written. A run
    that fails or raises is a row with its status, not an exception."""
    from auvpf import folders
    from auvpf.batch.local import _execute_local, default_workers

    start = time.perf_counter()
    from auvpf.batch import Dispersion

    if runs < 0:
        raise ConfigError([f"--runs: must be >= 0 (got {runs})"])
    dispersion = (dispersion if dispersion is not None else Dispersion()) if runs else None
    tasks, notes = _tasks(mission, controllers, runs, seed, dispersion)
    outdir = Path(outdir)
    if outdir.exists() and not outdir.is_dir():
        raise ConfigError([f"auvpf: output folder {outdir} is not a folder (expected a folder or a new path)"])
    with ExitStack() as stack:
        try:
            stack.enter_context(folders.claim(outdir))
        except folders.FolderBusy as exc:
            raise ConfigError([f"auvpf: {exc}"]) from None
        held = [n for n in OUTPUT_FILES if (outdir / n).exists()]
        if held and not force:
            raise ConfigError([f"auvpf: output folder {outdir} already holds a comparison "
                               "(use --force to replace it, or -o DIR)"])  # fmt: skip
        outcomes: dict[tuple[str, int], dict] = {}
        bad = {t.key: t for t in tasks if not isinstance(t.mission, Mission)}
        for key, t in bad.items():
            outcomes[key] = {"summary": None, "series": None, "wall_time_s": 0.0, "error": "raised",
                             "reason": f"invalid drawn mission: {t.mission}"}  # fmt: skip
        todo = [t for t in tasks if t.key not in bad]

        def on_done(task: Any, outcome: dict) -> None:
            outcomes[task.key] = outcome
            if progress is not None:
                progress(len(outcomes), len(tasks))

        if todo:
            _execute_local(todo, min(workers or default_workers(), len(todo)), on_done, runner)
        rows = [_row(t, outcomes[t.key], mission) for t in tasks]
        table = _table(rows, controllers, runs, mission)
        series = {t.scenario: outcomes[t.key]["series"] for t in tasks if t.run == NOMINAL}
        result = Comparison(mission.name, mission.kind, tuple(controllers), runs, seed, outdir, rows, table,
                            time.perf_counter() - start, series, notes, dispersion)  # fmt: skip
        _write(result, mission, plots)
    result.wall_time_s = time.perf_counter() - start
    return result


# --------------------------------------------------------------------------- files
def _csv_text(rows: list[dict]) -> str:
    import csv

    buf = io.StringIO()
    header = list(rows[0])
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for r in rows:
        w.writerow(["" if r[k] is None else (repr(r[k]) if isinstance(r[k], float) else r[k]) for k in header])
    return buf.getvalue()


def _json_text(c: Comparison, mission: Mission) -> str:
    from auvpf.run.problem import steady_from

    doc = {
        "mission": c.mission,
        "kind": c.kind,
        "controllers": list(c.controllers),
        "notes": list(c.notes),
        "runs": c.runs,
        "seed": c.seed,
        "dispersion": c.dispersion.model_dump() if c.dispersion is not None else None,
        "steady_from_t": steady_from(mission),
        "metrics": [
            {"key": m.key, "label": m.label, "unit": m.unit, "better": "lower"} for m in METRICS if m.applies(mission)
        ],  # fmt: skip
        "table": c.table,
        "rows": c.rows,
    }
    return json.dumps(_finite(doc), indent=2, allow_nan=False) + "\n"


def _finite(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def _write(c: Comparison, mission: Mission, plots: bool) -> None:
    """Stage every file, then move them into place together, comparison.json last
    (:func:`auvpf.folders.commit`); figures of an earlier comparison not drawn now are
    removed."""
    from auvpf.folders import Staging

    stage = Staging(c.outdir)
    try:
        files = {CSV_FILE: _csv_text(c.rows).encode("utf-8"), JSON_FILE: _json_text(c, mission).encode("utf-8")}
        if plots:
            from auvpf.compare.plots import draw

            files.update(draw(c, mission))
        for name, data in files.items():
            stage.write(name, data)
    except BaseException:
        stage.discard()
        raise
    remove = [n for n in FIGURES if n not in stage.done and os.path.lexists(c.outdir / n)]
    stage.commit(remove=remove, last=JSON_FILE)
