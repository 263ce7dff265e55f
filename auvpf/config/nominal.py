"""The controller's nominal vehicle on the full plant: the chapter's diagonal model class
(13.3)-(13.6) derived from a torpedo vehicle file at a cruise speed U0 by one documented
rule (:func:`derive_nominal`; docs/full-plant.md, "The controller's nominal model"), and
the sizes of what the derivation leaves out at that speed (:func:`left_out`).

The rule, term by term (M = M_RB + M_A of :func:`auvpf.config.torpedo.mass_matrices`;
D11..D66, the fade k, S, CD_0, CL_alpha and the strips as in :mod:`auvpf.plants.torpedo`):

* m11..m66 = diag(M) (``masses: diagonal``, the default); ``masses: munk_free`` takes
  m22 = m33 = m11 = M11 instead, so that the chapter's Munk moments (m11 - m22) u v in yaw
  and (m33 - m11) u w in pitch (13.1) vanish, as they do in the plant (whose C_A has the
  entries (6,2), (5,3) zeroed, published); docs/full-plant.md weighs the two;
* d11 = D11 exp(-k U0) and d22 = D22 exp(-k U0), the faded linear terms at U0;
  d_u2 = 1/2 rho S CD_0, the hull's drag at zero incidence (exactly quadratic in u);
  d_v2 = 1/2 rho D Cd_2D sum_k w_k, the cross-flow strips in pure sway (exactly quadratic
  in v); d_r2 = 1/2 rho D Cd_2D sum_k |x_k|^3 w_k, the strips in pure yaw;
* d33 = D33 + 1/2 rho S (CL_alpha + CD_0) U0: the hull's lift and drag linearised in w at
  u = U0 (Z = -1/2 rho S (CL_alpha + CD_0) u w for small w/u), exact at U0 only;
* with ``choices.crossflow_vertical``, d_w2 = d_v2 and d_q2 = d_r2 (the strips in heave
  and pitch); else 0;
* d44, d55, d66 = D44, D55, D66; the other quadratic and cubic terms 0, but d_v3 = d_w3 =
  :data:`CUBIC_FLOOR`, which the chapter's proof needs positive (13.87) and the full model
  does not have;
* restoring_roll = restoring_pitch = z_g W - z_b B (the plant's g(eta) with x_g W = x_b B,
  y_g W = y_b B: K = (z_g W - z_b B) cos(theta) sin(phi), M = (z_g W - z_b B) sin(theta)).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from auvpf.config.torpedo import TorpedoVehicle, crossflow_stations, hull_coefficients, mass_matrices, rigid_body
from auvpf.config.vehicle import Vehicle

__all__ = ["CUBIC_FLOOR", "MASS_RULES", "derive_nominal", "cruise_rpm", "left_out", "nominal_yaml"]

CUBIC_FLOOR = 1e-3
"""kg s/m^2: d_v3 and d_w3 of a derived nominal. The chapter's proof needs them > 0
(13.87); the full model has no cubic sway or heave damping; at 1e-3 they give 1e-6 N at
0.1 m/s."""


MASS_RULES = ("diagonal", "munk_free")
"""The rules of the nominal masses (module docstring)."""


def _strips(v: TorpedoVehicle) -> tuple[float, float]:
    """(sum_k w_k, sum_k |x_k|^3 w_k) of the cross-flow stations times 1/2 rho D Cd_2D:
    (kg/m, kg m^2)."""
    x0, dx, wk, n = crossflow_stations(v)
    xs = x0 + dx * np.arange(n)
    coef = 0.5 * v.water.density * v.hull.diameter * v.crossflow.cd_2d
    return float(coef * wk * n), float(coef * wk * np.sum(np.abs(xs) ** 3))


def _restoring(v: TorpedoVehicle) -> float:
    w = rigid_body(v)[0] * v.water.gravity
    b = w if v.mass.buoyancy == "neutral" else float(v.mass.buoyancy)
    return float(v.mass.cg[2] * w - v.mass.cb[2] * b)


def derive_nominal(v: TorpedoVehicle, speed: float, masses: Literal["diagonal", "munk_free"] = "diagonal") -> Vehicle:
    """The chapter's diagonal vehicle for a torpedo vehicle file at the cruise speed
    ``speed`` (U0, m/s; its magnitude is used), by the rule of the module docstring."""
    u0 = abs(float(speed))
    m_rb, m_a = mass_matrices(v)
    m = np.diag(m_rb + m_a)
    dm = v.damping
    zw = _restoring(v)
    fade = math.exp(-v.choices.damping_fade_rate * u0)
    hc = hull_coefficients(v)
    sway, yaw = _strips(v)
    vertical = bool(v.choices.crossflow_vertical)
    mm = list(map(float, m))
    if masses == "munk_free":
        mm[1] = mm[2] = mm[0]
    full = m_rb + m_a
    d44 = full[3, 3] * 2.0 * dm.roll_damping_ratio * math.sqrt(zw / full[3, 3])
    d55 = full[4, 4] * 2.0 * dm.pitch_damping_ratio * math.sqrt(zw / full[4, 4])
    return Vehicle(
        name=f"{v.name}: nominal at {u0:g} m/s ({masses} masses; auvpf.config.nominal)",
        m11=mm[0], m22=mm[1], m33=mm[2], m44=mm[3], m55=mm[4], m66=mm[5],
        d11=float(full[0, 0] / dm.surge_time_constant * fade), d22=float(full[1, 1] / dm.sway_time_constant * fade),
        d33=float(full[2, 2] / dm.heave_time_constant + hc["half_rho_s"] * (hc["cl_alpha"] + hc["cd_0"]) * u0),
        d44=float(d44), d55=float(d55), d66=float(full[5, 5] / dm.yaw_time_constant),
        d_u2=float(hc["half_rho_s"] * hc["cd_0"]), d_u3=0.0, d_v2=sway, d_v3=CUBIC_FLOOR,
        d_w2=sway if vertical else 0.0, d_w3=CUBIC_FLOOR, d_p2=0.0, d_p3=0.0,
        d_q2=yaw if vertical else 0.0, d_q3=0.0, d_r2=yaw, d_r3=0.0,
        restoring_roll=zw, restoring_pitch=zw,
    )  # fmt: skip


def _thrust(v: TorpedoVehicle, rpm: float, va: float) -> tuple[float, float]:
    """(thrust N, torque N m) of the propeller at ``rpm`` and advance speed ``va`` (as
    :func:`auvpf.plants.torpedo.propeller_force`, forward branch)."""
    p, rho = v.propeller, v.water.density
    n = rpm / 60.0
    kt = p.kt_0 + (p.kt_j_max - p.kt_0) / p.j_max * va / (n * p.diameter)
    kq = p.kq_0 + (p.kq_j_max - p.kq_0) / p.j_max * va / (n * p.diameter)
    return rho * p.diameter**4 * kt * n * n, rho * p.diameter**5 * kq * n * n


def cruise_rpm(v: TorpedoVehicle, speed: float) -> float:
    """The propeller speed (rpm) that holds ``speed`` (m/s) straight and level in still
    water: (1 - t) T(n, (1 - w) U0) = D11 exp(-k U0) U0 + 1/2 rho S CD_0 U0^2 (bisection)."""
    u0 = abs(float(speed))
    nom = derive_nominal(v, u0)
    drag = nom.d11 * u0 + nom.d_u2 * u0 * u0
    va = (1.0 - v.propeller.wake_fraction) * u0
    lo, hi = 1e-6, 1e5
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (1.0 - v.propeller.thrust_deduction) * _thrust(v, mid, va)[0] < drag:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def left_out(v: TorpedoVehicle, speed: float, sway: float = 0.1, heave: float = 0.05) -> list[tuple[str, float, str]]:
    """What the derived nominal leaves out of the full model at the cruise speed U0
    (``speed``, m/s), each as (what, size, unit), at a sway velocity ``sway`` and a heave
    velocity ``heave`` (m/s) typical of a turn and a depth change. Sizes from the vehicle
    file's own numbers (docs/full-plant.md lists them for REMUS 100)."""
    u0 = abs(float(speed))
    m_rb, m_a = mass_matrices(v)
    full = m_rb + m_a
    nom = derive_nominal(v, u0)
    fr, fs = v.fins.rudder, v.fins.stern
    rho = v.water.density
    q_r = 0.5 * rho * fr.area_each * fr.count * fr.cl_delta * u0 * u0
    q_s = 0.5 * rho * fs.area_each * fs.count * fs.cl_delta * u0 * u0
    n = cruise_rpm(v, u0)
    _, torque = _thrust(v, n, (1.0 - v.propeller.wake_fraction) * u0)
    hc = hull_coefficients(v)
    return [
        ("Munk yaw moment (m11 - m22) u v of the nominal, absent from the plant", (nom.m11 - nom.m22) * u0 * sway,
         "N m"),
        ("Munk pitch moment (m33 - m11) u w of the nominal, absent from the plant", (nom.m33 - nom.m11) * u0 * heave,
         "N m"),
        ("rudder moment at its limit", abs(fr.position[0]) * q_r * math.radians(fr.limit_deg), "N m"),
        ("stern-plane moment at its limit", abs(fs.position[0]) * q_s * math.radians(fs.limit_deg), "N m"),
        ("rudder side force per N m of yaw moment (1/|x_r|)", 1.0 / abs(fr.position[0]), "N per N m"),
        ("stern-plane side force per N m of pitch moment (1/|x_s|)", 1.0 / abs(fs.position[0]), "N per N m"),
        ("propeller roll torque at the cruise rpm", v.choices.roll_torque_factor * torque, "N m"),
        ("cruise rpm", n, "rpm"),
        ("CG coupling M(1,5) = -M(2,4) = m z_g (pitch moment per m/s^2 of surge acceleration)", full[0, 4], "kg m"),
        ("surge added-mass Coriolis M_A22 v r at r = 0.05 rad/s", m_a[1, 1] * sway * 0.05, "N"),
        ("d33 at 1.2 U0 less d33 at U0 (the hull lift grows with speed)",
         hc["half_rho_s"] * (hc["cl_alpha"] + hc["cd_0"]) * 0.2 * u0, "N s/m"),
        ("d_v3, d_w3 set to CUBIC_FLOOR, not in the plant", CUBIC_FLOOR, "kg s/m^2"),
    ]  # fmt: skip


def nominal_yaml(v: TorpedoVehicle, speed: float, masses: Literal["diagonal", "munk_free"] = "diagonal",
                 source: str = "") -> str:  # fmt: skip
    """The derived nominal as the text of a diagonal vehicle file (``auvpf nominal``), with
    the rule and the left-out terms as comments."""
    nom = derive_nominal(v, speed, masses)
    lines = [
        f"# The chapter's diagonal model (13.3)-(13.6) derived from {source or v.name}",
        f"# at the cruise speed U0 = {abs(speed):g} m/s, masses: {masses} (auvpf.config.nominal,",
        "# docs/full-plant.md). What the derivation leaves out, at U0:",
    ]
    for what, size, unit in left_out(v, speed):
        lines.append(f"#   {what}: {size:.4g} {unit}")
    lines.append(f"name: {nom.name!r}")
    for key, value in nom.model_dump(exclude={"name"}).items():
        lines.append(f"{key}: {float(value)!r}")
    return "\n".join(lines) + "\n"
