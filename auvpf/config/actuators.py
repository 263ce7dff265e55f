"""The actuators between the commands and the plant: magnitude limits (optionally scaled
with speed), rate limits, first-order lags and the anti-windup."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import (
    Field,
    model_validator,
)

from auvpf.config.base import Num, Pos, _Check, _fmt_num, _Strict, field

__all__ = ["INPUTS", "ActuatorInput", "Actuators"]

# --------------------------------------------------------------------------- actuators
INPUTS = ("tau_u", "tau_p", "tau_q", "tau_r")
"""The four inputs of the underactuated vehicle: surge force (N), roll, pitch and yaw
moments (N m), in the order of tau = [tau_u; tau_2] (13.7)."""

_INPUT = "N (tau_u) or N m (moments)"
"""The unit of an input's limits: a force for the surge input, a moment for the others."""


class ActuatorInput(_Strict):
    """Limits and dynamics of one input (auvpf.actuators). Every key is optional: without
    ``rate`` and ``time_constant`` the input is algebraic, tau = clip(command, min, max)."""

    max: Num | None = field(None, unit=_INPUT, description="Largest input; default: none. "
                                                          "0 with min 0: an actuator that is off.")  # fmt: skip
    min: Num | None = field(None, unit=_INPUT, description="Smallest input; default -max (none without max).")
    rate: Pos | None = field(
        None,
        unit="N/s (tau_u) or N m/s (moments)",
        description="Largest |d tau/dt|; > 0; default: none. Without time_constant: a lag of 0.01 s bounded by this "
        "rate.",
    )
    time_constant: Pos | None = field(
        None, unit="s", description="Time constant of a first-order lag; > 0; default: none."
    )

    @model_validator(mode="after")
    def _range(self) -> ActuatorInput:
        lo, hi = self.lower, self.upper
        if lo > hi:
            low = f"min {_fmt_num(lo)}" if self.min is not None else f"min (default -max) {_fmt_num(lo)}"
            raise _Check(f"{low} is above max {_fmt_num(hi)} (expected min <= max)")
        return self

    @property
    def upper(self) -> float:
        """max, or +inf without one."""
        return math.inf if self.max is None else float(self.max)

    @property
    def lower(self) -> float:
        """min, or -max by default (-inf without max)."""
        if self.min is not None:
            return float(self.min)
        return -math.inf if self.max is None else -float(self.max)

    @property
    def dynamic(self) -> bool:
        """Whether the input has a state (a rate limit or a lag)."""
        return self.rate is not None or self.time_constant is not None


class Actuators(_Strict):
    """The actuators between the controller's commands and the plant (docs/controller.md,
    "Actuators"): per input, magnitude limits, a rate limit and a first-order lag."""

    tau_u: ActuatorInput = Field(default_factory=ActuatorInput, description="Surge force tau_u, N.")
    tau_p: ActuatorInput = Field(default_factory=ActuatorInput, description="Roll moment tau_p, N m.")
    tau_q: ActuatorInput = Field(default_factory=ActuatorInput, description="Pitch moment tau_q, N m.")
    tau_r: ActuatorInput = Field(default_factory=ActuatorInput, description="Yaw moment tau_r, N m.")
    scale_with_speed: Pos | None = field(
        None,
        unit="m/s",
        description="U_REF, for fins: the limits of tau_p, tau_q, tau_r are given at surge speed U_REF and "
        "scale with (u/U_REF)^2 (none at u = 0; the same astern); default: not scaled.",
    )
    anti_windup: Literal["freeze", "none"] = Field(
        "freeze",
        description="Adaptation under saturation: 'freeze' (default) stops the update of the estimates of a loop "
        "whose input is at a limit; 'none' adapts as the chapter does.",
    )

    def inputs(self) -> tuple[ActuatorInput, ActuatorInput, ActuatorInput, ActuatorInput]:
        return self.tau_u, self.tau_p, self.tau_q, self.tau_r

    @property
    def dynamic(self) -> bool:
        """Whether the actuators have states (4, at the end of x): any input with a rate or a lag."""
        return any(a.dynamic for a in self.inputs())


AW_TIME = 0.05
"""s: the time constant of the filter sigma' = (s - sigma) / AW_TIME of the anti-windup."""


RATE_ONLY_LAG = 0.01
"""s: the time constant of an input with a rate limit and no ``time_constant`` (a fast lag
bounded by the rate, in place of a discontinuous pure rate limiter)."""
