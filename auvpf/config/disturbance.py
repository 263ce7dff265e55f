"""The disturbances tau_E(t) (13.8): a preset or a bias plus sinusoids per body axis."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import (
    Field,
    model_validator,
)

from auvpf.config.base import NonNeg, Num, _Check, _Strict, field

__all__ = ["Sinusoid", "AxisDisturbance", "Disturbance"]

_FORCE = "N (u, v, w) or N m (p, q, r)"
"""The unit of a disturbance term: a force on the linear axes, a moment on the angular ones."""


class Sinusoid(_Strict):
    """One term amplitude sin(frequency t + phase) of a disturbance."""

    amplitude: Num = field(unit=_FORCE, description="Amplitude.")
    frequency: NonNeg = field(unit="rad/s", description="Angular frequency.")
    phase: Num = field(0.0, unit="rad", description="Phase.")


class AxisDisturbance(_Strict):
    """tau_E,axis(t) = bias + sum_k amplitude_k sin(frequency_k t + phase_k)."""

    bias: Num = field(0.0, unit=_FORCE, description="Constant part.")
    sinusoids: list[Sinusoid] = Field(default_factory=list, description="Sinusoidal parts.")

    def bound(self) -> float:
        """Upper bound of |tau_E,axis(t)| (13.9): |bias| + sum |amplitude|."""
        return abs(self.bias) + sum(abs(s.amplitude) for s in self.sinusoids)


class Disturbance(_Strict):
    """Environmental disturbances tau_1E, tau_2E (13.8), body frame.

    Either ``preset: chapter`` (section 13.7: tau_E,i = scale m_ii d(t),
    d(t) = 1 + 0.1 sin(0.2 t), with the plant's m_ii), ``preset: none``, or explicit
    ``axes``. ``assumed_bound`` is what the controller is told about tau_E^max (13.9);
    by default it is the true bound of the applied disturbance."""

    preset: Literal["chapter", "none"] | None = Field(None, description="Named disturbance; excludes 'axes'.")
    scale: NonNeg = field(
        0.2,
        unit="m/s^2 (u, v, w) or rad/s^2 (p, q, r)",
        description="Scale of the 'chapter' preset, tau_E,i = scale m_ii d(t) (section 13.7: 0.2): "
        "m/s^2 on u, v, w and rad/s^2 on p, q, r, so that scale m_ii is a force (N) or a moment (N m).",
    )
    axes: dict[Literal["u", "v", "w", "p", "q", "r"], AxisDisturbance] = Field(
        default_factory=dict, description="Per-axis disturbance; missing axes are zero."
    )
    assumed_bound: Annotated[list[NonNeg], Field(min_length=6, max_length=6)] | Literal["auto"] | None = field(
        None,
        unit="N (u, v, w), N m (p, q, r)",
        description="tau_E^max per axis (u, v, w, p, q, r) known to the controller; 'auto': the true "
        "bound of the applied disturbance plus the bound of the equivalent disturbance that the current's "
        "envelope adds to (13.1) (docs/controller.md section 8.4; auvpf check prints each term). Unset: 'auto' "
        "in a mission with a current, else the true bound of the applied disturbance.",
    )

    @model_validator(mode="after")
    def _one_form(self) -> Disturbance:
        if self.preset is not None and self.axes:
            raise _Check("give either 'preset' or 'axes', not both")
        return self
