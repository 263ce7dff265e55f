"""The integration: fixed-step RK4 or adaptive steps of dopri5 or bs3, with the limits
that keep a run within time and memory (:data:`MAX_STEPS`, :data:`MEMORY_BUDGET`)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    Discriminator,
    Field,
    Tag,
    ValidationInfo,
    field_validator,
)

from auvpf.config.base import DIMENSIONLESS, Num, _Check, _f, _fmt_num, _Strict, _tag, field
from auvpf.layout import ESTIMATE_GROUPS, TRAJECTORY_COLUMNS

__all__ = [
    "MAX_STEPS",
    "MEMORY_BUDGET",
    "ROW_PEAK_BYTES",
    "BASE_BYTES",
    "OUTPUT_COLUMNS",
    "Simulation",
    "AdaptiveSimulation",
    "SimulationSpec",
]

MAX_STEPS = 2e8
"""Largest number of RK4 steps, duration/step, that a mission may ask for."""


MEMORY_BUDGET = 4 * 2**30
"""Bytes, 4 GiB: the largest peak memory of a run that a mission may ask for, counted as
:data:`BASE_BYTES` + rows x :data:`ROW_PEAK_BYTES`: a mission the budget accepts runs,
writes its files and draws its figures on a machine with that much memory free."""


ROW_PEAK_BYTES = 1700
"""Bytes of peak memory per saved row of a run (``auvpf run`` with the figures): the
saved arrays (:data:`OUTPUT_COLUMNS` float64, 1128 bytes) and what drawing the figures
takes on top. Measured by benchmarks/bench_memory.py: 1595 bytes a row (fitted over
50 000 - 1 000 000 rows of the helix, before the three current columns added 24 bytes),
rounded up."""


BASE_BYTES = 256 * 2**20
"""Bytes, 256 MiB: the peak memory of a run apart from its rows (the interpreter, numpy,
numba, matplotlib). Measured by benchmarks/bench_memory.py: 230 MB, rounded up."""


OUTPUT_COLUMNS = len(TRAJECTORY_COLUMNS) + 1 + sum(ESTIMATE_GROUPS)
"""float64 columns of one saved sample, used for :data:`MEMORY_BUDGET`: the columns of
:data:`auvpf.layout.TRAJECTORY_COLUMNS`, then t and every estimate
(:data:`auvpf.layout.ESTIMATE_GROUPS`) of estimates.csv."""


def _quotient(v: float, info: ValidationInfo, key: str) -> float | None:
    """``v`` divided by the field ``key`` validated before it; None when that field is
    invalid (its own error is reported, and the checks against it are skipped)."""
    other = info.data.get(key)
    return None if other is None else v / other


def _fits_memory(rows: int) -> None:
    """Refuse a run of ``rows`` saved rows whose peak memory, BASE_BYTES + rows x
    ROW_PEAK_BYTES, would exceed MEMORY_BUDGET."""
    size = BASE_BYTES + rows * ROW_PEAK_BYTES
    if size > MEMORY_BUDGET:
        raise _Check(
            f"the saved samples need {rows} rows: at {ROW_PEAK_BYTES} bytes a row (their {OUTPUT_COLUMNS} "
            f"float64 columns and drawing the figures) + {BASE_BYTES / 2**20:g} MiB, the run needs about "
            f"{size:.3g} bytes ({size / 2**30:.3g} GiB) of memory "
            f"(expected at most {MEMORY_BUDGET / 2**30:g} GiB: raise output_step or shorten duration)"
        )


class Simulation(_Strict):
    """Fixed-step integration (method rk4). The fields are checked in this order, each
    against the ones before it: output_step against step, duration against both."""

    method: Literal["rk4"] = Field(
        "rk4", description="Integrator: rk4, classical Runge-Kutta at the fixed step (the default)."
    )
    step: Num = _f("Fixed RK4 step.", "s")
    output_step: Num = _f("Interval between saved samples; a whole multiple of step.", "s")
    duration: Num = _f(
        "Simulated time; at most 2e8 steps, and the run's memory (counted from the saved rows) at most 4 GiB.", "s"
    )

    @field_validator("output_step")
    @classmethod
    def _multiple(cls, v: float, info: ValidationInfo) -> float:
        ratio = _quotient(v, info, "step")
        if ratio is not None and (
            not math.isfinite(ratio) or round(ratio) < 1 or abs(ratio - round(ratio)) > 1e-9 * ratio
        ):
            raise _Check(f"must be a whole multiple of step = {_fmt_num(info.data['step'])} s (got {_fmt_num(v)} s)")
        return v

    @field_validator("duration")
    @classmethod
    def _fits(cls, v: float, info: ValidationInfo) -> float:
        n = _quotient(v, info, "step")
        if n is None:
            return v
        step = info.data["step"]
        if not math.isfinite(n) or n > MAX_STEPS:
            raise _Check(
                f"duration/step = {n:.3g} RK4 steps is too many "
                f"(expected at most {MAX_STEPS:.0e}: raise step or shorten duration)"
            )
        if round(n) < 1:
            raise _Check(f"must be at least one step (got {_fmt_num(v)} s with step = {_fmt_num(step)} s)")
        out = info.data.get("output_step")
        if out is None:
            return v
        _fits_memory(round(n) // round(out / step) + 2)
        return v

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.step))

    @property
    def every(self) -> int:
        return int(round(self.output_step / self.step))

    @property
    def progress_total(self) -> int:
        """Units of the progress callback of :func:`auvpf.run.simulate.simulate_problem`: steps."""
        return self.n_steps


class AdaptiveSimulation(_Strict):
    """Adaptive integration (method dopri5 or bs3): an embedded Runge-Kutta pair with
    error control, steps landing on every output time (docs/controller.md, "Integration
    and step size").
    Each step's error estimate e_i must satisfy sqrt(mean((e_i / (atol + rtol max(|x_i|,
    |x_i,new|)))^2)) <= 1 over every closed-loop state."""

    method: Literal["dopri5", "bs3"] = Field(
        description="Integrator with adaptive steps: dopri5, Dormand-Prince 5(4) (6 evaluations a step), "
        "or bs3, Bogacki-Shampine 3(2) (3 evaluations a step)."
    )
    output_step: Num = _f("Interval between saved samples; every one is a step end.", "s")
    duration: Num = _f("Simulated time; the run's memory (counted from the saved rows) at most 4 GiB.", "s")
    rtol: Num = field(1e-6, unit=DIMENSIONLESS, gt=0, lt=1, description="Relative error tolerance per step.")
    atol: Num = field(1e-6, unit="each state's own", gt=0, description="Absolute error tolerance per step.")
    first_step: Num = field(1e-4, unit="s", gt=0, description="First trial step; the controller adapts it.")
    min_step: Num = field(
        1e-8, unit="s", gt=0, description="Smallest step: the run fails if the error control asks for less."
    )
    max_steps: int = field(
        100_000_000,
        unit=DIMENSIONLESS,
        gt=0,
        strict=True,
        description="Most accepted steps; the run fails if it needs more (a runaway step size).",
    )

    @field_validator("duration")
    @classmethod
    def _fits(cls, v: float, info: ValidationInfo) -> float:
        ratio = _quotient(v, info, "output_step")
        if ratio is None:
            return v
        if not math.isfinite(ratio):
            raise _Check(
                f"duration/output_step = {ratio:.3g} samples is too many (expected the saved samples to fit "
                f"in {MEMORY_BUDGET / 2**30:g} GiB: raise output_step or shorten duration)"
            )
        _fits_memory(math.ceil(ratio) + 2)
        return v

    @property
    def n_outputs(self) -> int:
        """Output intervals: samples at t = j output_step, j = 0 .. n_outputs (the last
        one at the duration)."""
        n = self.duration / self.output_step
        return max(1, int(math.ceil(n - 1e-9 * n)))

    @property
    def progress_total(self) -> int:
        """Units of the progress callback of :func:`auvpf.run.simulate.simulate_problem`:
        output intervals."""
        return self.n_outputs


SimulationSpec = Annotated[
    Annotated[Simulation, Tag("rk4")]
    | Annotated[AdaptiveSimulation, Tag("dopri5")]
    | Annotated[AdaptiveSimulation, Tag("bs3")],
    Discriminator(_tag("method", "rk4")),
]
