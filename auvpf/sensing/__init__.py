"""The sensing part: what the controller reads when it runs sampled (the ``sensing``
mission key; docs/controller.md section 11).

The navigation outputs are the kinds of :data:`SENSOR_GROUPS` (position, attitude,
velocity, angular rate: rows of the packed specification, :mod:`.model`); each axis's
bias is a kind of :data:`BIAS_MODELS` (none, constant, Gauss-Markov), on which the
compiled measurement (:mod:`.measure`) branches. The noise is counter-based
(:mod:`.noise`): sample j of a stream is a function of (seed, stream, j) alone. The
presets are shipped files (``configs/sensing/``), read and merged where the mission is
validated (:mod:`auvpf.config.sensing`). Between ticks the closed loop holds the
command (:mod:`.hold`); the loop over ticks is :mod:`auvpf.sensing.driver`.
"""

from __future__ import annotations

from dataclasses import dataclass

from auvpf.registry import Kind, Registry

__all__ = ["SensorGroupKind", "SENSOR_GROUPS", "BIAS_MODELS", "BIAS_NONE", "BIAS_CONSTANT", "BIAS_GAUSS_MARKOV"]


@dataclass(frozen=True)
class SensorGroupKind(Kind):
    """A navigation output: the plant states it measures (x[first : first + 3]), their
    names, the unit and frame of its values."""

    first: int
    states: tuple[str, str, str]
    unit: str
    frame: str


SENSOR_GROUPS: Registry[SensorGroupKind] = Registry(
    "sensor group",
    (
        SensorGroupKind("position", "INS/DVL navigation with acoustic fixes; z from the depth sensor", 0,
                        ("x", "y", "z"), "m", "earth, NED"),
        SensorGroupKind("attitude", "AHRS", 3, ("phi", "theta", "psi"), "rad", "Euler angles (13.2)"),
        SensorGroupKind("velocity", "DVL, over ground", 6, ("u", "v", "w"), "m/s", "body"),
        SensorGroupKind("angular_rate", "gyros", 9, ("p", "q", "r"), "rad/s", "body"),
    ),
)  # fmt: skip
"""The navigation outputs, in the order of the plant state (13.1) and of the rows of
:data:`auvpf.sensing.model.SensorModel.spec`."""


BIAS_MODELS: Registry[Kind] = Registry(
    "bias model",
    (
        Kind("none", "no bias (bias 0)"),
        Kind("constant", "drawn once per run, b ~ N(0, bias^2) (bias_tau absent or null)"),
        Kind("gauss_markov", "b_j = phi b_{j-1} + bias sqrt(1 - phi^2) w_j, phi = exp(-dt_j / bias_tau)"),
    ),
)
"""The bias of one axis: its kind follows from ``bias`` and ``bias_tau``."""

BIAS_NONE = BIAS_MODELS.code("none")
BIAS_CONSTANT = BIAS_MODELS.code("constant")
BIAS_GAUSS_MARKOV = BIAS_MODELS.code("gauss_markov")
