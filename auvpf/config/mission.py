"""The mission file: its kind, vehicle, controller and gains, path, start, speed law,
disturbances, current, actuators and integration."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    Field,
    field_validator,
    model_validator,
)

from auvpf.config.actuators import AW_TIME, INPUTS, RATE_ONLY_LAG, Actuators
from auvpf.config.base import AXES, Num, Vec3, _Check, _Strict, field
from auvpf.config.current import MAX_CURRENT_SAMPLES, CurrentSpec, series_length
from auvpf.config.disturbance import AxisDisturbance, Disturbance, Sinusoid
from auvpf.config.gains import CONTROLLER_KINDS, DEFAULT_CONTROLLER, ControllerName, GainsSpec, gains_model
from auvpf.config.path import (
    CORNER_RADIUS_PER_DELTA,
    S_MAX,
    SHARP_CLIMB_MAX,
    SHARP_TURN_MAX,
    Parking,
    Path_,
    Waypoints,
    _chain_message,
)
from auvpf.config.sensing import Sensing
from auvpf.config.simulation import SimulationSpec
from auvpf.config.speed import SpeedLaw
from auvpf.config.vehicle import Vehicle

__all__ = ["Initial", "Mission"]


# --------------------------------------------------------------------------- mission parts
class Initial(_Strict):
    """The state at t0: position, attitude and velocities, the path parameter, and the
    start conditions of section 13.5."""

    position: Vec3 = field(unit="m", description="eta_1(t0) = (x, y, z), earth frame NED.")
    attitude: Vec3 | Literal["auto"] = field(
        unit="rad",
        description="eta_2(t0) = (phi, theta, psi); theta positive nose up. 'auto' (with velocity: auto): "
        "the crab attitude at the path point nearest the start, phi = 0 and the heading and pitch at which the "
        "speed through the water along the body axis and the current give a velocity over the ground along "
        "the path (docs/controller.md section 8.5).",
    )
    velocity: Annotated[list[Num], Field(min_length=6, max_length=6)] | Literal["auto"] = field(
        [0.0] * 6,
        unit="m/s (u, v, w), rad/s (p, q, r)",
        description="(u, v, w, p, q, r)(t0), body frame, velocity over the ground. 'auto': cruising "
        "through the water, nu = (U, 0, 0) + R^T V_c(t0) with U = |u0*|, "
        "no rates; with attitude: auto, the crab start's velocity (docs/controller.md section 8.5).",
    )
    s: Num | Literal["auto"] = field(
        "auto",
        unit="rad (helix) or m (line, waypoint chain)",
        description="Path parameter s(t0), or 'auto': "
        "the s whose path point the vehicle heads towards best (section 13.5; docs/controller.md, "
        "'Starting: s(t0), the start rule and the turn').",
    )
    cone_half_angle: Num = field(
        1.0,
        unit="rad",
        gt=0,
        lt=math.acos(0.5),
        description="delta_0 of figure 13.2: path following starts only while "
        "|(phi, gamma1, gamma2)| <= delta_0 (13.93 requires < arccos(0.5)); otherwise the vehicle "
        "first turns with surge off (section 13.5).",
    )
    a_e_min: Num = field(
        1.0, unit="m", gt=0, description="a_e^0 of (13.95): the horizontal distance needed to start path following."
    )

    @field_validator("attitude")
    @classmethod
    def _pitch(cls, v: list[float] | str) -> list[float] | str:
        if v != "auto" and abs(v[1]) >= 0.5 * math.pi:
            raise _Check(
                f"theta = {v[1]!r} rad is at or beyond pi/2, where J2 (13.2) is singular (expected |theta| < 1.5708)"
            )
        return v

    @model_validator(mode="after")
    def _auto_pair(self) -> Initial:
        if self.attitude == "auto" and self.velocity != "auto":
            raise ValueError(
                "initial.attitude: 'auto' is the crab attitude for a start cruising through the water (expected "
                "initial.velocity: auto as well, or a given attitude)"
            )
        return self

    @property
    def derived(self) -> bool:
        """Whether the start is given in numbers (no 'auto' attitude or velocity left)."""
        return self.attitude != "auto" and self.velocity != "auto"


class Mission(_Strict):
    """A whole path-following run: plant, controller knowledge, path, start and timing."""

    name: str = Field(
        pattern=r"^[A-Za-z0-9_.-]+$",
        max_length=100,
        description="Run name (letters, digits, '_', '.', '-'; not only dots; at most 100 "
        "characters); default output folder runs/<name>/.",
    )
    kind: Literal["path_following", "parking", "waypoints"] = Field(
        description="Mission kind: path_following (a given path), parking (section 13.6.1) or "
        "waypoints (section 13.6.2)."
    )
    vehicle: Vehicle = Field(
        description="The true plant (13.1)-(13.9): a mapping, a file path (relative to "
        "the mission file) or a shipped vehicle's name (remus100)."
    )
    nominal_vehicle: Vehicle | None = Field(
        None, description="What the controller believes; default: the plant itself."
    )
    controller: ControllerName = Field(
        DEFAULT_CONTROLLER,
        description=f"The controller: one of {', '.join(CONTROLLER_KINDS)} (default {DEFAULT_CONTROLLER}, the "
        "chapter's adaptive backstepping controller); its gains follow the gains rule (docs/gains.md).",
    )
    gains: GainsSpec = Field(
        description="Controller constants of the mission's controller: a mapping, a file path (relative to the "
        "mission file) or a shipped gains file's name (remus100). Gains of another "
        "controller are kept for it, and the mission's controller then takes its gains by the gains rule "
        "(docs/gains.md): its gains_for entry, else its vehicle's, else the shipped ones."
    )
    gains_for: dict[ControllerName, GainsSpec] | None = Field(
        None,
        description="The gains of other controllers, keyed by name, each a mapping, a file path or a shipped name, "
        "e.g. "
        "{CONTROLLER: ../configs/gains/FILE.yaml}: used when the mission is run by that controller "
        "(auvpf run --controller, auvpf compare, a suite's override controller: NAME). Absent: its vehicle's "
        "gains_for entry, else the shipped gains of that controller (the gains rule, docs/gains.md).",
    )
    path: Path_ | None = Field(
        None, description="Reference path p_d(s) (13.13), regular (13.14); path_following missions only."
    )
    parking: Parking | None = Field(None, description="Parking pose; parking missions only.")
    waypoints: Waypoints | None = Field(None, description="Waypoints; waypoints missions only.")
    initial: Initial = Field(description="The state at t0 and the start conditions of section 13.5.")
    speed: SpeedLaw = Field(
        description="Speed of the virtual vessel: (13.44), or (13.96) with law: '13.96' (parking, waypoints)."
    )
    disturbance: Disturbance = Field(
        default_factory=lambda: Disturbance(preset="none"),
        description="Environmental disturbances tau_E(t) (13.8), body frame: a preset or per-axis terms; "
        "default: none.",
    )
    current: CurrentSpec | None = Field(
        None,
        description="Ocean current, earth frame NED: model constant (velocity) or gauss_markov (speed, azimuth, "
        "elevation processes); the plant sees the velocity relative to the water, the controller is not told "
        "(docs/controller.md section 8). Absent: still water.",
    )
    actuators: Actuators | None = Field(
        None, description="Actuator limits and dynamics between the commands and the plant; default: ideal actuators."
    )
    sensing: Sensing | None = Field(
        None,
        description="Sampled-data control on measured states: the control rate (Hz), the delay of the commands (s), "
        "the seed of the noise, and the navigation outputs with their noise, bias, update rate and dropouts, or "
        "a preset (survey_grade, low_cost); docs/controller.md section 11. Absent: the controller is continuous "
        "on the true state.",
    )
    simulation: SimulationSpec = Field(
        description="Integration: fixed-step RK4 (method rk4, the default), or adaptive steps of "
        "Dormand-Prince 5(4) (method: dopri5) or Bogacki-Shampine 3(2) (method: bs3)."
    )

    @field_validator("name")
    @classmethod
    def _not_dots(cls, v: str) -> str:
        if set(v) == {"."}:
            raise _Check(f"must not be only dots (got {v!r}) (expected a folder name)")
        return v

    @model_validator(mode="after")
    def _sections_of_kind(self) -> Mission:
        if self.gains.controller != self.controller:
            raise ValueError(
                f"gains: these gains are for controller {self.gains.controller}, but the mission's controller is "
                f"{self.controller} (expected a gains file with 'controller: {self.controller}'"
                + (
                    f", as {gains_model(self.controller).DEFAULT_FILE})"
                    if self.controller != DEFAULT_CONTROLLER
                    else ", or without a 'controller' key)"
                )
            )
        for name, g in (self.gains_for or {}).items():
            if name == self.controller:
                raise ValueError(
                    f"gains_for.{name}: {name} is the mission's controller, whose gains are 'gains' "
                    "(expected only other controllers)"
                )
            if g.controller != name:
                raise ValueError(
                    f"gains_for.{name}: these gains are for controller {g.controller} (expected gains of {name})"
                )
        need = {"path_following": "path", "parking": "parking", "waypoints": "waypoints"}[self.kind]
        for section in ("path", "parking", "waypoints"):
            present = getattr(self, section) is not None
            if section == need and not present:
                raise ValueError(f"a {self.kind} mission needs a '{section}' section")
            if section != need and present:
                raise ValueError(f"a {self.kind} mission takes no '{section}' section (expected '{need}')")
        law = self.speed.law
        if self.kind == "path_following" and law != "13.44":
            raise ValueError("speed.law: path following uses (13.44) (expected law: '13.44')")
        if self.kind != "path_following" and law != "13.96":
            raise ValueError(f"speed.law: a {self.kind} mission stops at its end point (expected law: '13.96')")
        if self.kind == "waypoints":
            from auvpf.paths.waypoints import chain_from_waypoints, waypoint_turns

            wp = self.waypoints
            start = self.initial.position
            try:  # with the lead-in leg from the start to waypoint 0
                segs, _ = chain_from_waypoints(wp.points, wp.radius, wp.corners, start=start)
            except ValueError as exc:
                raise ValueError(_chain_message(exc, " (with the lead-in leg from initial.position)")) from None
            r_min = CORNER_RADIUS_PER_DELTA * self.gains.delta_e
            for i, a, radius, climb in waypoint_turns(wp.points, wp.radius, wp.corners, start):
                lead = (
                    (
                        f" (the lead-in from initial.position, {radius:.3g} m at its end, is too short: "
                        "start farther from waypoint 0, or within 0.5 m of it)"
                    )
                    if radius < wp.radius
                    else ""
                )
                if a > SHARP_TURN_MAX and radius < r_min:
                    raise ValueError(
                        f"waypoints.radius: waypoint {i}: a turn of {math.degrees(a):.1f} degrees cannot be taken "
                        f"at radius {radius:g} m (expected a radius >= {r_min:.3g} m = "
                        f"{CORNER_RADIUS_PER_DELTA:g} delta_e, or turns of at most "
                        f"{math.degrees(SHARP_TURN_MAX):.0f} degrees; docs/controller.md section 6.3){lead}"
                    )
                if climb > SHARP_CLIMB_MAX and radius < r_min:
                    raise ValueError(
                        f"waypoints.radius: waypoint {i}: a change of climb of {math.degrees(climb):.1f} degrees "
                        f"cannot be taken at radius {radius:g} m (expected a radius >= {r_min:.3g} m = "
                        f"{CORNER_RADIUS_PER_DELTA:g} delta_e, or changes of climb of at most "
                        f"{math.degrees(SHARP_CLIMB_MAX):.0f} degrees; docs/controller.md section 6.3){lead}"
                    )
            if self.initial.s != "auto" and not 0.0 <= self.initial.s <= segs[-1].s1:
                raise ValueError(
                    f"initial.s: {self.initial.s:g} m is outside the waypoint chain (expected 0 <= s <= "
                    f"{segs[-1].s1:.6g} m, its length from the start, or 'auto')"
                )
        cur = self.current
        if cur is not None and cur.model == "gauss_markov":
            n = series_length(self.simulation.duration, cur.step)
            if n > MAX_CURRENT_SAMPLES:
                raise ValueError(
                    f"current.step: {cur.step:g} s over a duration of {self.simulation.duration:g} s needs {n} "
                    f"samples (expected at most {MAX_CURRENT_SAMPLES}: raise current.step)"
                )
        if self.initial.s != "auto" and self.kind == "parking" and self.initial.s > 0.0:
            raise ValueError(
                f"initial.s: {self.initial.s:g} m is past the parking point, where the virtual vessel would "
                "move away for ever (expected s <= 0 m, s = 0 being the parking point, or 'auto')"
            )
        if self.actuators is not None and self.simulation.method == "rk4":
            step = self.simulation.step
            if self.actuators.anti_windup == "freeze" and AW_TIME < step:
                raise ValueError(
                    f"actuators.anti_windup: its filter of {AW_TIME:g} s is shorter than the RK4 step of {step:g} s, "
                    "which would make the integration unstable (expected a smaller simulation.step, method: bs3, "
                    "or anti_windup: none)"
                )
            for name, a in zip(INPUTS, self.actuators.inputs(), strict=True):
                tc = a.time_constant if a.time_constant is not None else (RATE_ONLY_LAG if a.rate is not None else None)
                if tc is not None and tc < step:
                    what = "time_constant" if a.time_constant is not None else "rate"
                    lag = "" if a.time_constant is not None else f" (a rate limit acts as a lag of {RATE_ONLY_LAG:g} s)"
                    raise ValueError(
                        f"actuators.{name}.{what}: a lag of {tc:g} s{lag} is shorter than the RK4 step of {step:g} s, "
                        "which would make the integration unstable (expected a time_constant of at least the step, "
                        "a smaller simulation.step, or method: bs3)"
                    )
        if self.initial.s != "auto" and self.kind == "path_following" and abs(self.initial.s) > S_MAX:
            unit = "rad" if self.path.type == "helix" else "m"
            raise ValueError(
                f"initial.s: {self.initial.s:g} {unit} is far outside the path's meaningful range (expected "
                f"|s| <= {S_MAX:g} {unit}, or 'auto'; docs/controller.md section 6.4)"
            )
        return self

    @property
    def nominal(self) -> Vehicle:
        return self.nominal_vehicle if self.nominal_vehicle is not None else self.vehicle

    def disturbance_axes(self) -> dict[str, AxisDisturbance]:
        """The applied disturbance as explicit per-axis parts (presets expanded)."""
        d = self.disturbance
        if d.preset == "chapter":
            m = self.vehicle
            masses = (m.m11, m.m22, m.m33, m.m44, m.m55, m.m66)
            return {
                ax: AxisDisturbance(
                    bias=d.scale * mi,
                    sinusoids=[Sinusoid(amplitude=0.1 * d.scale * mi, frequency=0.2, phase=0.0)],
                )
                for ax, mi in zip(AXES, masses, strict=True)
            }
        return {ax: d.axes.get(ax, AxisDisturbance()) for ax in AXES}

    def disturbance_bound(self) -> list[float]:
        """tau_E^max per axis as the controller knows it (13.9): ``assumed_bound`` when given in
        numbers, else the true bound of the applied disturbance. ``assumed_bound: auto`` (the
        default in a current) adds the current's part, derived by
        :func:`auvpf.run.currents.derive`, which writes the numbers into the mission it returns."""
        if isinstance(self.disturbance.assumed_bound, list):
            return list(self.disturbance.assumed_bound)
        return self.applied_bound()

    def applied_bound(self) -> list[float]:
        """The true bound of the applied disturbance per axis (13.9), N and N m."""
        axes = self.disturbance_axes()
        return [axes[a].bound() for a in AXES]

    @property
    def bound_is_auto(self) -> bool:
        """``disturbance.assumed_bound`` is derived from the current: 'auto', or unset in a current."""
        ab = self.disturbance.assumed_bound
        return ab == "auto" or (ab is None and self.current is not None)

    @property
    def s_law(self) -> str:
        """The law of s' in effect: ``speed.s_law``, or unset 'cone' in a current and '13.43' in still water."""
        if self.speed.s_law is not None:
            return self.speed.s_law
        return "cone" if self.current is not None else "13.43"
