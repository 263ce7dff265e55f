"""The ocean current, earth frame NED: constant, or first-order Gauss-Markov processes on
its speed, azimuth and elevation, with an optional depth profile."""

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

from auvpf.config.base import DIMENSIONLESS, NonNeg, Num, Pos, Vec3, _Check, _Strict, field

__all__ = [
    "MAX_CURRENT_SAMPLES",
    "CurrentProcess",
    "DepthProfile",
    "ConstantCurrent",
    "GaussMarkovCurrent",
    "CurrentSpec",
    "Envelope",
]

# --------------------------------------------------------------------------- current
_OF_PROCESS = "m/s (speed) or rad (azimuth, elevation)"
"""The unit of a value of a Gauss-Markov process: that of the quantity it draws."""

MAX_CURRENT_SAMPLES = 5_000_000
"""The most samples of a Gauss-Markov current series (duration / current.step): 3 float64
columns each, 120 MB at most."""


class CurrentProcess(_Strict):
    """A first-order Gauss-Markov process dX = -(X - mean)/T dt + sigma dW, kept within
    [min, max] (auvpf.environment.currents): stationary standard deviation sigma sqrt(T/2),
    autocorrelation exp(-|tau|/T)."""

    mean: Num = field(unit=_OF_PROCESS, description="The value the process relaxes toward.")
    time_constant: Pos = field(unit="s", description="T: the correlation time.")
    noise: NonNeg = field(
        unit="m/s per sqrt(s) (speed) or rad per sqrt(s) (azimuth, elevation)",
        description="sigma, the intensity of the white noise (stationary standard deviation sigma sqrt(T/2)).",
    )
    limits: Annotated[list[Num], Field(min_length=2, max_length=2)] = field(
        unit=_OF_PROCESS, description="[min, max]: every sample is clipped to them; min <= mean <= max."
    )

    @field_validator("limits")
    @classmethod
    def _around_mean(cls, v: list[float], info: ValidationInfo) -> list[float]:
        mean = info.data.get("mean")
        if mean is None:  # its own error is reported
            return v
        lo, hi = v
        if lo > mean:
            raise _Check(f"the lower limit {lo:g} is above the mean {mean:g} (expected min <= mean <= max)")
        if hi < mean:
            raise _Check(f"the upper limit {hi:g} is below the mean {mean:g} (expected min <= mean <= max)")
        return v


DepthProfile = Annotated[list[Annotated[list[Num], Field(min_length=2, max_length=2)]], Field(min_length=2)]


class Envelope(_Strict):
    """The currents a mission is designed for (docs/controller.md section 8.4): every current of
    horizontal speed at most ``speed`` flowing toward a direction of the sector ``directions``,
    with a vertical part of at most ``vertical``. The derived disturbance bound
    (disturbance.assumed_bound: auto), the steerage turn and the start checks use it in place
    of the mission's own current: one design for a Monte Carlo or a grid of currents."""

    speed: NonNeg = field(unit="m/s", description="Largest horizontal speed of the current.")
    vertical: NonNeg = field(0.0, unit="m/s", description="Largest magnitude of the current's vertical part.")
    directions: Annotated[list[Num], Field(min_length=2, max_length=2)] | None = field(
        None,
        unit="rad",
        description="[from, to], rad: the sector of the directions the current flows toward (from north toward "
        "east), swept clockwise from 'from' to 'to'; unset: every direction. It tightens the bounds only on "
        "paths of a limited range of headings (a line), never on a helix or a survey.",
    )


class _CurrentCommon(_Strict):
    envelope: Envelope | None = Field(
        None,
        description="The envelope of currents the mission is designed for (speed, vertical, directions; m/s, "
        "m/s, rad); unset: the mission's own current (its largest speed, vertical part and depth factor).",
    )
    depth_profile: DepthProfile | None = field(
        None,
        unit=f"[m, {DIMENSIONLESS}]",
        description="[[depth (z down), speed factor], ...], depths strictly increasing, factors >= 0: the "
        "current is scaled by the factor interpolated linearly at the vehicle's depth, held at the end values "
        "outside the table; absent: factor 1 everywhere.",
    )

    @field_validator("depth_profile")
    @classmethod
    def _profile(cls, v: list | None) -> list | None:
        if v is None:
            return v
        for i, (z, f) in enumerate(v):
            if f < 0:
                raise _Check(f"row {i}: the speed factor {f:g} is negative (expected a factor >= 0)")
            if i and z <= v[i - 1][0]:
                raise _Check(
                    f"row {i}: depth {z:g} m does not follow {v[i - 1][0]:g} m (expected strictly increasing depths)"
                )
        return v


class ConstantCurrent(_CurrentCommon):
    """A constant, irrotational earth-frame current (Fossen's Handbook, 2nd ed., the current
    section), optionally scaled by a depth profile."""

    model: Literal["constant"] = Field(description="constant: the same velocity at every time.")
    velocity: Vec3 = field(unit="m/s", description="[north, east, down], earth frame NED.")


class GaussMarkovCurrent(_CurrentCommon):
    """A current whose speed, azimuth and elevation are first-order Gauss-Markov processes
    relaxing toward their means, drawn before the run on a grid of step ``step`` from
    ``seed`` and interpolated linearly in time (auvpf.environment.currents, docs/controller.md section 8)."""

    model: Literal["gauss_markov"] = Field(description="gauss_markov: a random current, the same for the same seed.")
    speed: CurrentProcess = Field(description="Speed of the current, m/s (limits >= 0).")
    azimuth: CurrentProcess = Field(
        description="Horizontal direction the current flows toward, rad, from north toward east (0: northward, "
        "pi/2: eastward)."
    )
    elevation: CurrentProcess | None = Field(
        None,
        description="Vertical direction, rad, positive upward (toward the surface), within [-pi/2, pi/2]; "
        "absent: 0, a horizontal current.",
    )
    seed: int = field(
        0, unit=DIMENSIONLESS, ge=0, strict=True,
        description="Seed of numpy's random Generator: the same seed, the same current.",
    )  # fmt: skip
    step: Pos = field(
        0.1, unit="s", description="Sample step of the processes; the current is linear in time between the samples."
    )

    @field_validator("speed")
    @classmethod
    def _speed(cls, v: CurrentProcess) -> CurrentProcess:
        if v.limits[0] < 0:
            raise ValueError(
                f"current.speed.limits: the lower limit {v.limits[0]:g} m/s is negative "
                "(expected a speed limit >= 0 m/s)"
            )
        return v

    @field_validator("elevation")
    @classmethod
    def _elevation(cls, v: CurrentProcess | None) -> CurrentProcess | None:
        if v is not None and (v.limits[0] < -0.5 * math.pi or v.limits[1] > 0.5 * math.pi):
            raise ValueError(
                f"current.elevation.limits: [{v.limits[0]:g}, {v.limits[1]:g}] rad reach beyond the vertical "
                "(expected limits within [-pi/2, pi/2] = [-1.5708, 1.5708] rad)"
            )
        return v


CurrentSpec = Annotated[
    Annotated[ConstantCurrent, Tag("constant")] | Annotated[GaussMarkovCurrent, Tag("gauss_markov")],
    Discriminator(lambda v: v.get("model") if isinstance(v, dict) else getattr(v, "model", None)),
]


def series_length(duration: float, step: float) -> int:
    """Samples of a series of step ``step`` that covers [0, duration] and one step more."""
    return int(math.ceil(duration / step)) + 2
