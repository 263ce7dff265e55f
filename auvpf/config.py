"""Mission, vehicle and gain files: pydantic schemas and YAML loading.

This is the outside world of auvpf. Every field carries its unit and frame in its
description, so that they appear in the JSON Schema (`auvpf schema mission`).
Conventions: SI units, radians, earth frame north-east-down (z down), theta positive
nose up, body frame x forward, y starboard, z down.

Loading rules
-------------
* Unknown keys are rejected everywhere (``extra="forbid"``).
* ``vehicle``, ``nominal_vehicle`` and ``gains`` are either an inline mapping or a
  path to a YAML file, relative to the mission file.
* Every problem is reported at once, as ``FILE: field.path: message (line N)``,
  collected in a :class:`ConfigError`.

The conversion from these models to the packed arrays of the numerical core happens
in one place only: :func:`auvpf.simulate.build_problem`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

__all__ = [
    "ConfigError",
    "Vehicle",
    "Gains",
    "Helix",
    "Line",
    "Initial",
    "Speed",
    "Sinusoid",
    "AxisDisturbance",
    "Disturbance",
    "Simulation",
    "Mission",
    "AXES",
    "load_mission",
    "load_vehicle",
    "load_gains",
    "mission_schema",
    "resolved_mission_dict",
]

AXES = ("u", "v", "w", "p", "q", "r")
"""The six body axes, in the order of tau_E = [tau_1E; tau_2E] (13.8)."""


class ConfigError(Exception):
    """One or more problems in input files; ``messages`` holds one line per problem."""

    def __init__(self, messages: list[str]):
        super().__init__("\n".join(messages))
        self.messages = list(messages)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


Pos = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNeg = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Real = Annotated[float, Field(allow_inf_nan=False)]
Vec3 = Annotated[list[Real], Field(min_length=3, max_length=3)]
PosVec3 = Annotated[list[Pos], Field(min_length=3, max_length=3)]


# --------------------------------------------------------------------------- vehicle
def _f(desc: str, positive: bool = True):
    return Field(gt=0, allow_inf_nan=False, description=desc) if positive else Field(
        ge=0, allow_inf_nan=False, description=desc
    )


class Vehicle(_Strict):
    """Plant parameters of (13.1)-(13.6): diagonal inertia (rigid body plus added mass),
    linear and nonlinear damping, restoring moments. Keys as in the chapter."""

    name: str = Field("vehicle", description="Free-text name of the vehicle.")
    m11: float = _f("Surge mass incl. added mass, kg (13.3).")
    m22: float = _f("Sway mass incl. added mass, kg (13.3).")
    m33: float = _f("Heave mass incl. added mass, kg (13.3).")
    m44: float = _f("Roll inertia incl. added inertia, kg m^2 (13.3).")
    m55: float = _f("Pitch inertia incl. added inertia, kg m^2 (13.3).")
    m66: float = _f("Yaw inertia incl. added inertia, kg m^2 (13.3).")
    d11: float = _f("Linear surge damping, N s/m (13.5).")
    d22: float = _f("Linear sway damping, N s/m (13.5); the proof needs it > 0.")
    d33: float = _f("Linear heave damping, N s/m (13.5); the proof needs it > 0.")
    d44: float = _f("Linear roll damping, N m s/rad (13.5).")
    d55: float = _f("Linear pitch damping, N m s/rad (13.5).")
    d66: float = _f("Linear yaw damping, N m s/rad (13.5).")
    d_u2: float = _f("Quadratic surge damping, N s^2/m^2 (13.5).", False)
    d_u3: float = _f("Cubic surge damping, N s^3/m^3 (13.5).", False)
    d_v2: float = _f("Quadratic sway damping, N s^2/m^2 (13.5).", False)
    d_v3: float = _f("Cubic sway damping, N s^3/m^3 (13.5); the proof (13.87) needs it > 0.")
    d_w2: float = _f("Quadratic heave damping, N s^2/m^2 (13.5).", False)
    d_w3: float = _f("Cubic heave damping, N s^3/m^3 (13.5); the proof (13.87) needs it > 0.")
    d_p2: float = _f("Quadratic roll damping, N m s^2/rad^2 (13.5).", False)
    d_p3: float = _f("Cubic roll damping, N m s^3/rad^3 (13.5).", False)
    d_q2: float = _f("Quadratic pitch damping, N m s^2/rad^2 (13.5).", False)
    d_q3: float = _f("Cubic pitch damping, N m s^3/rad^3 (13.5).", False)
    d_r2: float = _f("Quadratic yaw damping, N m s^2/rad^2 (13.5).", False)
    d_r3: float = _f("Cubic yaw damping, N m s^3/rad^3 (13.5).", False)
    restoring_roll: float = _f("rho g Nabla GM_T, N m (13.6).", False)
    restoring_pitch: float = _f("rho g Nabla GM_L, N m (13.6).", False)


# --------------------------------------------------------------------------- gains
class Gains(_Strict):
    """Design constants of the controller (13.42)-(13.61) and of its adaptation."""

    k1: float = _f("Surge-loop gain k1 in u_d (13.42), 1/s.")
    delta_e: float = _f("Look-ahead offset delta_e in u_d (13.42), m: d_e settles near it.")
    c1: float = _f("Surge feedback gain c1 in tau_u (13.48), N s/m.")
    K2: PosVec3 = Field(description="diag(k21, k22, k23) of v2d (13.55), 1/s, for (phi, gamma1, gamma2).")
    K3: PosVec3 = Field(description="diag(k31, k32, k33) of tau_2 (13.59), N m s/rad.")
    gamma_theta1: float = _f("Adaptation gain of every theta1 estimate (13.49), Gamma_1 = diag(gamma).")
    gamma_theta2: float = _f("Adaptation gain of every theta2 estimate (13.49), Gamma_2 = diag(gamma).")
    gamma_theta3: float = _f("Adaptation gain of every theta3 estimate (13.60), Gamma_3 = diag(gamma).")
    gamma_theta4: float = _f("Adaptation gain of every theta4 estimate (13.60), Gamma_4 = diag(gamma).")
    epsilon_2: PosVec3 = Field(
        description="tanh widths epsilon_21..23 of the robust terms in tau_u (13.48), N (not printed in the chapter)."
    )
    epsilon_4: PosVec3 = Field(
        description="tanh widths epsilon_41..43 of the robust terms in tau_2 (13.61), N m (not printed in the chapter)."
    )
    mu: float = _f(
        "Projection width (13.52) as a fraction of each estimate's bound: mu_i = mu * omega_M,i "
        "(dimensionless; the chapter's mu is not printed)."
    )
    bound_spread: float = Field(
        0.15,
        gt=0,
        lt=1,
        description="Relative spread of the true parameters about nominal: projection bound "
        "omega_M = (1 + spread)|nominal|, minimum values (1 - spread) nominal (section 13.7: 0.15).",
    )
    initial_fraction: float = Field(
        0.7,
        ge=0,
        le=1.15,
        description="Initial estimate = fraction * nominal value, for every theta (section 13.7: 0.7).",
    )


# --------------------------------------------------------------------------- paths
class Helix(_Strict):
    """p_d(s) = centre + (R cos(a), R sin(a), dz_per_rad s), a = start_angle + sign s,
    where sign = +1 for a clockwise turn seen from above (north towards east) and -1
    counterclockwise. s is in rad."""

    type: Literal["helix"]
    centre: Vec3 = Field([0.0, 0.0, 0.0], description="Helix axis point at s = 0, earth frame NED, m.")
    radius: float = _f("Helix radius R, m.")
    dz_per_rad: Real = Field(
        description="Change of z (down) per radian of s, m/rad: positive descends. Must be finite."
    )
    start_angle: Real = Field(0.0, description="Angle of p_d(0) about the axis, from north towards east, rad.")
    turn: Literal["clockwise", "counterclockwise"] = Field(
        "clockwise", description="Direction of travel for increasing s, seen from above (z down)."
    )


class Line(_Strict):
    """Straight line p_d(s) = start + s (end - start)/|end - start|; s is arc length, m,
    and the line extends beyond both ends."""

    type: Literal["line"]
    start: Vec3 = Field(description="Point at s = 0, earth frame NED, m.")
    end: Vec3 = Field(description="Point at s = |end - start|, earth frame NED, m.")

    @model_validator(mode="after")
    def _regular(self) -> "Line":
        dx, dy, dz = (e - s for e, s in zip(self.end, self.start))
        if math.hypot(dx, dy, dz) == 0.0:
            raise ValueError("start and end coincide (a line needs two distinct points)")
        if math.hypot(dx, dy) <= 1e-9 * max(1.0, abs(dz)):
            raise ValueError(
                "the line is vertical, which breaks Assumption 13.1 (13.14) "
                "(expected a horizontal component > 0)"
            )
        return self


Path_ = Annotated[Union[Helix, Line], Field(discriminator="type")]


# --------------------------------------------------------------------------- mission parts
class Initial(_Strict):
    position: Vec3 = Field(description="eta_1(t0) = (x, y, z), earth frame NED, m.")
    attitude: Vec3 = Field(description="eta_2(t0) = (phi, theta, psi), rad; theta positive nose up.")
    velocity: Annotated[list[Real], Field(min_length=6, max_length=6)] = Field(
        [0.0] * 6, description="(u, v, w, p, q, r)(t0), body frame, m/s and rad/s."
    )
    s: Real = Field(0.0, description="Path parameter s(t0) (rad for a helix, m for a line).")

    @field_validator("attitude")
    @classmethod
    def _pitch(cls, v: list[float]) -> list[float]:
        if abs(v[1]) >= 0.5 * math.pi:
            raise ValueError("|theta| must be < pi/2, where J2 (13.2) is singular (expected |theta| < 1.5708)")
        return v


class Speed(_Strict):
    """u0(t, d_e) = u0_star (1 - chi1 exp(-chi2 (t - t0))) exp(-chi3 d_e)  (13.44)."""

    u0_star: float = Field(description="Cruise speed of the virtual vessel u0*, m/s (non-zero).")
    chi1: float = Field(gt=0, lt=1, description="Start-up fraction chi1, 0 < chi1 < 1 (dimensionless).")
    chi2: float = _f("Start-up rate chi2, 1/s.")
    chi3: float = _f("Wait-for-vehicle rate chi3, 1/m.")

    @field_validator("u0_star")
    @classmethod
    def _nonzero(cls, v: float) -> float:
        if v == 0.0 or not math.isfinite(v):
            raise ValueError("must be a finite non-zero speed (13.44 requires u0* != 0)")
        return v


class Sinusoid(_Strict):
    amplitude: Real = Field(description="Amplitude, N (u, v, w) or N m (p, q, r).")
    frequency: NonNeg = Field(description="Angular frequency, rad/s.")
    phase: Real = Field(0.0, description="Phase, rad.")


class AxisDisturbance(_Strict):
    """tau_E,axis(t) = bias + sum_k amplitude_k sin(frequency_k t + phase_k)."""

    bias: Real = Field(0.0, description="Constant part, N or N m.")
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

    preset: Literal["chapter", "none"] | None = Field(
        None, description="Named disturbance; excludes 'axes'."
    )
    scale: float = Field(0.2, ge=0, description="Scale of the 'chapter' preset (section 13.7: 0.2), 1/s^2 * m.")
    axes: dict[Literal["u", "v", "w", "p", "q", "r"], AxisDisturbance] = Field(
        default_factory=dict, description="Per-axis disturbance; missing axes are zero."
    )
    assumed_bound: Annotated[list[NonNeg], Field(min_length=6, max_length=6)] | None = Field(
        None,
        description="tau_E^max per axis (u, v, w, p, q, r) known to the controller, N and N m; "
        "default: the true bound of the applied disturbance.",
    )

    @model_validator(mode="after")
    def _one_form(self) -> "Disturbance":
        if self.preset is not None and self.axes:
            raise ValueError("give either 'preset' or 'axes', not both")
        return self


class Simulation(_Strict):
    duration: float = _f("Simulated time, s.")
    step: float = _f("Fixed RK4 step, s.")
    output_step: float = _f("Interval between saved samples, s; a whole multiple of step.")

    @model_validator(mode="after")
    def _consistent(self) -> "Simulation":
        ratio = self.output_step / self.step
        if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
            raise ValueError(
                f"output_step ({self.output_step:g} s) must be a whole multiple of step ({self.step:g} s)"
            )
        n = self.duration / self.step
        if n > 2e8:
            raise ValueError(f"duration/step = {n:.3g} steps is too many (expected at most 2e8)")
        return self

    @property
    def n_steps(self) -> int:
        return int(round(self.duration / self.step))

    @property
    def every(self) -> int:
        return int(round(self.output_step / self.step))


class Mission(_Strict):
    """A whole path-following run: plant, controller knowledge, path, start and timing."""

    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$", description="Run name; default output folder runs/<name>/.")
    kind: Literal["path_following"] = Field(description="Mission kind.")
    vehicle: Vehicle = Field(description="The true plant (13.1)-(13.9); a mapping or a file path.")
    nominal_vehicle: Vehicle | None = Field(
        None, description="What the controller believes; default: the plant itself."
    )
    gains: Gains = Field(description="Controller constants; a mapping or a file path.")
    path: Path_ = Field(description="Reference path p_d(s) (13.13), regular (13.14).")
    initial: Initial
    speed: Speed
    disturbance: Disturbance = Field(default_factory=lambda: Disturbance(preset="none"))
    simulation: Simulation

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
                for ax, mi in zip(AXES, masses)
            }
        return {ax: d.axes.get(ax, AxisDisturbance()) for ax in AXES}

    def disturbance_bound(self) -> list[float]:
        """tau_E^max per axis as the controller knows it (13.9)."""
        if self.disturbance.assumed_bound is not None:
            return list(self.disturbance.assumed_bound)
        axes = self.disturbance_axes()
        return [axes[a].bound() for a in AXES]


# --------------------------------------------------------------------------- loading
class _LineLoader(yaml.SafeLoader):
    """SafeLoader that remembers the line of every mapping key and sequence item."""


def _construct_mapping(loader: _LineLoader, node: yaml.MappingNode) -> dict:
    mapping = {}
    lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        mapping[key] = loader.construct_object(value_node, deep=True)
        lines[key] = key_node.start_mark.line + 1
    return _LinedDict(mapping, lines)


class _LinedDict(dict):
    def __init__(self, data: dict, lines: dict):
        super().__init__(data)
        self.lines = lines


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _read_yaml(path: Path, what: str) -> Any:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError([f"{path}: file not found (expected an existing {what} file)"]) from None
    except IsADirectoryError:
        raise ConfigError([f"{path}: is a directory (expected a {what} file)"]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError([f"{path}: cannot read: {exc}"]) from None
    try:
        data = yaml.load(text, Loader=_LineLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError([f"{path}: YAML syntax error: {problem}{where}"]) from None
    if not isinstance(data, dict):
        raise ConfigError([f"{path}: top level must be a mapping of keys (got {type(data).__name__})"])
    return data


def _line_of(data: Any, loc: tuple) -> int | None:
    line = None
    node = data
    for part in loc:
        if isinstance(node, _LinedDict) and part in node:
            line = node.lines.get(part, line)
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            break
    return line


def _describe(err: dict) -> str:
    typ = err["type"]
    msg = err["msg"]
    got = err.get("input")
    if typ == "extra_forbidden":
        return "unknown key (not part of the schema)"
    if typ == "missing":
        return "missing required field"
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    if typ in ("union_tag_invalid", "union_tag_not_found"):
        return msg
    if not isinstance(got, (dict, list)):
        msg = f"{msg} (got {got!r})"
    return msg


def _format_errors(exc: ValidationError, file: Path, data: Any, prefix: tuple = ()) -> list[str]:
    out = []
    for err in exc.errors():
        loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p in ("helix", "line")))
        field = ".".join(str(p) for p in prefix + loc) or "(top level)"
        line = _line_of(data, loc)
        where = f" (line {line})" if line else ""
        out.append(f"{file}: {field}: {_describe(err)}{where}")
    return out


def _load_part(value: Any, base: Path, model: type[BaseModel], what: str, field: str, errors: list[str]):
    """Validate an inline mapping or a referenced file as ``model``."""
    if isinstance(value, str):
        path = (base / value) if not Path(value).is_absolute() else Path(value)
        try:
            data = _read_yaml(path, what)
        except ConfigError as exc:
            errors.extend(exc.messages)
            return None
        try:
            return model.model_validate(dict(data))
        except ValidationError as exc:
            errors.extend(_format_errors(exc, path, data))
            return None
    return value  # inline: validated with the mission


def load_vehicle(path: str | Path) -> Vehicle:
    path = Path(path)
    data = _read_yaml(path, "vehicle")
    try:
        return Vehicle.model_validate(dict(data))
    except ValidationError as exc:
        raise ConfigError(_format_errors(exc, path, data)) from None


def load_gains(path: str | Path) -> Gains:
    path = Path(path)
    data = _read_yaml(path, "gains")
    try:
        return Gains.model_validate(dict(data))
    except ValidationError as exc:
        raise ConfigError(_format_errors(exc, path, data)) from None


def mission_from_mapping(data: dict, file: Path) -> Mission:
    """Validate a mission mapping whose file references are relative to ``file``."""
    errors: list[str] = []
    base = file.parent
    resolved = dict(data)
    for key, model, what in (
        ("vehicle", Vehicle, "vehicle"),
        ("nominal_vehicle", Vehicle, "vehicle"),
        ("gains", Gains, "gains"),
    ):
        if key in resolved and resolved[key] is not None:
            got = _load_part(resolved[key], base, model, what, key, errors)
            if got is None:
                resolved.pop(key)
                # keep the key present so that "missing" is not reported twice
                resolved[key] = _Placeholder
            else:
                resolved[key] = got
    try:
        mission = Mission.model_validate(resolved)
    except ValidationError as exc:
        msgs = [
            m
            for m, err in zip(_format_errors(exc, file, data), exc.errors())
            if not (err["loc"] and err["loc"][0] in ("vehicle", "nominal_vehicle", "gains") and err["input"] is _Placeholder)
        ]
        errors.extend(msgs)
        raise ConfigError(errors) from None
    if errors:
        raise ConfigError(errors)
    return mission


_Placeholder = object()


def load_mission(path: str | Path) -> Mission:
    """Read and validate a mission file; raise :class:`ConfigError` listing every problem."""
    path = Path(path)
    data = _read_yaml(path, "mission")
    return mission_from_mapping(data, path)


def resolved_mission_dict(mission: Mission) -> dict:
    """The mission with every default filled in, files inlined and presets expanded,
    so that running it again reproduces the run bit for bit."""
    d = mission.model_dump(mode="json")
    d["nominal_vehicle"] = mission.nominal.model_dump(mode="json")
    axes = mission.disturbance_axes()
    d["disturbance"] = {
        "preset": None,
        "scale": mission.disturbance.scale,
        "axes": {a: axes[a].model_dump(mode="json") for a in AXES},
        "assumed_bound": mission.disturbance_bound(),
    }
    return d


def mission_schema() -> dict:
    """JSON Schema of a mission file (inline vehicle and gains form)."""
    return Mission.model_json_schema()
