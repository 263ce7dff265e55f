"""The speed law of the virtual vessel: (13.44) on a path, (13.96) towards an end point."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import (
    Discriminator,
    Field,
    Tag,
    field_validator,
)

from auvpf.config.base import DIMENSIONLESS, Num, _Check, _f, _Strict, _tag, field

__all__ = ["Speed", "ArrivalSpeed", "SpeedLaw"]


class Speed(_Strict):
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


class ArrivalSpeed(_Strict):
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
