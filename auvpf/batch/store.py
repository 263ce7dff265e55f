"""The store of a batch: the rows of results.csv and the lines of series.jsonl, appended
as runs finish and rewritten sorted and atomically; batch.json, the fingerprint that
``--resume`` checks before it keeps the finished rows."""

from __future__ import annotations

import csv
import hashlib
import io
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from auvpf.batch.draws import _parameters
from auvpf.batch.suite import LoadedScenario, LoadedSuite, _at
from auvpf.batch.tasks import Task
from auvpf.batch.verdicts import LOST, _fmt, _judge_row
from auvpf.config import ConfigError, resolved_mission_dict
from auvpf.folders import Staging, write_atomic

__all__ = ["RESULTS_FILE", "SERIES_FILE", "MANIFEST_FILE", "FRONT_COLUMNS"]

RESULTS_FILE = "results.csv"
SERIES_FILE = "series.jsonl"
MANIFEST_FILE = "batch.json"

FRONT_COLUMNS = ("scenario", "run", "seed", "result", "failed", "error", "status", "reason")
"""The first columns of results.csv; then the summary metrics, then the run's parameters."""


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
    try:
        mission = task.explicit()
    except ValidationError:  # an invalid draw (its row says so): the scenario's values
        mission = task.mission
    values.update(_parameters(mission))
    return {c: _fmt(values.get(c)) for c in header}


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
            [
                f"{path}: line {line}, column {column}: --resume: byte 0x{data[exc.start]:02x} is not UTF-8 text "
                "(the file is damaged; use --force to start the batch again)"
            ]  # fmt: skip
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
    return [dict(zip(header, r, strict=True)) for r in reader if len(r) == len(header) and r[1].isdigit()]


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
    """sha256 of the columns and of every run's explicit mission: what --resume checks.
    The JSON text of ``{"header": header, "runs": [[scenario, run, seed, series_step,
    mission], ...]}`` (keys sorted) is hashed as it is made, one run at a time, so that
    the memory does not grow with the number of runs (the same digest as hashing it
    whole)."""
    h = hashlib.sha256()
    h.update(('{"header": ' + json.dumps(header, sort_keys=True) + ', "runs": [').encode("utf-8"))
    for n, t in enumerate(tasks):
        try:
            mission = resolved_mission_dict(t.explicit())
        except ValidationError:
            mission = resolved_mission_dict(t.mission)
        entry = json.dumps([t.scenario, t.run, t.seed, t.series_step, mission], sort_keys=True)
        h.update(((", " if n else "") + entry).encode("utf-8"))
    h.update(b"]}")
    return h.hexdigest()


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

    def open(self, resume: bool, staged: dict[str, bytes] | None = None) -> None:
        """Start afresh, or keep the finished rows of an earlier batch of the same suite.
        batch.json (``complete`` false until :meth:`finish`), the rewritten results.csv
        and series.jsonl and the files ``staged`` (name in the output folder -> bytes: the
        JUnit file that says the batch is incomplete) replace the old ones together
        (:func:`auvpf.folders.commit`)."""
        fingerprint = _fingerprint(self.tasks, self.header)
        self.outdir.mkdir(parents=True, exist_ok=True)
        if resume and (self.results.exists() or self.manifest.exists()):
            try:
                old = json.loads(self.manifest.read_text(encoding="utf-8"))["fingerprint"]
            except (OSError, ValueError, KeyError, TypeError):
                old = None
            if old != fingerprint:
                raise ConfigError(
                    [
                        f"{self.outdir}: --resume: the results there are not from this suite (its runs "
                        f"or missions differ, or {MANIFEST_FILE} is missing); run without --resume to "
                        "start again, or choose another -o"
                    ]  # fmt: skip
                )
            series = _read_series(self.series_path)
            for r in _read_rows(self.results, self.header):
                key = (r["scenario"], int(r["run"]))
                # run again: an interrupted or lost run, and one whose series line is missing or torn (a kill
                # between the two appends, or a damaged series.jsonl): every kept row has its line
                kept = r["status"] != "interrupted" and r["result"] != LOST and key in series
                if key in self.order and kept:
                    self.rows.setdefault(key, r)
            self.series = {k: v for k, v in series.items() if k in self.rows}
        self.fingerprint = fingerprint
        stage = Staging(self.outdir)
        try:
            files = {
                **(staged or {}),
                MANIFEST_FILE: self._manifest(False, False),
                RESULTS_FILE: self._results_bytes(),
                SERIES_FILE: self._series_bytes(),
            }
            for name, data in files.items():
                stage.write(name, data)
            stage.commit(last=MANIFEST_FILE)
        finally:
            stage.discard()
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

    def _results_bytes(self) -> bytes:
        return _csv_text(self.header, [self.rows[k] for k in self._sorted(self.rows)]).encode("utf-8")

    def _series_bytes(self) -> bytes:
        return "".join(json.dumps(self.series[k]) + "\n" for k in self._sorted(self.series)).encode("utf-8")

    def _manifest(self, complete: bool, interrupted: bool) -> bytes:
        manifest = {"suite_runs": len(self.tasks), "fingerprint": self.fingerprint, "complete": complete,
                    "finished_runs": len(self.rows)}  # fmt: skip
        if interrupted:
            manifest["interrupted"] = True
        return (json.dumps(manifest) + "\n").encode("utf-8")

    def rewrite(self) -> None:
        write_atomic(self.results, self._results_bytes())
        write_atomic(self.series_path, self._series_bytes())

    def finish(self, complete: bool, interrupted: bool = False) -> None:
        """batch.json: ``complete`` true once every output of the batch is written (the
        last write of a batch), or false with ``interrupted``."""
        write_atomic(self.manifest, self._manifest(complete, interrupted))

    def rows_of(self, sc: LoadedScenario) -> list[dict[str, str]]:
        return [self.rows[(sc.name, i)] for i in range(sc.spec.runs) if (sc.name, i) in self.rows]

    def series_of(self, sc: LoadedScenario) -> dict[int, dict]:
        return {i: self.series[(sc.name, i)] for i in range(sc.spec.runs) if (sc.name, i) in self.series}

    def times_of(self, sc: LoadedScenario) -> dict[int, float]:
        return {i: float(rec.get("wall_time_s") or 0.0) for i, rec in self.series_of(sc).items()}
