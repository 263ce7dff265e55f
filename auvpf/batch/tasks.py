"""One run of a batch: the :class:`Task` handed to an executor, :func:`run_task` that
simulates it in a worker, and the outcome record it returns."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from pydantic import ValidationError

from auvpf.batch.draws import draw_mission
from auvpf.batch.suite import Dispersion, LoadedSuite
from auvpf.config import Mission

__all__ = ["BatchError", "series_step", "Task", "run_task", "make_tasks", "OnDone"]


class BatchError(Exception):
    """The batch could not go on for a reason other than its input (for example its outputs
    cannot be written); the CLI maps it to exit code 1."""


def series_step(mission: Mission) -> float:
    """Interval of the d_e(t) series kept per run, s: 1 s, shorter for runs under 100 s
    (duration / 100), never below the output step."""
    sim = mission.simulation
    return max(sim.output_step, min(1.0, sim.duration / 100.0))


@dataclass(frozen=True)
class Task:
    """One run and where its row goes: its fully explicit mission, or (``lazy``) the
    scenario's mission, shared by its runs, and the ``dispersion`` that :meth:`explicit`
    draws the run's from when it is needed, so that the memory of a batch does not grow
    with its number of runs."""

    scenario: str
    run: int
    seed: int
    mission: Mission
    series_step: float
    dispersion: Dispersion | None = None
    lazy: bool = False

    @property
    def key(self) -> tuple[str, int]:
        return (self.scenario, self.run)

    def explicit(self) -> Mission:
        """The run's fully explicit mission (:func:`auvpf.batch.draw_mission`); a
        pydantic ValidationError when the draw is not a valid mission."""
        return draw_mission(self.mission, self.dispersion, self.seed, self.run) if self.lazy else self.mission


def run_task(task: Task) -> dict:
    """Simulate one run (in a worker). Returns ``{"summary", "t", "d_e", "wall_time_s",
    "error", "reason"}``; an exception is returned as ``error="raised"`` with its text, so
    that it is recorded and not retried."""
    start = time.perf_counter()
    try:
        mission = task.explicit()
    except ValidationError as exc:
        return _error_outcome("raised", f"invalid drawn mission: {exc}", time.perf_counter() - start)
    try:
        from auvpf.report import summary as report
        from auvpf.run import simulate

        result = simulate.run(mission)
        summary = report.summarise(result)
        cols = list(result.columns)
        stride = max(1, int(round(task.series_step / mission.simulation.output_step)))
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
    """Every run of the suite, in order, drawn lazily (:meth:`Task.explicit`: a few
    hundred bytes a run, the scenario's mission shared); and the outcomes of runs to
    record without running (none: a draw that is not a valid mission is recorded as an
    error by :func:`run_task`, which draws it)."""
    tasks = []
    for sc in suite.scenarios:
        step = series_step(sc.mission)
        tasks += [Task(sc.name, i, sc.spec.seed, sc.mission, step, sc.spec.dispersion, lazy=True)
                  for i in range(sc.spec.runs)]  # fmt: skip
    return tasks, {}


OnDone = Callable[[Task, dict], None]
"""Called in the batch process as each run finishes: ``on_done(task, outcome)``."""
