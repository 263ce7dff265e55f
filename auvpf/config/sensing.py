"""Sampled-data control on measured states (the ``sensing`` mission key): the control rate,
the delay of the commands, the seed of the noise, and the four navigation outputs the
controller reads (position, attitude, velocity, angular rate), each with its white
noise, bias, update rate and dropouts; or a shipped preset of them (``configs/sensing/``).
Without the key the controller is continuous on the true state, as before."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field, ValidationInfo, field_validator, model_validator

from auvpf import shipped
from auvpf.config.base import NonNeg, Num, Pos, _Check, _fmt_num, _Strict

__all__ = [
    "SENSOR_GROUPS",
    "GROUP_UNITS",
    "MAX_DELAY_PERIODS",
    "PRESET_FOLDER",
    "preset_names",
    "read_preset",
    "SensorGroup",
    "Sensing",
]

SENSOR_GROUPS = ("position", "attitude", "velocity", "angular_rate")
"""The navigation outputs, in the order of the plant state (13.1): eta1 = (x, y, z) NED
(z from the depth sensor), eta2 = (phi, theta, psi), v1 = (u, v, w) body frame (a DVL,
over ground), v2 = (p, q, r) body frame (gyros)."""

GROUP_UNITS = {"position": "m", "attitude": "rad", "velocity": "m/s", "angular_rate": "rad/s"}
"""The unit of each group's sigma and bias."""

MAX_DELAY_PERIODS = 10
"""The longest delay, in control periods: a command acts at most this many periods after
the measurement it was computed from (a longer one is a configuration mistake; the queue
of commands in flight holds MAX_DELAY_PERIODS + 2)."""

PRESET_FOLDER = "configs/sensing"
"""The shipped presets, one file a preset (``survey_grade.yaml``, ``low_cost.yaml``), each
value with its source beside it."""


def preset_names() -> tuple[str, ...]:
    """The presets of this installation: the stems of the files of PRESET_FOLDER."""
    folder = shipped.data_root() / PRESET_FOLDER
    return tuple(sorted(p.stem for p in folder.glob("*.yaml"))) if folder.is_dir() else ()


def read_preset(name: str) -> dict:
    """The groups of the preset ``name`` as a mapping (the file's content)."""
    from auvpf.config.yamlfile import _read_yaml

    path = shipped.data_file(f"{PRESET_FOLDER}/{name}.yaml")
    if path is None:
        raise _Check(f"unknown preset {name!r} (expected one of {', '.join(preset_names()) or 'none installed'})")
    data = _read_yaml(path, "sensing preset")
    return {k: dict(v) if isinstance(v, dict) else v for k, v in dict(data).items()}


PerAxis = Num | Annotated[list[Num], Field(min_length=3, max_length=3)]
"""A scalar (every axis) or one value per axis."""


def _three(v: Any) -> list[float]:
    return [float(a) for a in v] if isinstance(v, list) else [float(v)] * 3


class SensorGroup(_Strict):
    """One navigation output: measured = true + bias + white noise at each update, held
    between updates (auvpf.sensing)."""

    sigma: PerAxis = Field(
        0.0,
        json_schema_extra={"unit": "m (position), rad (attitude), m/s (velocity) or rad/s (angular_rate)"},
        description="Standard deviation of the white noise of each update, a scalar or one value per axis; in the "
        "group's unit (position m, attitude rad, velocity m/s, angular_rate rad/s); >= 0; default 0.",
    )
    rate: Pos | None = Field(
        None,
        json_schema_extra={"unit": "Hz"},
        description="Update rate, Hz; at most the control rate (the controller reads at most one update a tick); "
        "default: the control rate. Between updates the last value is held.",
    )
    dropout: Num = Field(
        0.0,
        json_schema_extra={"unit": "dimensionless"},
        ge=0,
        lt=1,
        description="Probability that an update is lost (the last value is then held), dimensionless, in [0, 1).",
    )
    bias: PerAxis = Field(
        0.0,
        json_schema_extra={"unit": "m (position), rad (attitude), m/s (velocity) or rad/s (angular_rate)"},
        description="Standard deviation of the bias, a scalar or one value per axis, in the group's unit; >= 0; "
        "default 0. A Gauss-Markov process of time constant bias_tau, or a constant drawn once per run.",
    )
    bias_tau: Pos | Annotated[list[Pos | None], Field(min_length=3, max_length=3)] | None = Field(
        None,
        json_schema_extra={"unit": "s"},
        description="Time constant of the Gauss-Markov bias, s (> 0), a scalar or one value per axis (null: that "
        "axis's bias is a constant drawn once per run); absent: every axis's bias is constant.",
    )

    @field_validator("sigma", "bias")
    @classmethod
    def _not_negative(cls, v: Any) -> Any:
        for a in _three(v):
            if a < 0:
                raise _Check(f"must be >= 0 (got {_fmt_num(a)})")
        return v

    def sigmas(self) -> list[float]:
        return _three(self.sigma)

    def biases(self) -> list[float]:
        return _three(self.bias)

    def taus(self) -> list[float]:
        """The bias time constants per axis, s (0: a constant bias)."""
        if self.bias_tau is None:
            return [0.0] * 3
        if isinstance(self.bias_tau, list):
            return [0.0 if a is None else float(a) for a in self.bias_tau]
        return [float(self.bias_tau)] * 3


class SensingPreset(_Strict):
    """A preset file (``configs/sensing/NAME.yaml``): sensor groups only, named in a mission by
    ``sensing.preset: NAME``; the control rate, delay and seed stay the mission's."""

    position: SensorGroup | None = Field(None, description="The position output (m); absent: exact.")
    attitude: SensorGroup | None = Field(None, description="The attitude output (rad); absent: exact.")
    velocity: SensorGroup | None = Field(None, description="The velocity output (m/s); absent: exact.")
    angular_rate: SensorGroup | None = Field(None, description="The angular rate output (rad/s); absent: exact.")


_GROUP_FIELD = {
    g: Field(None, description=f"The {g.replace('_', ' ')} output ({GROUP_UNITS[g]}); absent: exact.")
    for g in SENSOR_GROUPS
}


class Sensing(_Strict):
    """Sampled-data control (docs/controller.md section 11): the controller runs at
    t_k = k / control_rate on the measured state, its commands held between ticks
    (zero-order hold) and applied ``delay`` after the measurement; the plant, the
    actuators and the current stay continuous on the true state."""

    preset: str | None = Field(
        None,
        description="A shipped set of sensor figures (configs/sensing/NAME.yaml: survey_grade, low_cost); the "
        "groups given beside it replace the preset's fields one by one.",
    )
    control_rate: Pos = Field(
        20.0,
        json_schema_extra={"unit": "Hz"},
        description="Rate of the controller, Hz: it runs at t = k / control_rate.",
    )
    delay: NonNeg = Field(
        0.0,
        json_schema_extra={"unit": "s"},
        description=f"s: a command acts this long after the measurement it was computed from; at most "
        f"{MAX_DELAY_PERIODS} control periods.",
    )
    seed: int = Field(
        0,
        json_schema_extra={"unit": "dimensionless"},
        ge=0,
        lt=2**63,
        strict=True,
        description="Seed of the noise: a seed repeats bit for bit.",
    )
    position: SensorGroup | None = _GROUP_FIELD["position"]
    attitude: SensorGroup | None = _GROUP_FIELD["attitude"]
    velocity: SensorGroup | None = _GROUP_FIELD["velocity"]
    angular_rate: SensorGroup | None = _GROUP_FIELD["angular_rate"]

    @model_validator(mode="before")
    @classmethod
    def _expand_preset(cls, data: Any) -> Any:
        if not isinstance(data, dict) or data.get("preset") is None:
            return data
        name = data["preset"]
        if not isinstance(name, str) or name not in preset_names():
            raise ValueError(
                f"sensing.preset: unknown preset {name!r} (expected one of "
                f"{', '.join(preset_names()) or 'none installed'})"
            )
        merged = dict(data)
        rate = data.get("control_rate", cls.model_fields["control_rate"].default)
        for group, fields in read_preset(name).items():
            mine = data.get(group)
            if isinstance(fields, dict) and (mine is None or isinstance(mine, dict)):
                fields = dict(fields)
                if isinstance(rate, (int, float)) and isinstance(fields.get("rate"), (int, float)):
                    fields["rate"] = min(fields["rate"], rate)  # a preset's sensor at most at the control rate
                merged[group] = {**fields, **(mine or {})}
        return merged

    @field_validator("delay")
    @classmethod
    def _delay(cls, v: float, info: ValidationInfo) -> float:
        rate = info.data.get("control_rate")
        if rate is not None and v > MAX_DELAY_PERIODS / rate * (1 + 1e-12):
            raise _Check(
                f"must be between 0 and {MAX_DELAY_PERIODS} control periods ({_fmt_num(MAX_DELAY_PERIODS / rate)} s "
                f"at {_fmt_num(rate)} Hz), got {_fmt_num(v)} s"
            )
        return v

    @model_validator(mode="after")
    def _rates(self) -> Sensing:
        for g in SENSOR_GROUPS:
            grp = getattr(self, g)
            if grp is not None and grp.rate is not None and grp.rate > self.control_rate * (1 + 1e-12):
                raise ValueError(
                    f"sensing.{g}.rate: {_fmt_num(grp.rate)} Hz is above the control rate "
                    f"{_fmt_num(self.control_rate)} Hz: the controller reads one update a tick (expected at most "
                    f"{_fmt_num(self.control_rate)} Hz)"
                )
        return self

    @property
    def period(self) -> float:
        """The control period T = 1 / control_rate, s."""
        return 1.0 / self.control_rate

    def groups(self) -> list[tuple[str, SensorGroup | None]]:
        return [(g, getattr(self, g)) for g in SENSOR_GROUPS]

    def noisy(self) -> bool:
        """Whether any group has noise, a bias or dropouts (else the measurement is the truth, sampled)."""
        return any(
            grp is not None and (max(grp.sigmas()) > 0 or max(grp.biases()) > 0 or grp.dropout > 0)
            for _, grp in self.groups()
        )
