"""The vehicle file: the plant's constants (13.3)-(13.6) by the chapter's names."""

from __future__ import annotations

from pydantic import (
    Field,
)

from auvpf.config.base import Num, _f, _Strict
from auvpf.config.gains import ControllerName, GainsSpec

__all__ = ["Vehicle"]


class Vehicle(_Strict):
    """Plant parameters of (13.1)-(13.6): diagonal inertia (rigid body plus added mass),
    linear and nonlinear damping, restoring moments. Keys as in the chapter."""

    name: str = Field("vehicle", description="Free-text name of the vehicle.")
    m11: Num = _f("Surge mass incl. added mass (13.3).", "kg")
    m22: Num = _f("Sway mass incl. added mass (13.3).", "kg")
    m33: Num = _f("Heave mass incl. added mass (13.3).", "kg")
    m44: Num = _f("Roll inertia incl. added inertia (13.3).", "kg m^2")
    m55: Num = _f("Pitch inertia incl. added inertia (13.3).", "kg m^2")
    m66: Num = _f("Yaw inertia incl. added inertia (13.3).", "kg m^2")
    d11: Num = _f("Linear surge damping (13.5); the proof (13.70) needs it > 0.", "N s/m")
    d22: Num = _f("Linear sway damping (13.5); the proof (13.88) needs it > 0.", "N s/m")
    d33: Num = _f("Linear heave damping (13.5); the proof (13.88) needs it > 0.", "N s/m")
    d44: Num = _f("Linear roll damping (13.5); the proof (D20 in 13.64) needs it > 0.", "N m s/rad")
    d55: Num = _f("Linear pitch damping (13.5); the proof (D20 in 13.64) needs it > 0.", "N m s/rad")
    d66: Num = _f("Linear yaw damping (13.5); the proof (D20 in 13.64) needs it > 0.", "N m s/rad")
    d_u2: Num = _f("Quadratic surge damping (13.5).", "N s^2/m^2", False)
    d_u3: Num = _f("Cubic surge damping (13.5).", "N s^3/m^3", False)
    d_v2: Num = _f("Quadratic sway damping (13.5).", "N s^2/m^2", False)
    d_v3: Num = _f("Cubic sway damping (13.5); the proof (13.87) needs it > 0.", "N s^3/m^3")
    d_w2: Num = _f("Quadratic heave damping (13.5).", "N s^2/m^2", False)
    d_w3: Num = _f("Cubic heave damping (13.5); the proof (13.87) needs it > 0.", "N s^3/m^3")
    d_p2: Num = _f("Quadratic roll damping (13.5).", "N m s^2/rad^2", False)
    d_p3: Num = _f("Cubic roll damping (13.5).", "N m s^3/rad^3", False)
    d_q2: Num = _f("Quadratic pitch damping (13.5).", "N m s^2/rad^2", False)
    d_q3: Num = _f("Cubic pitch damping (13.5).", "N m s^3/rad^3", False)
    d_r2: Num = _f("Quadratic yaw damping (13.5).", "N m s^2/rad^2", False)
    d_r3: Num = _f("Cubic yaw damping (13.5).", "N m s^3/rad^3", False)
    restoring_roll: Num = _f("Roll restoring coefficient rho g Nabla GM_T (13.6).", "N m", False)
    restoring_pitch: Num = _f("Pitch restoring coefficient rho g Nabla GM_L (13.6).", "N m", False)
    gains_for: dict[ControllerName, GainsSpec | str] | None = Field(
        None,
        exclude=True,
        description="The gains tuned for this vehicle, by controller, each a mapping or the path of a gains file "
        "relative to the vehicle file, e.g. {CONTROLLER: ../gains/FILE.yaml}: "
        "a mission on this vehicle whose own gains and gains_for do not give its controller's gains runs with "
        "these (the gains rule, docs/gains.md); a file is read when a run needs it. Absent: the shipped gains of "
        "the stand-in vehicle.",
    )
