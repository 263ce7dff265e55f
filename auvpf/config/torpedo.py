"""The vehicle file of the full plant (plant kind ``torpedo``): the geometry and the
coefficients of a torpedo-shaped AUV with a propeller, a rudder and stern planes, and
what follows from them before any simulation: the mass matrices, the hull's lift and drag
coefficients, the cross-flow stations (:func:`mass_matrices`, :func:`hull_coefficients`,
:func:`crossflow_stations`).

The model is T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
2nd ed., Wiley 2021 ("Fossen 2021"), section 8.4.2, as implemented in
PythonVehicleSimulator (PVS, github.com/cybergalactic/PythonVehicleSimulator, commit
c717e073d7a8, ``vehicles/remus100.py`` with ``lib/gnc.py``); the equations are in
docs/full-plant.md and :mod:`auvpf.plants.torpedo`.

A vehicle file is told apart from the chapter's diagonal one by its key
``plant: torpedo`` (the diagonal file has no ``plant`` key). Units are SI; angles in the
file are degrees where the name says ``_deg``. Every modelling choice of the published
model is the default of :class:`ModelChoices`; a departure is a named option. The factors
``hull.lift_factor`` and ``added_mass.factor`` (1: published) scale the hull's lift and the
added mass, for dispersions of the coefficients. A mass matrix M = M_RB + M_A that
is not symmetric positive definite is refused here, in one line."""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, Strict, field_validator, model_validator

from auvpf.config.base import NonNeg, Num, Pos, Vec3, _Check, _Strict
from auvpf.config.gains import ControllerName, GainsSpec

__all__ = [
    "TorpedoVehicle",
    "ModelChoices",
    "FinPlane",
    "PropellerSpec",
    "rigid_body",
    "lamb_k_factors",
    "mass_matrices",
    "hull_coefficients",
    "crossflow_stations",
]

_PVS = "PythonVehicleSimulator c717e07 vehicles/remus100.py"


class Water(_Strict):
    density: Pos = Field(description="Water density rho, kg/m^3.")
    gravity: Pos = Field(description="Acceleration of gravity g, m/s^2 (W = m g).")


class Hull(_Strict):
    length: Pos = Field(description="Hull length L, m; the spheroid's semi-axis a = L/2.")
    diameter: Pos = Field(
        description="Hull diameter D, m; semi-axis b = D/2, the cross-flow strips' height and the lift model's span."
    )
    planform_area_factor: Pos = Field(
        description="S / (L D), -: the hull's planform area S of its lift and drag (PUBLISHED 0.7, "
        f"'S = 70 % of rectangle L D', {_PVS})."
    )
    drag_coefficient: Pos = Field(
        description="Cd, -, the hull's axial drag on its frontal area pi D^2/4; CD_0 = Cd pi (D/2)^2 / S "
        "(Allen et al. 2000: 0.42)."
    )
    oswald_efficiency: Pos = Field(
        description="Oswald efficiency e, -, of the induced drag CL^2/(pi e AR) (PUBLISHED 0.7, PVS gnc.forceLiftDrag)."
    )
    lift_factor: Pos = Field(
        1.0,
        description="-, multiplies the hull's lift slope CL_alpha = pi AR/(1 + sqrt(1 + (AR/2)^2)) (Beard and McLain "
        "2012; PVS gnc.forceLiftDrag); 1 = published. For dispersions of the lift coefficient.",
    )


class Spheroid(_Strict):
    kind: Literal["spheroid"] = Field(
        description="m = 4/3 pi rho a b^2, Ix = 2/5 m b^2, Iy = Iz = 1/5 m (a^2 + b^2) (PUBLISHED, Fossen 2021 "
        "sec. 8.4.2)."
    )


class GivenRigidBody(_Strict):
    kind: Literal["given"] = Field(description="Mass and principal inertia given.")
    mass: Pos = Field(description="Rigid-body mass m, kg.")
    inertia: Annotated[list[Pos], Field(min_length=3, max_length=3)] = Field(
        description="[Ix, Iy, Iz], kg m^2, principal moments of inertia about the CG, body axes."
    )


class MassProps(_Strict):
    rigid_body: Spheroid | GivenRigidBody = Field(discriminator="kind", description="Rigid-body mass and inertia.")
    cg: Vec3 = Field(description="[x_g, y_g, z_g], m: the CG from the origin CO, body axes (z down).")
    cb: Vec3 = Field(description="[x_b, y_b, z_b], m: the CB from the origin CO, body axes.")
    buoyancy: Literal["neutral"] | Pos = Field(
        description="B, N: 'neutral' for B = W = m g (PUBLISHED), or a number in N."
    )


class LambAddedMass(_Strict):
    kind: Literal["lamb"] = Field(
        description="Lamb's k-factors of the prolate spheroid (PUBLISHED, Fossen 2021 sec. 8.4.2): "
        "M_A = diag(m_f k1, m_f k2, m_f k2, r44 Ix, k' I_f, k' I_f) at the CO."
    )
    roll_ratio: NonNeg = Field(description="r44, -: added roll inertia A44 = r44 Ix (PUBLISHED 0.3).")
    factor: Pos = Field(1.0, description="-, multiplies M_A; 1 = published. For dispersions of the added mass.")


class MatrixAddedMass(_Strict):
    kind: Literal["matrix"] = Field(description="A 6x6 added-mass matrix given.")
    matrix: Annotated[
        list[Annotated[list[Num], Field(min_length=6, max_length=6)]], Field(min_length=6, max_length=6)
    ] = Field(
        description="M_A, 6x6 at the origin CO, rows and columns (u, v, w, p, q, r); kg, kg m, kg m^2 (minus the "
        "hydrodynamic derivatives: M_A(1,1) = -X_udot); symmetric."
    )
    factor: Pos = Field(1.0, description="-, multiplies M_A; 1 = as given. For dispersions of the added mass.")

    @field_validator("matrix")
    @classmethod
    def _symmetric(cls, m):
        for i in range(6):
            for j in range(i + 1, 6):
                if abs(m[i][j] - m[j][i]) > 1e-9 * max(1.0, abs(m[i][j]), abs(m[j][i])):
                    raise _Check(
                        f"must be symmetric: entry ({i + 1},{j + 1}) is {m[i][j]:g}, entry ({j + 1},{i + 1}) is "
                        f"{m[j][i]:g} (expected equal entries)"
                    )
        return m


class Damping(_Strict):
    surge_time_constant: Pos = Field(description="T_surge, s: D11 = M11 / T_surge (PUBLISHED 20).")
    sway_time_constant: Pos = Field(description="T_sway, s: D22 = M22 / T_sway (PUBLISHED 20).")
    heave_time_constant: Pos = Field(description="T_heave, s: D33 = M33 / T_heave (PUBLISHED = T_sway).")
    roll_damping_ratio: Pos = Field(
        description="zeta_roll, -: D44 = 2 zeta_roll w_roll M44, w_roll = sqrt((z_g W - z_b B) / M44) (PUBLISHED 0.3)."
    )
    pitch_damping_ratio: Pos = Field(description="zeta_pitch, -: D55 likewise with M55 (PUBLISHED 0.8).")
    yaw_time_constant: Pos = Field(description="T_yaw, s: D66 = M66 / T_yaw (PUBLISHED 1).")


class CrossFlow(_Strict):
    cd_2d: Pos = Field(
        description="Hoerner's 2-D cross-flow drag coefficient of a strip, -, at B/(2T) of the section (PUBLISHED: the "
        "circle, B = T = D, B/(2T) = 0.5; PVS gnc.Hoerner)."
    )


class FinPlane(_Strict):
    area_each: Pos = Field(description="Area of one fin, m^2.")
    count: Annotated[int, Strict(), Field(ge=1)] = Field(description="Fins in the plane, -.")
    cl_delta: Pos = Field(description="Lift slope CL_delta, 1/rad, on the plane's total area (count x area_each).")
    position: Vec3 = Field(
        description="[x, y, z], m: the centre of pressure from the CO, body axes; x must not be 0 (the fin's moment "
        "arm, which the allocation inverts)."
    )
    limit_deg: Annotated[Num, Field(gt=0, lt=90)] = Field(description="Angle limit, deg: |delta| <= limit.")
    time_constant: Pos = Field(description="First-order lag T_delta, s.")

    @field_validator("position")
    @classmethod
    def _arm(cls, v):
        if v[0] == 0.0:
            raise _Check("x = 0: the fin gives no moment to allocate (expected the fin ahead of or behind the CO)")
        return v


class Fins(_Strict):
    rudder: FinPlane = Field(description="The rudder pair: lift along y (sway), moments r x F.")
    stern: FinPlane = Field(description="The stern-plane pair: lift along z (heave), moments r x F.")


class PropellerSpec(_Strict):
    diameter: Pos = Field(description="Propeller diameter D_p, m.")
    thrust_deduction: Annotated[Num, Field(ge=0, lt=1)] = Field(description="t, -: applied thrust (1 - t) T.")
    wake_fraction: Annotated[Num, Field(ge=0, lt=1)] = Field(description="w, -: advance speed Va = (1 - w) U.")
    kt_0: Pos = Field(description="KT at J = 0, -.")
    kq_0: Num = Field(description="KQ at J = 0, -.")
    j_max: Pos = Field(description="J_max, -: the advance ratio of the second point.")
    kt_j_max: Num = Field(description="KT at J_max, -; KT linear in J between the two points.")
    kq_j_max: Num = Field(description="KQ at J_max, -.")
    limit_rpm: Pos = Field(description="Speed limit, rpm: |n| <= limit.")
    time_constant: Pos = Field(description="First-order lag T_n, s.")


class ModelChoices(_Strict):
    """The published model's choices; each default is the published one."""

    roll_torque_factor: NonNeg = Field(
        0.1,
        description="-, the share of the propeller torque that rolls the vehicle, K = factor Q (PUBLISHED 0.1: 'scaled "
        f"down by a factor of 10 to match exp. results', {_PVS})",
    )
    advance_speed: Literal["ground", "water"] = Field(
        "ground",
        description="U of Va = (1 - w) U: 'ground', |nu1| the speed over ground (PUBLISHED), or 'water', |nu1 - nu_c|.",
    )
    crossflow_strips: Annotated[int, Strict(), Field(ge=1, le=1000)] = Field(
        20, description="n, -: strips of width L/n (PUBLISHED 20, PVS gnc.crossFlowDrag)."
    )
    crossflow_rule: Literal["pvs_endpoints", "midpoint"] = Field(
        "pvs_endpoints",
        description="'pvs_endpoints': n + 1 stations from -L/2 to L/2, each weighted L/n (PUBLISHED; it integrates "
        "over L (1 + 1/n)); 'midpoint': n stations at the strips' centres.",
    )
    crossflow_vertical: bool = Field(
        False,
        description="false: cross-flow drag in sway and yaw only (PUBLISHED); true: in heave and pitch as well.",
    )
    munk_terms: Literal["zeroed", "full"] = Field(
        "zeroed",
        description="'zeroed': the eight entries (5,1), (1,5), (5,3), (3,5), (6,1), (1,6), (6,2), (2,6) of C_A set to "
        "0, the Munk moments among them (PUBLISHED); 'full': C_A of Kirchhoff's equations (Fossen 2021 Theorem 3.2; "
        "with the published fins, which give no lift from the incidence of the flow, the hull then diverges).",
    )
    damping_fade_rate: NonNeg = Field(
        3.0,
        description="k, s/m: D11 and D22 times exp(-k U_r), U_r the relative speed (PUBLISHED 3; 0 keeps them).",
    )
    current_frame: Literal["yaw_only", "rotation"] = Field(
        "yaw_only",
        description="nu_c from the NED current: 'yaw_only', Rz(psi)^T of its horizontal part and nu_c' = (r v_c, "
        "-r u_c, 0) (PUBLISHED; a vertical current is ignored); 'rotation', R(eta2)^T V_c and -omega x nu_c, as the "
        "diagonal plant (docs/controller.md section 8).",
    )


class TorpedoVehicle(_Strict):
    """A torpedo-shaped AUV for the full plant (:mod:`auvpf.plants.torpedo`)."""

    plant: Literal["torpedo"] = Field(
        description="Plant kind: the full model of a torpedo AUV (auvpf.plants.PLANTS); a vehicle file without this "
        "key is the chapter's diagonal one."
    )
    name: str = Field("torpedo", description="Free-text name of the vehicle.")
    source: str = Field("", description="Where the numbers come from (free text).")
    water: Water
    hull: Hull
    mass: MassProps
    added_mass: LambAddedMass | MatrixAddedMass = Field(discriminator="kind")
    damping: Damping
    crossflow: CrossFlow
    fins: Fins
    propeller: PropellerSpec
    choices: ModelChoices = Field(default_factory=ModelChoices)
    gains_for: dict[ControllerName, GainsSpec | str] | None = Field(
        None,
        exclude=True,
        description="The gains tuned for this vehicle, by controller, each a mapping or the path of a gains file "
        "relative to the vehicle file (the gains rule, docs/gains.md).",
    )

    @model_validator(mode="after")
    def _physical(self) -> TorpedoVehicle:
        a, b = self.hull.length / 2.0, self.hull.diameter / 2.0
        if self.added_mass.kind == "lamb" and not a > b:
            raise _Check(
                f"added_mass: Lamb's k-factors need a prolate spheroid (expected hull.length > hull.diameter, got "
                f"{self.hull.length:g} m and {self.hull.diameter:g} m)"
            )
        m_rb, m_a = mass_matrices(self)
        lam = np.linalg.eigvalsh(m_rb + m_a)
        if not lam[0] > 0.0:
            raise _Check(
                f"mass matrix M = M_RB + M_A is not positive definite: its smallest eigenvalue is {lam[0]:.6g} (SI "
                "units; expected M symmetric positive definite, Fossen 2021 sec. 3.3: check added_mass and the rigid "
                "body's mass, inertia and CG)"
            )
        w = rigid_body(self)[0] * self.water.gravity
        buoy = w if self.mass.buoyancy == "neutral" else float(self.mass.buoyancy)
        zw = self.mass.cg[2] * w - self.mass.cb[2] * buoy
        if not zw > 0.0:
            raise _Check(
                f"mass: z_g W - z_b B is {zw:.6g} N m (expected > 0, the CG below the CB: the roll and pitch damping "
                "ratios need a restoring moment)"
            )
        return self


# --------------------------------------------------------------------------- derived quantities
def rigid_body(v: TorpedoVehicle) -> tuple[float, tuple[float, float, float]]:
    """(m kg, (Ix, Iy, Iz) kg m^2 about the CG). The spheroid (PUBLISHED, Fossen 2021
    sec. 8.4.2): m = 4/3 pi rho a b^2, Ix = 2/5 m b^2, Iy = Iz = 1/5 m (a^2 + b^2)."""
    rb = v.mass.rigid_body
    a, b = v.hull.length / 2.0, v.hull.diameter / 2.0
    if rb.kind == "spheroid":
        m = 4.0 / 3.0 * math.pi * v.water.density * a * b * b
        return m, (0.4 * m * b * b, 0.2 * m * (a * a + b * b), 0.2 * m * (a * a + b * b))
    ix, iy, iz = (float(i) for i in rb.inertia)
    return float(rb.mass), (ix, iy, iz)


def lamb_k_factors(a: float, b: float) -> tuple[float, float, float]:
    """Lamb's k-factors k1 (surge), k2 (sway, heave), k' (pitch, yaw) of a prolate
    spheroid with semi-axes a > b (Lamb 1932; Fossen 2021 sec. 8.4.2):

        e = sqrt(1 - (b/a)^2),
        alpha_0 = 2 (1 - e^2)/e^3 (1/2 ln((1+e)/(1-e)) - e),
        beta_0 = 1/e^2 - (1 - e^2)/(2 e^3) ln((1+e)/(1-e)),
        k1 = alpha_0/(2 - alpha_0),  k2 = beta_0/(2 - beta_0),
        k' = e^4 (beta_0 - alpha_0) / ((2 - e^2)(2 e^2 - (2 - e^2)(beta_0 - alpha_0)))."""
    e = math.sqrt(1.0 - (b / a) ** 2)
    log = math.log((1.0 + e) / (1.0 - e))
    alpha_0 = 2.0 * (1.0 - e * e) / e**3 * (0.5 * log - e)
    beta_0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e**3) * log
    dba = beta_0 - alpha_0
    kp = e**4 * dba / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * dba))
    return alpha_0 / (2.0 - alpha_0), beta_0 / (2.0 - beta_0), kp


def _skew(r) -> np.ndarray:
    """S(r), S(r) b = r x b (Fossen 2021 sec. 2.1)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def mass_matrices(v: TorpedoVehicle) -> tuple[np.ndarray, np.ndarray]:
    """(M_RB, M_A), 6x6 at the origin CO.

    M_RB = H(r_g)^T diag(m, m, m, Ix, Iy, Iz) H(r_g), H(r) = [[I, S(r)^T], [0, I]]
    (Fossen 2021 sec. 3.3), r_g the CG from the CO. M_A: Lamb's k-factors (PUBLISHED),
    diag(m_f k1, m_f k2, m_f k2, r44 Ix, k' I_f, k' I_f), m_f = 4/3 pi rho a b^2 and
    I_f = 1/5 m_f (a^2 + b^2) the displaced spheroid's mass and pitch inertia (the rigid
    body's when it is the spheroid, as published), or the given matrix; either times
    ``added_mass.factor``."""
    m, (ix, iy, iz) = rigid_body(v)
    h = np.eye(6)
    h[0:3, 3:6] = _skew(np.asarray(v.mass.cg, float)).T
    m_rb = h.T @ np.diag([m, m, m, ix, iy, iz]) @ h
    am = v.added_mass
    if am.kind == "lamb":
        a, b = v.hull.length / 2.0, v.hull.diameter / 2.0
        k1, k2, kp = lamb_k_factors(a, b)
        m_f = 4.0 / 3.0 * math.pi * v.water.density * a * b * b
        i_f = 0.2 * m_f * (a * a + b * b)
        m_a = np.diag([m_f * k1, m_f * k2, m_f * k2, am.roll_ratio * ix, kp * i_f, kp * i_f])
    else:
        m_a = np.asarray(am.matrix, float)
        m_a = 0.5 * (m_a + m_a.T)
    return m_rb, am.factor * m_a


def hull_coefficients(v: TorpedoVehicle) -> dict[str, float]:
    """The hull's lift and drag (PVS gnc.forceLiftDrag, after Beard and McLain 2012):
    S = planform_area_factor L D (m^2), span b = D (PUBLISHED), AR = b^2/S,
    CL_alpha = lift_factor pi AR/(1 + sqrt(1 + (AR/2)^2)) (1/rad), CD_0 = Cd pi (D/2)^2/S,
    k_induced = 1/(pi e AR); ``half_rho_s`` = 1/2 rho S (kg/m)."""
    h = v.hull
    s = h.planform_area_factor * h.length * h.diameter
    ar = h.diameter**2 / s
    return {
        "area": s,
        "half_rho_s": 0.5 * v.water.density * s,
        "cd_0": h.drag_coefficient * math.pi * (h.diameter / 2.0) ** 2 / s,
        "cl_alpha": h.lift_factor * math.pi * ar / (1.0 + math.sqrt(1.0 + (ar / 2.0) ** 2)),
        "k_induced": 1.0 / (math.pi * h.oswald_efficiency * ar),
    }


def crossflow_stations(v: TorpedoVehicle) -> tuple[float, float, float, int]:
    """(x_0 m, spacing m, weight of each station m, number of stations) of the cross-flow
    strips (PVS gnc.crossFlowDrag): PUBLISHED ``pvs_endpoints``, n + 1 stations from -L/2 to
    L/2 each weighted L/n; ``midpoint``, n stations at the strips' centres."""
    length, n = v.hull.length, v.choices.crossflow_strips
    if v.choices.crossflow_rule == "pvs_endpoints":
        return -length / 2.0, length / n, length / n, n + 1
    return -length / 2.0 + length / (2.0 * n), length / n, length / n, n
