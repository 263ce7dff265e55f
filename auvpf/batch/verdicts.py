"""Pass and fail: each row of results.csv against the per-run expectations, and each
scenario over its runs (percentiles, fractions, errors), as :class:`ScenarioVerdict`."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from auvpf.batch.suite import LoadedScenario

__all__ = ["ScenarioVerdict"]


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


def _text(value: Any, null: str = "", number: Callable[[float], str] = repr) -> str:
    """A summary value as text: ``null`` for None, true or false for a flag, ``number(x)``
    for a float, a word on one line, a list or a mapping as compact JSON (floats as
    repr), anything else (an integer) as str."""
    if value is None:
        return null
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return number(value)
    if isinstance(value, str):
        return " | ".join(value.splitlines())  # one line per row
    if isinstance(value, (list, dict)):
        return json.dumps(value, separators=(",", ":"))  # floats as repr, like the rest
    return str(value)


def _fmt(value: Any) -> str:
    """The text of a value in results.csv: repr for floats (shortest exact form), empty
    for None."""
    return _text(value)


def _show(value: Any) -> str:
    """A value as a message shows what it got: 6 significant digits, null for None."""
    return _text(value, "null", "{:.6g}".format)


def _judge_row(row: dict[str, str], sc: LoadedScenario) -> None:
    """Fill ``result`` and ``failed`` of one row from the per-run expectations and the
    fractions: a row is ``fail`` when it counts against a fraction's bound (the scenario
    passes while the fraction holds): for ``fraction(E) >= F`` (or ``>``) a run where E
    does not hold, for ``fraction(E) <= F`` (or ``<``) a run where E holds, for ``==``
    none."""
    failed = []
    for exp in sc.expectations:
        one = exp.inner if exp.inner is not None else exp
        if one.quantile is None:
            got = _value(row, one.metric, sc.metrics.get(one.metric, "number"))
            holds = one.holds(got)
            if exp.inner is None or exp.op in (">=", ">"):
                against, text = not holds, f"{one.text}: got {_show(got)}"
            elif exp.op in ("<=", "<"):
                against, text = holds, f"{exp.text}: this run has {one.text} (got {_show(got)})"
            else:
                against, text = False, ""
            if against and text not in failed:
                failed.append(text)
    row["failed"] = "; ".join(failed)
    result = "error" if row["error"] else ("fail" if failed else "pass")
    row["result"] = LOST if row["error"] == LOST else result


LOST = "lost"
"""The ``error`` and ``result`` of a run lost to the infrastructure (the Dask scheduler went
away, :mod:`auvpf.batch.dask`): not a failure of its scenario; ``--resume`` runs it again."""


@dataclass
class ScenarioVerdict:
    """The outcome of one scenario over all its runs."""

    name: str
    runs: int
    failures: list[str] = field(default_factory=list)  # failed expectations, with values
    errors: list[str] = field(default_factory=list)  # runs that raised or whose worker died
    percentiles: dict[str, float | None] = field(default_factory=dict)
    fractions: dict[str, float] = field(default_factory=dict)  # inner expectation: fraction of runs
    failed_runs: int = 0
    time_s: float = 0.0

    @property
    def passed(self) -> bool:
        return not self.failures and not self.errors

    def lines(self) -> list[str]:
        out = [f"{self.name}: {'pass' if self.passed else 'FAIL'}, {self.runs} run(s), {self.failed_runs} failed"]
        out += [f"  percentile: {k} = {_show(v)}" for k, v in self.percentiles.items()]
        out += [f"  fraction: {k} = {_show(v)}" for k, v in self.fractions.items()]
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
    lost = [r for r in rows if r["error"] == LOST]
    if lost:
        v.errors.append(f"{len(lost)} run(s) lost to the infrastructure, not failed (first: run {lost[0]['run']}: "
                        f"{lost[0]['reason']}); complete them with auvpf batch --resume")  # fmt: skip
    errored = [r for r in rows if r["error"] and r["error"] != LOST]
    if errored:
        first = errored[0]
        more = f"; {len(errored)} of {sc.spec.runs} runs" if len(errored) > 1 else ""
        v.errors.append(f"run {first['run']}: {first['error']}: {first['reason']}{more}")
    for exp in sc.expectations:
        kind = sc.metrics.get(exp.metric, "number")
        if exp.inner is not None:  # runs without a row (missing) count as not holding
            held = sum(1 for r in rows if exp.inner.holds(_value(r, exp.metric, kind)))
            frac = held / sc.spec.runs
            v.fractions[exp.inner.text] = frac
            if not exp.holds(frac):
                v.failures.append(f"{exp.text}: got {_show(frac)} ({held} of {sc.spec.runs} runs)")
            continue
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
