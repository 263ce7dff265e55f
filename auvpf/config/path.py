"""The paths of the three mission kinds: a helix or a line (path following), the parking
pose (section 13.6.1) and the waypoints (section 13.6.2)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    Field,
    field_validator,
    model_validator,
)

from auvpf.config.base import NonNeg, Num, Vec3, _Check, _f, _Strict, field

__all__ = [
    "Helix",
    "Line",
    "Path_",
    "Parking",
    "DEFAULT_CORNER_RADIUS",
    "S_MAX",
    "SHARP_TURN_MAX",
    "CORNER_RADIUS_PER_DELTA",
    "SHARP_CLIMB_MAX",
    "Waypoints",
]


# --------------------------------------------------------------------------- paths
class Helix(_Strict):
    """p_d(s) = centre + (R cos(a), R sin(a), dz_per_rad s), a = start_angle + sign s,
    where sign = +1 for a clockwise turn seen from above (north towards east) and -1
    counterclockwise. s is in rad. Regular (13.14) for every s when R > 0:
    |dp_d/ds| = sqrt(R^2 + dz_per_rad^2) and its horizontal part is R."""

    type: Literal["helix"] = Field(description="helix: the path of section 13.7.")
    centre: Vec3 = field([0.0, 0.0, 0.0], unit="m", description="Helix axis point at s = 0, earth frame NED.")
    radius: Num = _f("Helix radius R; > 0, else the path is vertical (Assumption 13.1, 13.14).", "m")
    dz_per_rad: Num = field(unit="m/rad", description="Change of z (down) per radian of s: positive descends.")
    start_angle: Num = field(0.0, unit="rad", description="Angle of p_d(0) about the axis, from north towards east.")
    turn: Literal["clockwise", "counterclockwise"] = Field(
        "clockwise", description="Direction of travel for increasing s, seen from above (z down)."
    )


class Line(_Strict):
    """Straight line p_d(s) = start + s (end - start)/|end - start|; s is arc length, m,
    and the line extends beyond both ends. Regular (13.14) unless it is vertical."""

    type: Literal["line"] = Field(description="line: a straight line through start and end.")
    start: Vec3 = field(unit="m", description="Point at s = 0, earth frame NED.")
    end: Vec3 = field(unit="m", description="Point at s = |end - start|, earth frame NED.")

    @model_validator(mode="after")
    def _regular(self) -> Line:
        dx, dy, dz = (e - s for e, s in zip(self.end, self.start, strict=True))
        if not all(math.isfinite(d) for d in (dx, dy, dz)):
            raise _Check("end - start overflows (expected coordinates below 1e300 m)")
        if math.hypot(dx, dy, dz) == 0.0:
            raise _Check("start and end coincide (expected two distinct points)")
        if math.hypot(dx, dy) <= 1e-9 * max(1.0, abs(dz)):
            raise _Check(
                "the line is vertical, which breaks Assumption 13.1 (13.14) (expected a horizontal component > 0)"
            )
        return self


Path_ = Annotated[Helix | Line, Field(discriminator="type")]


class Parking(_Strict):
    """Parking pose of section 13.6.1 and how the approach is built (docs/controller.md,
    'Parking')."""

    position: Vec3 = field(unit="m", description="Parking point (x_p, y_p, z_p), earth frame NED.")
    attitude: Vec3 = field(
        unit="rad",
        description="Parking attitude (phi_p, theta_p, psi_p). phi_p must be 0: the controller drives roll to zero.",
    )
    approach_length: Num = field(
        0.0,
        unit="m",
        ge=0,
        description="Least length of straight approach before the parking point; 0: max(20 m, half the "
        "start distance).",
    )
    calm_radius: Num = field(
        10.0,
        unit="m",
        gt=0,
        description="The applied disturbance is scaled by 1 - exp(-(r/calm_radius)^4), r the distance to the "
        "parking point: negligible at the point, as section 13.6.1 assumes.",
    )

    @field_validator("attitude")
    @classmethod
    def _roll_and_pitch(cls, v: list[float]) -> list[float]:
        if v[0] != 0.0:
            raise ValueError(f"parking roll phi_p must be 0 (got {v[0]:g}): the controller drives roll to zero")
        if abs(v[1]) >= 0.5 * math.pi - 0.05:
            raise ValueError(
                f"parking pitch |theta_p| must be < pi/2 - 0.05 (got {v[1]:g}): a vertical approach line "
                "breaks Assumption 13.1"
            )
        return v


DEFAULT_CORNER_RADIUS = 4.0
"""m: the corner radius of a waypoints mission when none is given, in a mission file
(``waypoints.radius``) and on the command line (``auvpf waypoints --radius``)."""


S_MAX = 1e6
"""The largest |initial.s| of a helix (rad) or a line (m): beyond it p_d(s0) is more than
1e6 |p_d'| from the path's reference point, and s has lost 10 of its 16 digits."""


SHARP_TURN_MAX = math.radians(45.0)
"""rad: the largest turn a sharp corner (radius 0) may take. Measured on the stand-in
vehicle and gains (docs/controller.md section 6.3): sharp turns of 50 degrees pass, of 55
degrees and more the run fails at the corner."""


CORNER_RADIUS_PER_DELTA = 2.5
"""A corner that turns more than SHARP_TURN_MAX needs a radius of at least this many
times delta_e (0.5 m at delta_e = 0.2 m): the vehicle trails the virtual vessel by about
delta_e, and a curve much tighter than that jumps past it (measured: a 179 degree turn
fails at 0.2 m and passes at 0.5 m; section 6.3)."""


SHARP_CLIMB_MAX = math.radians(20.0)
"""rad: the largest change of flight-path angle at a sharp corner (radius 0). Measured on
the stand-in vehicle and gains (docs/controller.md section 6.3): a sharp corner from a
level leg into a climb or dive of 25 degrees passes (|theta| up to 1.15 rad), of 30
degrees and more the run diverges at the corner."""


def _chain_message(exc: ValueError, where: str = "") -> str:
    """``waypoints.FIELD: text``, FIELD the key that the error of the chain is about
    (:class:`auvpf.paths.waypoints.ChainError`), for :func:`_field_of_text` to file it there."""
    return f"waypoints.{getattr(exc, 'field', 'points')}: {exc}{where}"


class Waypoints(_Strict):
    """Point-to-point navigation of section 13.6.2 through ``points`` in order."""

    points: Annotated[list[Vec3], Field(min_length=2)] = field(
        unit="m", description="Waypoints (x, y, z), earth frame NED; at least two."
    )
    radius: NonNeg = field(
        DEFAULT_CORNER_RADIUS,
        unit="m",
        description="Radius of the arcs of the corner curve at every interior waypoint; 0: sharp corners.",
    )
    corners: Literal["through", "cut"] = Field(
        "through",
        description="Corner curves: 'through' passes through each waypoint (four arcs of the radius); "
        "'cut' is one arc tangent to both legs, which cuts inside the waypoint by R (1/cos(a/2) - 1).",
    )
    calm_radius: Num = field(
        10.0,
        unit="m",
        gt=0,
        description="The applied disturbance is scaled by 1 - exp(-(r/calm_radius)^4), r the distance to the "
        "last waypoint: the vehicle stops there, which it cannot do against a steady disturbance "
        "(Remark 13.4).",
    )
    end_within: Num | None = field(
        None,
        unit="m",
        gt=0,
        description="The run ends, status ok, when the vehicle first comes within this distance of the last "
        "waypoint while the virtual vessel is past the second to last one (a survey that is over); unset: "
        "the run lasts simulation.duration (the chapter's: the vehicle parks at the last waypoint). The steady "
        "window stays the last 40 % of simulation.duration: set duration a little above the arrival time.",
    )
    turn_angle: Num = field(
        1.2,
        unit="rad",
        gt=0,
        lt=0.5 * math.pi,
        description="After a corner, path following hands back to the section 13.5 turn when "
        "|(phi, gamma1, gamma2)| exceeds this angle (greater than initial.cone_half_angle).",
    )

    @model_validator(mode="after")
    def _legs(self) -> Waypoints:
        from auvpf.paths.waypoints import chain_from_waypoints

        try:
            chain_from_waypoints(self.points, self.radius, self.corners)
        except ValueError as exc:  # naming the waypoint
            raise ValueError(_chain_message(exc)) from None
        return self
