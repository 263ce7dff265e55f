"""The output reference (docs/outputs.md), generated from the tables that define the
outputs: the columns of trajectory.csv (:data:`auvpf.layout.TRAJECTORY_UNITS`), of
estimates.csv (:data:`auvpf.layout.THETA_NAMES`, :data:`auvpf.layout.THETA_EXPR`), the keys
of summary.json (:data:`auvpf.report.summary.SUMMARY_KEYS`), the columns of results.csv
(:data:`auvpf.batch.store.FRONT_COLUMNS`) and of comparison.csv
(:data:`auvpf.compare.comparison.METRICS`)."""

from __future__ import annotations

__all__ = ["render_outputs", "FRONT_MEANINGS"]

FRONT_MEANINGS = {
    "scenario": ("text", "the scenario's name"),
    "run": ("index", "the run, 0 .. runs - 1"),
    "seed": ("integer", "the scenario's seed (run i draws from SeedSequence(seed, spawn_key=(i, k)))"),
    "result": ("text", "`pass` or `fail` (the run's expectations), or `error` (the run gave no summary)"),
    "failed": ("text", "the expectations that failed, separated by `; `"),
    "error": ("text", "empty, or why the run gave no summary: `raised` (an exception), `worker died`"),
    "status": ("text", "summary.json's status (`failed` when there is no summary)"),
    "reason": ("text", "summary.json's reason"),
}
"""The unit and meaning of each of :data:`auvpf.batch.store.FRONT_COLUMNS`."""


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _table(head: tuple[str, ...], rows: list[tuple]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(_cell(c) for c in r) + " |" for r in rows]
    return out + [""]


_INTRO = {
    "trajectory": "One row per saved sample (every `simulation.output_step`), values with 10 significant digits, "
    "in this order:",
    "estimates": "`t` (s), then every adaptive estimate of the chapter's controller, in the order of the "
    "closed-loop state: theta1 (surge loop, 13.49), theta2 (bounds of the surge loop's disturbances, 13.49), theta3 "
    "(attitude loop, 13.60), theta4 (bounds of the attitude loop's disturbances, 13.60). Each estimates the "
    "parameter expression beside it, in that expression's unit (vehicle keys as in [vehicles.md](vehicles.md); "
    "tau_E*_max the disturbance bounds, N or N m).",
    "summary": "`[]` marks the entries of a list, `INPUT` an input's name (tau_u, tau_p, tau_q, tau_r), `COLUMN` a "
    "trajectory column's. The keys of a kind of mission (parking, waypoints, current, actuators) appear only in "
    "the summaries of missions of that kind.",
    "results": "One row per run of a suite: these columns, then every numeric or true/false key of summary.json "
    "that the suite's missions give (dotted, as in the table above, in the same unit), then the run's drawn "
    "parameters (the Monte Carlo draws: the true vehicle's keys, the initial state, the disturbance and current "
    "keys it disperses).",
    "comparison": "One row per controller and run (`nominal`, then 0 .. N-1): `controller`, `run`, `seed`, "
    "`status`, `reason`, then each metric below that applies to the mission (lower is better), then "
    "`wall_time_s` (s).",
}


def render_outputs() -> str:
    """The Markdown of the tables of docs/outputs.md."""
    from auvpf.batch.store import FRONT_COLUMNS
    from auvpf.compare.comparison import METRICS
    from auvpf.layout import THETA_EXPR, THETA_NAMES, TRAJECTORY_COLUMNS, TRAJECTORY_UNITS
    from auvpf.report.summary import SUMMARY_KEYS

    out = ["## trajectory.csv", "", _INTRO["trajectory"], ""]
    out += _table(("column", "unit", "meaning"), [(f"`{c}`", *TRAJECTORY_UNITS[c]) for c in TRAJECTORY_COLUMNS])
    out += ["## estimates.csv", "", _INTRO["estimates"], ""]
    theta = [(f"`{n}`", f"`{e}`") for n, e in zip(THETA_NAMES, THETA_EXPR, strict=True)]
    out += _table(("column", "estimates"), theta)
    out += ["## summary.json", "", _INTRO["summary"], ""]
    out += _table(("key", "unit", "meaning"), [(f"`{k}`", u, m) for k, u, m in SUMMARY_KEYS])
    out += ["## results.csv (auvpf batch)", "", _INTRO["results"], ""]
    out += _table(("column", "unit", "meaning"), [(f"`{c}`", *FRONT_MEANINGS[c]) for c in FRONT_COLUMNS])
    out += ["## comparison.csv (auvpf compare)", "", _INTRO["comparison"], ""]
    out += _table(("column", "unit", "meaning"), [(f"`{m.key}`", m.unit, m.label) for m in METRICS])
    return "\n".join(out)
