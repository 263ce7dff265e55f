"""The speed law of the virtual vessel: (13.44) on a path, (13.96) towards an end point."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    Discriminator,
    Field,
    Tag,
    field_validator,
)

from auvpf.config.base import DIMENSIONLESS, Num, _Check, _f, _Strict, _tag, field

__all__ = ["Speed", "ArrivalSpeed", "SpeedLaw", "S_LAWS", "CONE_ANGLES"]

S_LAWS = ("13.43", "cone")
"""The laws of s' (do_pan): (13.43) as printed, or the cone law (docs/controller.md section 4.17)."""

CONE_ANGLES = (0.5, 1.0)
"""rad: the default (lambda_in, lambda_out) of the cone law."""


class _SLaw(_Strict):
    s_law: Literal[S_LAWS] | None = Field(
        None,
        description="The law of the path parameter's rate s' (the chapter's controller): '13.43' as printed, or 'cone' "
        "(docs/controller.md section 4.17): as 13.43 while the error vector p_e lies within lambda_in of the path "
        "tangent, and without waiting (for d_e or for gamma) beyond lambda_out, so that the line of sight cannot "
        "swing through the path normal. Unset: 'cone' in a mission with a current, '13.43' without.",
    )
    cone_angles: Annotated[list[Num], Field(min_length=2, max_length=2)] | None = field(
        None,
        unit="rad",
        description=f"The cone law's [lambda_in, lambda_out], rad, 0 < lambda_in < lambda_out < pi/2, lambda the "
        f"angle between p_e and the path tangent p_d'; unset: {list(CONE_ANGLES)}.",
    )

    @field_validator("cone_angles")
    @classmethod
    def _cone(cls, v: list[float] | None) -> list[float] | None:
        if v is not None and not 0.0 < v[0] < v[1] < 0.5 * math.pi:
            raise _Check(
                f"[{v[0]:g}, {v[1]:g}] rad is not an opening cone (expected 0 < lambda_in < lambda_out < "
                f"pi/2 = {0.5 * math.pi:.4f} rad)"
            )
        return v

    @property
    def angles(self) -> tuple[float, float]:
        """(lambda_in, lambda_out), rad."""
        a = self.cone_angles if self.cone_angles is not None else CONE_ANGLES
        return float(a[0]), float(a[1])


class Speed(_SLaw):
    """u0(t, d_e) = u0_star (1 - chi1 exp(-chi2 (t - t0))) exp(-chi3 d_e)  (13.44)."""

    law: Literal["13.44"] = Field("13.44", description="Speed law of the virtual vessel: (13.44).")

    u0_star: Num = field(unit="m/s", description="Cruise speed of the virtual vessel u0* (non-zero).")
    chi1: Num = field(unit=DIMENSIONLESS, gt=0, lt=1, description="Start-up fraction chi1.")
    chi2: Num = _f("Start-up rate chi2.", "1/s")
    chi3: Num = _f("Wait-for-vehicle rate chi3.", "1/m")

    @field_validator("u0_star")
    @classmethod
    def _nonzero(cls, v: float) -> float:
        if v == 0.0:
            raise _Check("must be non-zero (got 0) (13.44 needs u0* != 0)")
        return v


class ArrivalSpeed(_SLaw):
    """u0 = u0_star (1 - exp(-chi1 d_ep)) exp(-chi2 d_e)  (13.96): the virtual vessel stops
    at the end point. d_ep is |p_d(s) - p_p| for parking and the path length left to the
    last waypoint for waypoints."""

    law: Literal["13.96"] = Field(description="Speed law of the virtual vessel: (13.96).")
    u0_star: Num = field(
        unit="m/s", gt=0, description="Cruise speed of the virtual vessel u0* (> 0: towards the end point)."
    )
    chi1: Num = field(unit="1/m", gt=0, description="Slow-down rate chi1 on d_ep.")
    chi2: Num = field(unit="1/m", gt=0, description="Wait-for-vehicle rate chi2 on d_e.")


SpeedLaw = Annotated[
    Annotated[Speed, Tag("13.44")] | Annotated[ArrivalSpeed, Tag("13.96")],
    Discriminator(_tag("law", "13.44")),
]
