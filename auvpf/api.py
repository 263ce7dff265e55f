"""The Python API (docs/api.md): what the commands do, as functions that return results
instead of printing them, for a notebook or a script. (``compare_controllers`` and
``run_batch`` are not named ``compare`` and ``batch``: those are the subpackages
:mod:`auvpf.compare` and :mod:`auvpf.batch`, which would shadow them.) Each is built on the functions the
commands use: :func:`auvpf.config.load_mission`, :func:`auvpf.config.with_overrides`,
:func:`auvpf.config.with_controller`, :func:`auvpf.run.simulate.run`,
:func:`auvpf.report.files.write_outputs`, :func:`auvpf.compare.comparison.compare` and
:func:`auvpf.batch.run_suite`. Bad input raises :class:`auvpf.config.ConfigError`, whose
``messages`` are the lines the commands print.

>>> import auvpf
>>> r = auvpf.run_mission("helix", duration=20.0)        # doctest: +SKIP
>>> r.summary["steady"]["d_e_max"], r["d_e"][-1]           # doctest: +SKIP
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Result", "load_mission", "run_mission", "compare_controllers", "run_batch"]


def load_mission(mission: str | Path | Mapping | Any, *, base: str | Path | None = None) -> Any:
    """A validated :class:`auvpf.config.Mission` from ``mission``: a mission file's path, a
    shipped mission's name (``"helix"``, as ``auvpf list`` shows them), a mapping with a
    mission file's keys (its file references relative to ``base``, default the current
    folder; ``vehicle: remus100`` names a shipped one), or a Mission, returned as it is.
    :class:`auvpf.config.ConfigError` lists every problem."""
    from auvpf import config

    if isinstance(mission, config.Mission):
        return mission
    if isinstance(mission, Mapping):
        folder = Path(base) if base is not None else Path.cwd()
        return config.mission_from_mapping(dict(mission), folder / "<mapping>")
    return config.load_mission(mission)


@dataclass
class Result:
    """One run: the mission as run (``mission``, and ``resolved``, the mapping of
    resolved.yaml that repeats it), the ``summary`` (summary.json, docs/outputs.md), the
    ``trajectory`` and ``estimates`` as numpy structured arrays whose fields are the
    columns of trajectory.csv and estimates.csv (``result.trajectory["d_e"]``, or
    ``result["d_e"]``), the ``status`` (``ok``, ``failed``, ``interrupted``) and its
    ``reason``, the folder the outputs were written to (``output``, None without one),
    and ``raw``, the :class:`auvpf.run.simulate.SimResult` the figures are drawn from."""

    mission: Any
    resolved: dict
    summary: dict
    trajectory: np.ndarray
    estimates: np.ndarray
    status: str
    reason: str
    output: Path | None
    raw: Any = field(repr=False)

    @property
    def columns(self) -> tuple[str, ...]:
        """The names of the trajectory's columns (docs/outputs.md gives each one's unit)."""
        return tuple(self.trajectory.dtype.names)

    def __getitem__(self, column: str) -> np.ndarray:
        """A column of the trajectory, or else of the estimates: ``result["x"]``."""
        if column in self.trajectory.dtype.names:
            return self.trajectory[column]
        if column in self.estimates.dtype.names:
            return self.estimates[column]
        raise KeyError(f"{column!r}: not a column of the trajectory or the estimates (see result.columns)")

    def plot(self, name: str | None = None) -> Any:
        """The figures of the run (matplotlib Figures, as auvpf run draws them): the one
        named ``name`` (``"path_3d"``, ``"horizontal_and_error"``, ``"depth_and_speed"``,
        ``"controls"``, ``"errors"``), or all of them as a dict by name."""
        from auvpf.report.figures.common import _quiet, figure_data
        from auvpf.report.figures.draw import FIGURES

        drawers = {file.removesuffix(".png"): draw for file, draw in FIGURES}
        if name is not None and name not in drawers:
            raise KeyError(f"{name!r}: not a figure (expected one of {', '.join(drawers)})")
        with _quiet():
            data = figure_data(self.raw)
            chosen = {name: drawers[name]} if name is not None else drawers
            figures = {n: draw(self.raw, data) for n, draw in chosen.items()}
        return figures[name] if name is not None else figures


def _structured(data: np.ndarray, names: Sequence[str]) -> np.ndarray:
    """The 2-D float array ``data`` as a structured array with a field per column."""
    from numpy.lib import recfunctions

    dtype = np.dtype([(n, np.float64) for n in names])
    return recfunctions.unstructured_to_structured(np.ascontiguousarray(data, dtype=np.float64), dtype)


def run_mission(mission: str | Path | Mapping | Any, *, duration: float | None = None, controller: str | None = None,
                current: Sequence[float] | None = None, vehicle: str | Path | None = None,
                output: str | Path | None = None, plots: bool = False,
                progress: Callable[[int, int], None] | None = None) -> Result:  # fmt: skip
    """Simulate ``mission`` (a path, a shipped name, a mapping or a Mission:
    :func:`load_mission`) as ``auvpf run`` does and return its :class:`Result`.

    ``duration`` (s), ``current`` (north, east, down, m/s: a constant current) and
    ``vehicle`` (a shipped vehicle's name or a vehicle file) replace the mission's keys
    (:func:`auvpf.config.with_overrides`, ``auvpf run --duration --current --vehicle``);
    ``controller`` runs it with that controller, its gains by the gains rule
    (docs/gains.md, ``--controller``). With ``output``, the files of ``auvpf run -o``
    are written there too (figures with ``plots``), replacing a run already there.
    ``progress(steps_done, total)`` is called as the run advances. A run that fails is a
    Result with status ``failed``, not an exception."""
    from auvpf import config
    from auvpf.report import files
    from auvpf.report.summary import summarise
    from auvpf.run import simulate

    m = load_mission(mission)
    options = {"duration": "duration", "current": "current", "vehicle": "vehicle"}
    m = config.with_overrides(m, duration=duration, current=current, vehicle=vehicle, options=options)
    if controller is not None:
        m, _ = config.with_controller(m, controller)
    sim = simulate.run(m, progress=progress)
    out = Path(output) if output is not None else None
    summary = files.write_outputs(sim, out, plots=plots) if out is not None else summarise(sim)
    return Result(
        mission=m,
        resolved=config.resolved_mission_dict(m),
        summary=summary,
        trajectory=_structured(sim.trajectory, sim.columns),
        estimates=_structured(sim.estimates, ("t", *sim.estimate_names)),
        status=sim.status,
        reason=sim.reason,
        output=out,
        raw=sim,
    )


def compare_controllers(mission: str | Path | Mapping | Any, output: str | Path, *,
                        controllers: Sequence[str] | None = None, duration: float | None = None, runs: int = 0,
                        seed: int = 0, dispersion: Mapping | Any = None, workers: int | None = None,
                        plots: bool = False, force: bool = True) -> Any:  # fmt: skip
    """Run ``mission`` with each of ``controllers`` (default: every controller) and, with
    ``runs``, a Monte Carlo of that many draws each (``seed``; ``dispersion`` a mapping of
    the keys of a suite scenario's dispersion, or an :class:`auvpf.batch.Dispersion`), as
    ``auvpf compare`` does (``duration``, s: in place of the mission's); write
    comparison.csv and comparison.json (figures with ``plots``) into ``output``, replacing
    a comparison already there unless ``force`` is False. Returns the
    :class:`auvpf.compare.comparison.Comparison`: ``.table`` (one entry a metric: key,
    label, unit, each controller's value), ``.rows`` (one a run), ``.lines()`` (the table
    auvpf compare prints)."""
    from auvpf import config
    from auvpf.batch import Dispersion
    from auvpf.compare import comparison

    m = config.with_overrides(load_mission(mission), duration=duration, options={"duration": "duration"})
    names = tuple(controllers) if controllers is not None else comparison.default_controllers()
    if isinstance(dispersion, Mapping):
        dispersion = Dispersion.model_validate(dict(dispersion))
    return comparison.compare(m, names, Path(output), runs=runs, seed=seed, dispersion=dispersion, workers=workers,
                              force=force, plots=plots)  # fmt: skip


def run_batch(suite: str | Path, output: str | Path, *, workers: int | None = None, resume: bool = False,
          force: bool = True, plots: bool = False, scheduler: str | None = None) -> Any:  # fmt: skip
    """Run every scenario of ``suite`` (a suite file or a shipped suite's name, ``"ci"``)
    and check its expectations, as ``auvpf batch`` does, writing results.csv, batch.json,
    junit.xml and each run's folder into ``output`` (an earlier batch there is replaced
    unless ``force`` is False; ``resume`` completes it instead). Runs go to ``workers``
    local processes, or to the Dask ``scheduler`` (tcp://host:port). Returns the
    :class:`auvpf.batch.BatchOutcome`: ``.passed``, ``.lines()`` (what auvpf batch
    prints); results.csv has one row a run (docs/outputs.md)."""
    from auvpf.batch import run_suite

    return run_suite(suite, Path(output), workers=workers, resume=resume, force=force and not resume, plots=plots,
                     scheduler=scheduler)  # fmt: skip
