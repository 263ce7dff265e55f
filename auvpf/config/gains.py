"""The gains files of the controllers, told apart by their key ``controller``: one model
per controller kind, each naming its kind (``KIND``) and the shipped gains of the
stand-in vehicle (``DEFAULT_FILE``, relative to the data root of :mod:`auvpf.shipped`).
:data:`GAINS_MODELS` lists them; the mission's ``gains`` take any of them. The rest of
what auvpf knows of a controller is its entry in :data:`auvpf.controllers.CONTROLLERS`."""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import (
    Discriminator,
    Field,
    Tag,
    model_validator,
)

from auvpf.config.base import DIMENSIONLESS, Num, Pos, PosVec3, _f, _Strict, _tag, field

__all__ = [
    "Gains",
    "AutopilotBand",
    "SurgeBand",
    "ReferenceFilter",
    "AlosPidGains",
    "GAINS_MODELS",
    "CONTROLLER_KINDS",
    "DEFAULT_CONTROLLER",
    "ControllerName",
    "GainsSpec",
    "gains_model",
]


_MIXED = "mixed: one gain for estimates of different units"
"""The unit of an adaptation gain Gamma_i = diag(gamma): its estimates are of different units."""


# --------------------------------------------------------------------------- gains
class Gains(_Strict):
    """Design constants of the controller (13.42)-(13.61) and of its adaptation."""

    KIND: ClassVar[str] = "do_pan"
    DEFAULT_FILE: ClassVar[str] = "configs/gains/stand-in.yaml"

    controller: Literal["do_pan"] = Field(
        "do_pan", exclude=True,
        description="The controller these gains are for: do_pan (the chapter's, the default; "
        "alos_pid gains say 'controller: alos_pid').",
    )  # fmt: skip
    k1: Num = _f("Surge-loop gain k1 in u_d (13.42).", "1/s")
    delta_e: Num = _f("Look-ahead offset delta_e in u_d (13.42): d_e settles near it.", "m")
    c1: Num = _f("Surge feedback gain c1 in tau_u (13.48).", "N s/m")
    K2: PosVec3 = field(unit="1/s", description="diag(k21, k22, k23) of v2d (13.55), for (phi, gamma1, gamma2).")
    K3: PosVec3 = field(unit="N m s/rad", description="diag(k31, k32, k33) of tau_2 (13.59).")
    gamma_theta1: Num = _f("Adaptation gain of every theta1 estimate (13.49), Gamma_1 = diag(gamma).", _MIXED)
    gamma_theta2: Num = _f("Adaptation gain of every theta2 estimate (13.49), Gamma_2 = diag(gamma).", _MIXED)
    gamma_theta3: Num = _f("Adaptation gain of every theta3 estimate (13.60), Gamma_3 = diag(gamma).", _MIXED)
    gamma_theta4: Num = _f("Adaptation gain of every theta4 estimate (13.60), Gamma_4 = diag(gamma).", _MIXED)
    epsilon_2: PosVec3 = field(
        unit="W",
        description="tanh widths epsilon_21..23 of the robust terms in tau_u (13.48), W = N m/s "
        "(not printed in the chapter).",
    )
    epsilon_4: PosVec3 = field(
        unit="N m/s",
        description="tanh widths epsilon_41..43 of the robust terms in tau_2 (13.61) (not printed in the chapter).",
    )
    mu: Num = _f(
        "Projection width (13.52) as a fraction of each estimate's bound: mu_i = mu * omega_M,i "
        "(the chapter's mu is not printed).",
        DIMENSIONLESS,
    )
    bound_spread: Num = field(
        0.15,
        unit=DIMENSIONLESS,
        gt=0,
        lt=1,
        description="Relative spread of the true parameters and disturbance bounds about nominal: "
        "projection bound omega_M = the largest |theta| over the box nominal x [1 - spread, 1 + spread] "
        "(13.52), minimum values (1 - spread) nominal (section 13.7: 0.15).",
    )
    initial_fraction: Num = field(
        0.7,
        unit=DIMENSIONLESS,
        ge=0,
        le=1.15,
        description="Initial estimate = fraction * nominal value, for every theta (section 13.7: 0.7); "
        "at most 1 + bound_spread, inside the projection's bound (13.52).",
    )

    u_approach_max: Pos | None = field(
        None,
        unit="m/s",
        description="Bound U of the approach term of u_d (> 0): U tanh(k1 (d_e - delta_e)/U) in place of "
        "k1 (d_e - delta_e) (13.42), so that a start far from the path asks for at most U of approach speed "
        "(a departure from the chapter: docs/controller.md, section 4.16). Unset: the chapter's term.",
    )

    @model_validator(mode="after")
    def _start_inside_bound(self) -> Gains:
        if self.initial_fraction > 1.0 + self.bound_spread:
            raise ValueError(
                f"initial_fraction {self.initial_fraction:g} puts the initial estimates outside the projection "
                f"bound (1 + bound_spread) |nominal| = {1 + self.bound_spread:g} |nominal| (expected at most "
                f"{1 + self.bound_spread:g}, 13.52)"
            )
        return self


class AutopilotBand(_Strict):
    """Natural frequency and damping ratio of one autopilot (MSS SIMnpsauv.m)."""

    omega: Num = _f(
        "Natural frequency omega: K_p = M_jj omega^2, K_d = 2 zeta omega M_jj, K_i = K_p omega/10.", "rad/s"
    )
    zeta: Num = _f("Damping ratio zeta.", DIMENSIONLESS)


class SurgeBand(_Strict):
    """The surge speed loop: PI with damping feedforward."""

    omega: Num = _f("Bandwidth omega_u: K_p,u = M_11 omega_u, K_i,u = K_p,u omega_u/10.", "rad/s")


class ReferenceFilter(_Strict):
    """The reference filter of theta_d and psi_d (a continuous form of MSS LOSobserver.m)."""

    omega_theta: Num = _f("Natural frequency of the theta_d filter (critically damped).", "rad/s")
    omega_psi: Num = _f("Natural frequency of the psi_d filter (critically damped).", "rad/s")


class AlosPidGains(_Strict):
    """Constants of the baseline controller alos_pid: 3-D adaptive line-of-sight guidance
    (Fossen and Aguiar, Automatica 163, 2024, 111556; MSS ALOS3D.m) with a reference filter
    and moment-level PID autopilots whose gains follow from the nominal vehicle's masses
    (MSS SIMnpsauv.m). docs/controller.md, section alos_pid."""

    KIND: ClassVar[str] = "alos_pid"
    DEFAULT_FILE: ClassVar[str] = "configs/gains/alos_pid.yaml"

    controller: Literal["alos_pid"] = Field(description="The controller these gains are for: alos_pid.")
    delta_h: Num = field(20.0, unit="m", gt=0, description="Horizontal look-ahead distance Delta_h (MSS: 20).")
    delta_v: Num = field(20.0, unit="m", gt=0, description="Vertical look-ahead distance Delta_v (MSS: 20).")
    gamma_h: Num = field(
        0.001, unit="rad/(m s)", gt=0,
        description="Adaptation gain of the horizontal crab angle beta_c^ (MSS: 0.001).",
    )  # fmt: skip
    gamma_v: Num = field(
        0.001, unit="rad/(m s)", gt=0,
        description="Adaptation gain of the vertical crab angle alpha_c^ (MSS: 0.001).",
    )  # fmt: skip
    m_theta_deg: Num = field(
        20.0, unit="degree", gt=0, lt=90, description="Bound M_theta of |alpha_c^|, |beta_c^| (MSS: 20)."
    )
    mu: Num = field(
        0.05, unit=DIMENSIONLESS, gt=0, le=1,
        description="Width of the crab-angle projection (13.52) as a fraction of M_theta.",
    )  # fmt: skip
    k_s: Num = field(1.0, unit="1/s", gt=0, description="Along-track gain k_s of s' = (t . p' + k_s x_e)/|p_d'|.")
    filter: ReferenceFilter = Field(default_factory=lambda: ReferenceFilter(omega_theta=0.5, omega_psi=0.5),
                                    description="Reference filter of theta_d and psi_d.")  # fmt: skip
    pitch: AutopilotBand = Field(default_factory=lambda: AutopilotBand(omega=0.6, zeta=0.8),
                                 description="Pitch PID (MSS SIMnpsauv.m: omega 0.6 rad/s, zeta 0.8).")  # fmt: skip
    yaw: AutopilotBand = Field(default_factory=lambda: AutopilotBand(omega=1.0, zeta=0.8),
                               description="Yaw PID (MSS SIMnpsauv.m: omega 1.0 rad/s, zeta 0.8).")  # fmt: skip
    roll: AutopilotBand = Field(default_factory=lambda: AutopilotBand(omega=1.0, zeta=0.8),
                                description="Roll PD holding phi = 0 (chosen: omega 1.0 rad/s, zeta 0.8).")  # fmt: skip
    surge: SurgeBand = Field(default_factory=lambda: SurgeBand(omega=0.5),
                             description="Surge speed PI (chosen: omega_u 0.5 rad/s).")  # fmt: skip
    model_feedforward: bool = Field(
        True, strict=True,
        description="Feed the nominal Coriolis and centripetal terms of (13.1) forward in the inputs (Fossen "
        "2021, nonlinear PID); without them the diagonal vehicle's Munk moments make it directionally unstable "
        "at speed.",
    )  # fmt: skip

    @property
    def delta_e(self) -> float:
        """The distance alos_pid drives d_e to, m: 0, the path itself (do_pan: delta_e, 13.42)."""
        return 0.0


GAINS_MODELS: tuple[type[_Strict], ...] = (Gains, AlosPidGains)
"""The gains model of each controller kind, the default (a gains file without
``controller``) first."""

CONTROLLER_KINDS: tuple[str, ...] = tuple(m.KIND for m in GAINS_MODELS)
"""The controllers a mission may choose (mission key ``controller``)."""

DEFAULT_CONTROLLER = CONTROLLER_KINDS[0]
"""The controller of a mission without the key ``controller``."""

ControllerName = Literal[CONTROLLER_KINDS]
"""The type of a controller's name in a file (``controller``, the keys of ``gains_for``)."""

GainsSpec = Annotated[
    Annotated[Gains, Tag(Gains.KIND)] | Annotated[AlosPidGains, Tag(AlosPidGains.KIND)],
    Discriminator(_tag("controller", DEFAULT_CONTROLLER)),
]
"""A gains model of any controller kind, told apart by its key ``controller``."""


def gains_model(controller: str) -> type[_Strict]:
    """The gains model of controller kind ``controller``."""
    return next(m for m in GAINS_MODELS if m.KIND == controller)
