"""The full model of a torpedo-shaped AUV (plant kind ``torpedo``): Fossen's REMUS 100.

The model of T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
2nd ed., Wiley 2021 ("Fossen 2021"), section 8.4.2, as implemented in
PythonVehicleSimulator (PVS, github.com/cybergalactic/PythonVehicleSimulator, commit
c717e073d7a839dcb5956cf20c595132f1fa249a, ``vehicles/remus100.py`` with ``lib/gnc.py``).
Written here from the equations; none of PVS's code is used. Where PVS makes a modelling
choice (the "published choices", marked PUBLISHED below and in the vehicle file), it is
the default, and a departure is a named option (:class:`auvpf.config.torpedo.ModelChoices`,
compiled into :class:`Choices`). docs/full-plant.md gives the equations with their
sources in the handbook.

State (the plant's part of x): eta = (x, y, z, phi, theta, psi) in x[0:6] (m, NED; rad,
z-y-x Euler angles), nu = (u, v, w, p, q, r) in x[6:12] (m/s, rad/s, body axes: x
forward, y starboard, z down; the velocity over ground). Inputs: the applied actuator
values (delta_r, delta_s, n) (rudder and stern-plane angles in rad, propeller speed in
rpm: the actuator part's output, :mod:`auvpf.actuators.fins`), the disturbance tau_E (6,
N and N m, body axes) and the ocean current ``cur`` (9 entries: V_c NED m/s, dV_c/dt at
fixed depth m/s^2, dV_c/dz 1/s; :func:`auvpf.environment.currents.current_at`).

The equations (:func:`torpedo_rhs`):

    eta' = J(eta) nu                                                (Fossen 2021 ch. 2, zyx Euler angles)
    M nu_r' + C_RB(nu_r) nu_r + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)
        = tau_act + tau_liftdrag + tau_crossflow + tau_E,           (Fossen 2021 ch. 3 and sec. 8.4.2, on nu_r)
    nu' = nu_r' + nu_c',    nu_r = nu - nu_c,

with M = M_RB + M_A (6x6, at the origin CO), the Coriolis-centripetal terms from the mass
matrices by Kirchhoff's equations (Fossen 2021, Theorem 3.2; C_A with the published zeroed
Munk terms), linear damping faded with speed, the hull's lift and drag, cross-flow drag by
strips, restoring forces (Fossen 2021 ch. 4), fin lift and drag as forces at the fins,
and propeller thrust and torque (tau_act).

The constants travel as :class:`TorpedoParams`, a NamedTuple of NamedTuples of floats
(and row-major tuples for the 6x6 matrices), built by :func:`build_torpedo` from a
validated :class:`auvpf.config.torpedo.TorpedoVehicle`. No constant of REMUS 100 is in
this module.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from auvpf.config.torpedo import TorpedoVehicle, crossflow_stations, hull_coefficients, mass_matrices, rigid_body
from auvpf.plants.kinematics import _kinematics, body_current, j1_trig

__all__ = [
    "TorpedoMass",
    "TorpedoHydro",
    "TorpedoRestoring",
    "Fin",
    "Propeller",
    "Choices",
    "TorpedoParams",
    "NO_TORPEDO",
    "build_torpedo",
    "torpedo_rhs",
    "propeller_force",
    "fin_forces",
    "relative_velocity",
]


# ----------------------------------------------------------------------------- records
class TorpedoMass(NamedTuple):
    """The 6x6 matrices at the origin CO, each a row-major 36-tuple (SI: kg, kg m, kg m^2)."""

    m_rb: tuple  # M_RB = H(r_g)^T M_CG H(r_g) (Fossen 2021 ch. 3)
    m_a: tuple  # M_A, added mass (Lamb's k-factors, Fossen 2021 sec. 8.4.2, or given)
    m_inv: tuple  # (M_RB + M_A)^-1, checked positive definite by the vehicle file's schema


class TorpedoHydro(NamedTuple):
    """Damping, hull lift and drag, cross-flow drag."""

    d11: float  # N s/m, M11 / T_surge, faded by exp(-fade U_r)
    d22: float  # N s/m, M22 / T_sway, faded
    d33: float  # N s/m, M33 / T_heave (not faded, PUBLISHED)
    d44: float  # N m s/rad, 2 zeta_roll w_roll M44
    d55: float  # N m s/rad, 2 zeta_pitch w_pitch M55
    d66: float  # N m s/rad, M66 / T_yaw
    fade: float  # s/m, k of exp(-k U_r) on d11, d22 (PUBLISHED: 3)
    half_rho_s: float  # kg/m, 1/2 rho S, S the hull's planform area (PUBLISHED S = 0.7 L D)
    cd_0: float  # -, parasitic drag at alpha = 0, Cd pi (D/2)^2 / S
    cl_alpha: float  # 1/rad, lift_factor pi AR / (1 + sqrt(1 + (AR/2)^2)), AR = D^2 / S (Beard & McLain)
    k_induced: float  # -, 1 / (pi e AR): CD = cd_0 + k_induced CL^2
    cf_coef: float  # kg/m^2, 1/2 rho T Cd_2D (strip height T = D, Hoerner's Cd_2D)
    cf_x0: float  # m, first strip station
    cf_dx: float  # m, station spacing
    cf_w: float  # m, strip width (weight of each station)
    cf_n: int  # -, number of stations


class TorpedoRestoring(NamedTuple):
    """g(eta) of a submerged body (Fossen 2021 ch. 4)."""

    w_minus_b: float  # N, W - B
    xw: float  # N m, x_g W - x_b B
    yw: float  # N m, y_g W - y_b B
    zw: float  # N m, z_g W - z_b B


class Fin(NamedTuple):
    """One fin plane (the rudder pair or the stern-plane pair)."""

    half_rho_a_cl: float  # kg/(m rad), 1/2 rho A CL_delta (A the plane's total area)
    x: float  # m, centre of pressure, body axes
    y: float  # m
    z: float  # m
    limit: float  # rad, |delta| <= limit
    time_constant: float  # s, first-order lag


class Propeller(NamedTuple):
    """KT, KQ linear in the advance ratio (PVS remus100.dynamics; Allen et al. 2000)."""

    rho_d4: float  # kg/m, rho D^4
    rho_d5: float  # kg, rho D^5
    diameter: float  # m
    kt_0: float  # -, KT(J = 0)
    kt_slope: float  # -, dKT/dJ
    kq_0: float  # -, KQ(J = 0)
    kq_slope: float  # -, dKQ/dJ
    thrust_factor: float  # -, 1 - t (t the thrust deduction)
    wake_factor: float  # -, 1 - w: Va = (1 - w) U
    roll_factor: float  # -, K = roll_factor Q (PUBLISHED 0.1, "to match exp. results")
    limit: float  # rpm, |n| <= limit
    time_constant: float  # s, first-order lag


class Choices(NamedTuple):
    """The published model's switches (0 = PUBLISHED, the default; 1 = the departure)."""

    munk_full: int  # 0: C_A with the published eight zeroed entries; 1: C_A of Kirchhoff, whole
    advance_water: int  # 0: Va from the speed over ground |nu1|; 1: from |nu1 - nu_c|
    current_rotation: int  # 0: nu_c = Rz(psi)^T V_c horizontal (PVS); 1: R(eta2)^T V_c
    crossflow_vertical: int  # 0: cross-flow in sway and yaw only (PVS); 1: heave, pitch too


class TorpedoParams(NamedTuple):
    """Every constant of the plant; built by :func:`build_torpedo`."""

    mass: TorpedoMass
    hydro: TorpedoHydro
    rest: TorpedoRestoring
    rudder: Fin
    stern: Fin
    prop: Propeller
    choices: Choices


_EYE = tuple(float(v) for v in np.eye(6).ravel())
_NO_FIN = Fin(0.0, -1.0, 0.0, 0.0, 1.0, 1.0)
NO_TORPEDO = TorpedoParams(
    TorpedoMass(_EYE, tuple(0.0 for _ in range(36)), _EYE),
    TorpedoHydro(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0),
    TorpedoRestoring(0.0, 0.0, 0.0, 0.0),
    _NO_FIN,
    _NO_FIN,
    Propeller(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0),
    Choices(0, 0, 0, 0),
)
"""The record of a run on another plant (never read)."""


# ------------------------------------------------------------------------- Python side
def build_torpedo(v: TorpedoVehicle) -> TorpedoParams:
    """The record of a validated vehicle file (its mass matrix already checked symmetric
    positive definite and z_g W - z_b B > 0 by the schema)."""
    rho, g = v.water.density, v.water.gravity
    m_rb, m_a = mass_matrices(v)
    m = m_rb + m_a
    mass, _ = rigid_body(v)
    w = mass * g
    b = w if v.mass.buoyancy == "neutral" else float(v.mass.buoyancy)
    rg, rb = [float(c) for c in v.mass.cg], [float(c) for c in v.mass.cb]
    zw = rg[2] * w - rb[2] * b
    dm = v.damping
    w_roll = math.sqrt(zw / m[3, 3])  # rad/s, w_roll = sqrt((z_g W - z_b B) / M44)
    w_pitch = math.sqrt(zw / m[4, 4])
    hc = hull_coefficients(v)
    x0, dxs, wk, nst = crossflow_stations(v)
    hydro = TorpedoHydro(
        d11=float(m[0, 0] / dm.surge_time_constant),
        d22=float(m[1, 1] / dm.sway_time_constant),
        d33=float(m[2, 2] / dm.heave_time_constant),
        d44=float(m[3, 3] * 2.0 * dm.roll_damping_ratio * w_roll),
        d55=float(m[4, 4] * 2.0 * dm.pitch_damping_ratio * w_pitch),
        d66=float(m[5, 5] / dm.yaw_time_constant),
        fade=float(v.choices.damping_fade_rate),
        half_rho_s=float(hc["half_rho_s"]),
        cd_0=float(hc["cd_0"]),
        cl_alpha=float(hc["cl_alpha"]),
        k_induced=float(hc["k_induced"]),
        cf_coef=float(0.5 * rho * v.hull.diameter * v.crossflow.cd_2d),
        cf_x0=float(x0),
        cf_dx=float(dxs),
        cf_w=float(wk),
        cf_n=int(nst),
    )
    rest = TorpedoRestoring(float(w - b), float(rg[0] * w - rb[0] * b), float(rg[1] * w - rb[1] * b), float(zw))

    def fin(f) -> Fin:
        return Fin(float(0.5 * rho * f.area_each * f.count * f.cl_delta), *(float(c) for c in f.position),
                   math.radians(f.limit_deg), float(f.time_constant))  # fmt: skip

    p, ch = v.propeller, v.choices
    prop = Propeller(
        rho_d4=float(rho * p.diameter**4), rho_d5=float(rho * p.diameter**5), diameter=float(p.diameter),
        kt_0=float(p.kt_0), kt_slope=float((p.kt_j_max - p.kt_0) / p.j_max), kq_0=float(p.kq_0),
        kq_slope=float((p.kq_j_max - p.kq_0) / p.j_max), thrust_factor=float(1.0 - p.thrust_deduction),
        wake_factor=float(1.0 - p.wake_fraction), roll_factor=float(ch.roll_torque_factor),
        limit=float(p.limit_rpm), time_constant=float(p.time_constant),
    )  # fmt: skip
    choices = Choices(int(ch.munk_terms == "full"), int(ch.advance_speed == "water"),
                      int(ch.current_frame == "rotation"), int(bool(ch.crossflow_vertical)))  # fmt: skip

    def tup(a) -> tuple:
        return tuple(float(x) for x in np.asarray(a).ravel())

    return TorpedoParams(TorpedoMass(tup(m_rb), tup(m_a), tup(np.linalg.inv(m))), hydro, rest, fin(v.fins.rudder),
                         fin(v.fins.stern), prop, choices)  # fmt: skip


# ----------------------------------------------------------------------- compiled core
@njit(cache=True, error_model="numpy", inline="always")
def _mv6(m, a0, a1, a2, a3, a4, a5):
    """M a for a row-major 36-tuple M (a 6x6 matrix) and a = (a0, ..., a5)."""
    return (
        m[0] * a0 + m[1] * a1 + m[2] * a2 + m[3] * a3 + m[4] * a4 + m[5] * a5,
        m[6] * a0 + m[7] * a1 + m[8] * a2 + m[9] * a3 + m[10] * a4 + m[11] * a5,
        m[12] * a0 + m[13] * a1 + m[14] * a2 + m[15] * a3 + m[16] * a4 + m[17] * a5,
        m[18] * a0 + m[19] * a1 + m[20] * a2 + m[21] * a3 + m[22] * a4 + m[23] * a5,
        m[24] * a0 + m[25] * a1 + m[26] * a2 + m[27] * a3 + m[28] * a4 + m[29] * a5,
        m[30] * a0 + m[31] * a1 + m[32] * a2 + m[33] * a3 + m[34] * a4 + m[35] * a5,
    )


@njit(cache=True, error_model="numpy", inline="always")
def relative_velocity(choices, cur, R, cp, sp, p, q, r, z_dot):
    """nu_c (m/s) and nu_c' (m/s^2), body axes, for ``cur`` = (V_c, dV_c/dt|z, dV_c/dz).

    PUBLISHED (choices.current_rotation = 0; PVS remus100.dynamics): the current is
    horizontal and rotated by the heading only, nu_c = Rz(psi)^T (V_N, V_E, 0) =
    (V_N c_psi + V_E s_psi, -V_N s_psi + V_E c_psi, 0), and nu_c' = (r v_c, -r u_c, 0)
    plus Rz^T of the current's own rate (zero for a constant current; PVS has none);
    cp, sp = cos psi, sin psi. Option 1: nu_c = R(eta2)^T V_c and nu_c' = R^T dV_c/dt -
    omega x nu_c (:func:`auvpf.plants.kinematics.body_current`, docs/controller.md
    section 8), as the diagonal plant."""
    if choices.current_rotation == 1:
        return body_current(cur, R, p, q, r, z_dot)
    an = cur[3] + cur[6] * z_dot
    ae = cur[4] + cur[7] * z_dot
    uc = cur[0] * cp + cur[1] * sp
    vc = -cur[0] * sp + cur[1] * cp
    return (uc, vc, 0.0), (r * vc + an * cp + ae * sp, -r * uc - an * sp + ae * cp, 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def propeller_force(prop, n_rpm, va):
    """(X_prop N, K_prop N m): thrust along x and the torque about it, before the thrust
    deduction and the roll factor (PVS remus100.dynamics; Allen et al. 2000):

        n > 0:  X = rho D^4 (KT_0 n|n| + dKT/dJ (Va/D) |n|),  i.e. rho D^4 KT(J) n^2,
                KT(J) = KT_0 + dKT/dJ J, J = Va/(n D);  K the same with D^5, KQ;
        n <= 0: X = rho D^4 KT_0 n|n|,  K = rho D^5 KQ_0 n|n|  (reverse, braking);

    n in rev/s (n_rpm / 60), Va the advance speed (m/s)."""
    n = n_rpm / 60.0
    an = abs(n)
    if n > 0.0:
        j_term = va / prop.diameter * an
        return (prop.rho_d4 * (prop.kt_0 * an * n + prop.kt_slope * j_term),
                prop.rho_d5 * (prop.kq_0 * an * n + prop.kq_slope * j_term))  # fmt: skip
    return prop.rho_d4 * prop.kt_0 * an * n, prop.rho_d5 * prop.kq_0 * an * n


@njit(cache=True, error_model="numpy", inline="always")
def fin_forces(fin, delta, u2):
    """(lift N, drag N) of a fin plane at angle ``delta`` (rad) in the squared flow speed
    ``u2`` (m^2/s^2) (PVS remus100.dynamics): lift -1/2 rho u2 A CL_delta delta along the
    plane's normal axis (y for the rudder, z for the stern plane), drag
    -1/2 rho u2 A CL_delta delta^2 along x (PUBLISHED: CL_delta as the drag coefficient
    of delta^2). Sign: a positive rudder pushes the tail to port (bow to starboard, N > 0);
    a positive stern plane pushes it up (nose down, M < 0)."""
    q = fin.half_rho_a_cl * u2
    return -q * delta, -q * delta * delta


@njit(cache=True, error_model="numpy")
def torpedo_rhs(tp, x, applied, tau_e, cur, dx, tau_act):
    """Right-hand side of the torpedo plant (module docstring): dx[0:12], and the
    actuators' generalized force (fins and propeller, N and N m, body axes at the CO)
    into ``tau_act[0:7]``: the six forces and moments, then the propeller's roll torque
    alone (N m).

    tp: :class:`TorpedoParams`; x: the state (eta, nu in x[0:12]); applied: (delta_r rad,
    delta_s rad, n rpm) as the actuators deliver them (:func:`auvpf.actuators.fins.fin_lags`);
    tau_e: 6 disturbance forces and moments (N, N m); cur: 9 entries, V_c (NED, m/s),
    dV_c/dt|z (m/s^2), dV_c/dz (1/s)."""
    cf, sf = math.cos(x[3]), math.sin(x[3])
    ct, st = math.cos(x[4]), math.sin(x[4])
    cp, sp = math.cos(x[5]), math.sin(x[5])
    R = j1_trig(cf, sf, ct, st, cp, sp)
    _kinematics(x, cf, sf, ct, st, R, dx)  # Fossen 2021 ch. 2 (zyx Euler angles), on nu
    _kinetics(tp, x, (cf, sf, ct, st, cp, sp), R, applied, tau_e, cur, dx, tau_act)


@njit(cache=True, error_model="numpy", inline="always")
def _actuator_forces(tp, applied, speed, ur2, vr, wr, tau_act):
    """The fins' and the propeller's generalized force into tau_act[0:7] (module
    docstring of :func:`torpedo_rhs`); ``speed`` the U of the advance speed (m/s)."""
    fr, fs, pr = tp.rudder, tp.stern, tp.prop
    d_r, d_s, n = applied
    x_prop, k_prop = propeller_force(pr, n, pr.wake_factor * speed)
    # fins: rudder in the horizontal-plane flow U_rh^2 = u_r^2 + v_r^2, stern plane in
    # the vertical-plane flow U_rv^2 = u_r^2 + w_r^2; force at the fin, moment r x F
    y_r, x_r = fin_forces(fr, d_r, ur2 + vr * vr)
    z_s, x_s = fin_forces(fs, d_s, ur2 + wr * wr)
    tau_act[0] = pr.thrust_factor * x_prop + x_r + x_s
    tau_act[1] = y_r
    tau_act[2] = z_s
    # rudder F = (x_r, y_r, 0) at (x, y, z): r x F = (-z y_r, z x_r, x y_r - y x_r);
    # stern plane F = (x_s, 0, z_s): r x F = (y z_s, z x_s - x z_s, -y x_s)
    tau_act[6] = pr.roll_factor * k_prop
    tau_act[3] = tau_act[6] - fr.z * y_r + fs.y * z_s
    tau_act[4] = fr.z * x_r + fs.z * x_s - fs.x * z_s
    tau_act[5] = fr.x * y_r - fr.y * x_r - fs.y * x_s


@njit(cache=True, error_model="numpy", inline="always")
def _kinetics(tp, x, trig, R, applied, tau_e, cur, dx, tau_act):
    """nu' of :func:`torpedo_rhs` into dx[6:12]; trig = cos, sin of phi, theta, psi."""
    mass, hy, rs, ch = tp.mass, tp.hydro, tp.rest, tp.choices
    cf, sf, ct, st, cp, sp = trig
    u, v, w, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    # relative velocity nu_r = nu - nu_c (irrotational current: p, q, r unchanged)
    nuc, dnuc = relative_velocity(ch, cur, R, cp, sp, p, q, r, dx[2])
    ur, vr, wr = u - nuc[0], v - nuc[1], w - nuc[2]
    ur2 = ur * ur
    u_r = math.sqrt(ur2 + vr * vr + wr * wr)  # m/s, relative speed U_r
    # propeller: Va = (1 - w) U, U over ground (PUBLISHED) or through the water
    speed = u_r if ch.advance_water == 1 else math.sqrt(u * u + v * v + w * w)
    _actuator_forces(tp, applied, speed, ur2, vr, wr, tau_act)

    # hull lift and drag against the angle of attack alpha = atan2(w_r, u_r)
    # (PVS gnc.forceLiftDrag, Beard & McLain 2012): CL = CL_alpha alpha,
    # CD = CD_0 + CL^2/(pi e AR); flow axes to body axes; no moment (PUBLISHED)
    alpha = math.atan2(wr, ur)
    cl = hy.cl_alpha * alpha
    cd = hy.cd_0 + hy.k_induced * cl * cl
    qs = hy.half_rho_s * u_r * u_r
    h = math.sqrt(ur2 + wr * wr)  # cos alpha = u_r / h, sin alpha = w_r / h
    ca, sa = (ur / h, wr / h) if h > 0.0 else (1.0, 0.0)
    f_drag, f_lift = qs * cd, qs * cl
    x_ld = -ca * f_drag + sa * f_lift
    z_ld = -sa * f_drag - ca * f_lift

    # cross-flow drag by strips (PVS gnc.crossFlowDrag; Hoerner's Cd_2D): at station x_k,
    # Y_k = -1/2 rho T Cd |v_r + x_k r|(v_r + x_k r) w_k, N_k = x_k Y_k; option: heave and
    # pitch with the local w_r - x_k q, Z_k likewise and M_k = -x_k Z_k
    y_cf, n_cf, z_cf, m_cf = 0.0, 0.0, 0.0, 0.0
    cfw = hy.cf_coef * hy.cf_w
    for k in range(hy.cf_n):
        xk = hy.cf_x0 + k * hy.cf_dx
        vl = vr + xk * r
        f = -cfw * abs(vl) * vl
        y_cf += f
        n_cf += xk * f
    if ch.crossflow_vertical == 1:
        for k in range(hy.cf_n):
            xk = hy.cf_x0 + k * hy.cf_dx
            wl = wr - xk * q
            f = -cfw * abs(wl) * wl
            z_cf += f
            m_cf -= xk * f

    # Coriolis-centripetal terms by Kirchhoff's equations (Fossen 2021, Theorem 3.2): with
    # (a1, a2) = M nu_r, C(nu_r) nu_r = (w x a1, v_r x a1 + w x a2),
    # w = (p, q, r). Rigid body on nu_r: exact for an irrotational current constant in
    # NED (Fossen 2021, the chapter on ocean currents; both parametrisations give the same vector C_RB nu_r).
    a = _mv6(mass.m_rb, ur, vr, wr, p, q, r)
    c_rb = (q * a[2] - r * a[1], r * a[0] - p * a[2], p * a[1] - q * a[0],
            vr * a[2] - wr * a[1] + q * a[5] - r * a[4],
            wr * a[0] - ur * a[2] + r * a[3] - p * a[5],
            ur * a[1] - vr * a[0] + p * a[4] - q * a[3])  # fmt: skip
    b = _mv6(mass.m_a, ur, vr, wr, p, q, r)
    w2 = (q * b[5] - r * b[4], r * b[3] - p * b[5], p * b[4] - q * b[3])  # w x a2
    if ch.munk_full == 1:
        c_a = (q * b[2] - r * b[1], r * b[0] - p * b[2], p * b[1] - q * b[0],
               vr * b[2] - wr * b[1] + w2[0], wr * b[0] - ur * b[2] + w2[1], ur * b[1] - vr * b[0] + w2[2])  # fmt: skip
    else:
        # PUBLISHED: C_A(5,1), C_A(1,5), C_A(5,3), C_A(3,5), C_A(6,1), C_A(1,6), C_A(6,2),
        # C_A(2,6) set to zero (1-based; PVS remus100.dynamics, "can destabilize the model
        # if quadratic rotational damping is missing"): what remains of
        # [[0, -S(a1)], [-S(a1), -S(a2)]] nu_r is
        c_a = (0.0, -p * b[2], p * b[1], vr * b[2] - wr * b[1] + w2[0], w2[1], w2[2])

    # linear damping, surge and sway faded with the relative speed (PUBLISHED exp(-3 U_r))
    fade = math.exp(-hy.fade * u_r)
    dmp = (hy.d11 * fade * ur, hy.d22 * fade * vr, hy.d33 * wr, hy.d44 * p, hy.d55 * q, hy.d66 * r)

    # restoring forces g(eta) (Fossen 2021 ch. 4)
    wb = rs.w_minus_b
    g = (wb * st, -wb * ct * sf, -wb * ct * cf, -rs.yw * ct * cf + rs.zw * ct * sf, rs.zw * st + rs.xw * ct * cf,
         -rs.xw * ct * sf - rs.yw * st)  # fmt: skip

    f0 = tau_act[0] + x_ld - c_rb[0] - c_a[0] - dmp[0] - g[0] + tau_e[0]
    f1 = tau_act[1] + y_cf - c_rb[1] - c_a[1] - dmp[1] - g[1] + tau_e[1]
    f2 = tau_act[2] + z_ld + z_cf - c_rb[2] - c_a[2] - dmp[2] - g[2] + tau_e[2]
    f3 = tau_act[3] - c_rb[3] - c_a[3] - dmp[3] - g[3] + tau_e[3]
    f4 = tau_act[4] + m_cf - c_rb[4] - c_a[4] - dmp[4] - g[4] + tau_e[4]
    f5 = tau_act[5] + n_cf - c_rb[5] - c_a[5] - dmp[5] - g[5] + tau_e[5]
    acc = _mv6(mass.m_inv, f0, f1, f2, f3, f4, f5)  # nu_r' = M^-1 (...)
    dx[6] = acc[0] + dnuc[0]
    dx[7] = acc[1] + dnuc[1]
    dx[8] = acc[2] + dnuc[2]
    dx[9] = acc[3]
    dx[10] = acc[4]
    dx[11] = acc[5]
