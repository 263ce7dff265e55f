"""What a current asks of a mission, derived rather than set by hand (docs/controller.md
sections 8.4 and 8.5): the envelope of the currents it is designed for
(:func:`envelope_of`), the equivalent disturbance that a current adds to the controller's
model of (13.1) (:func:`equivalent_disturbance`) and its bound over the envelope
(:func:`current_bounds`, ``disturbance.assumed_bound: auto``), the crab start
(:func:`crab_start`, ``initial.attitude/velocity: auto``), and :func:`derive`, which
returns the mission with every such ``auto`` in numbers."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from auvpf.config import AXES, ConfigError, Mission
from auvpf.environment.currents import current_at, pack_current
from auvpf.paths.geometry import CHAIN, HELIX, LINE, path_eval
from auvpf.plants.kinematics import j1

__all__ = [
    "Envelope",
    "AssumedSet",
    "THETA_MAX",
    "R_MIN",
    "envelope_of",
    "assumed_set",
    "equivalent_disturbance",
    "current_bounds",
    "crab_start",
    "current_at_start",
    "derive",
    "format_derived",
]

THETA_MAX = 0.2
"""rad: the largest |theta| and |phi| of the set over which the bound holds (the vehicle's
attitude tilts the horizontal current into w_c and the vertical one into u_c, v_c)."""

R_MIN = 0.02
"""rad/s: the smallest yaw rate of the set (a straight path still turns in transients)."""


class Envelope(NamedTuple):
    """The currents a mission is designed for: horizontal speed <= speed, |vertical part| <=
    vertical (m/s), flowing toward a direction in sector (rad, clockwise from sector[0] to
    sector[1]; None: every direction); source says where it comes from."""

    speed: float
    vertical: float
    sector: tuple[float, float] | None
    source: str


class AssumedSet(NamedTuple):
    """The set of the vehicle's motion over which the bound is taken: |u_r| <= U, |v_r| <= V_r,
    |w_r| <= W_r (m/s, through the water), |p|, |q|, |r| <= P, Q, R (rad/s), |theta| <= theta,
    |phi| <= phi (rad)."""

    U: float
    V_r: float
    W_r: float
    P: float
    Q: float
    R: float
    theta: float
    phi: float


def _profile_max(spec) -> float:
    """The largest factor of the current's depth profile (1 without one)."""
    if spec.depth_profile is None:
        return 1.0
    return max(float(f) for _, f in spec.depth_profile)


def envelope_of(mission: Mission) -> Envelope | None:
    """``current.envelope`` if given, else the mission's own current: a constant one its
    horizontal speed and vertical part times the largest depth factor; a Gauss-Markov one its
    largest speed times the depth factor, with the vertical part of its steepest elevation.
    None in still water."""
    spec = mission.current
    if spec is None:
        return None
    if spec.envelope is not None:
        ev = spec.envelope
        sector = None if ev.directions is None else (float(ev.directions[0]), float(ev.directions[1]))
        return Envelope(float(ev.speed), float(ev.vertical), sector, "current.envelope")
    f = _profile_max(spec)
    if spec.model == "constant":
        n, e, d = (float(v) for v in spec.velocity)
        return Envelope(f * math.hypot(n, e), f * abs(d), None, "the mission's current")
    top = f * float(spec.speed.limits[1])
    el = 0.0 if spec.elevation is None else max(abs(float(a)) for a in spec.elevation.limits)
    return Envelope(top, top * math.sin(el), None, "the mission's current (its speed limit)")


def _curvature(mission: Mission) -> float:
    """The largest horizontal curvature of the mission's path, 1/m: a helix 1/radius, a
    waypoint route with corners 1/waypoints.radius, a line or the parking approach 0."""
    if mission.kind == "waypoints":
        return 1.0 / float(mission.waypoints.radius)
    if mission.kind == "path_following" and mission.path.type == "helix":
        return 1.0 / float(mission.path.radius)
    return 0.0


def cruise_speed(mission: Mission) -> float:
    """The speed through the water a start with ``initial.velocity: auto`` cruises at, m/s:
    |u0*| of the mission's speed law."""
    return abs(float(mission.speed.u0_star))


def assumed_set(mission: Mission) -> AssumedSet:
    """The motion over which the derived bound holds (docs/controller.md section 8.4): U =
    |u0*|, the speed through the water the virtual vessel asks for; R = max(2 U kappa_max,
    R_MIN), kappa_max the path's largest horizontal curvature (:func:`_curvature`); P = Q =
    R/2; V_r = m11 U R/d22 and W_r = m11 U Q/d33, the steady sideslip of the sway and heave
    rows of (13.7) at those rates; theta = phi = THETA_MAX."""
    nv = mission.nominal
    big_u = abs(float(mission.speed.u0_star))
    r = max(2.0 * big_u * _curvature(mission), R_MIN)
    q = 0.5 * r
    return AssumedSet(big_u, nv.m11 * big_u * r / nv.d22, nv.m11 * big_u * q / nv.d33, 0.5 * r, q, r,
                      THETA_MAX, THETA_MAX)  # fmt: skip


def _damping(d1: float, d2: float, d3: float, a: float) -> float:
    return (d1 + d2 * abs(a) + d3 * a * a) * a


def equivalent_disturbance(vehicle, nu, nu_c) -> np.ndarray:
    """The equivalent disturbance (6,), N and N m, that a constant current adds to the
    controller's model M nu' = -C(nu) nu - D(nu) nu - g + tau + tau_eq of (13.1) on the
    velocity over the ground nu, when the plant runs (13.1) on nu_r = nu - nu_c
    (docs/controller.md section 8.4): tau_eq = f(nu_r) - f(nu) + M nu_c', nu_c' = -omega x
    nu_c. ``nu``: (u, v, w, p, q, r) over the ground; ``nu_c``: R^T V_c (3,), m/s."""
    g = lambda k: float(getattr(vehicle, k))  # noqa: E731
    m11, m22, m33 = g("m11"), g("m22"), g("m33")
    u, v, w, p, q, r = (float(a) for a in nu)
    uc, vc, wc = (float(a) for a in nu_c)
    ur, vr, wr = u - uc, v - vc, w - wc
    du = _damping(g("d11"), g("d_u2"), g("d_u3"), u) - _damping(g("d11"), g("d_u2"), g("d_u3"), ur)
    dv = _damping(g("d22"), g("d_v2"), g("d_v3"), v) - _damping(g("d22"), g("d_v2"), g("d_v3"), vr)
    dw = _damping(g("d33"), g("d_w2"), g("d_w3"), w) - _damping(g("d33"), g("d_w2"), g("d_w3"), wr)
    return np.array([
        (m11 - m22) * r * vc + (m33 - m11) * q * wc + du,
        (m11 - m22) * r * uc + (m22 - m33) * p * wc + dv,
        (m33 - m11) * q * uc + (m22 - m33) * p * vc + dw,
        (m22 - m33) * (vr * wr - v * w),
        (m33 - m11) * (ur * wr - u * w),
        (m11 - m22) * (ur * vr - u * v),
    ])  # fmt: skip


def _grow(d1: float, d2: float, d3: float, a: float, c: float) -> float:
    """max |D(x + y) - D(x)| over |x| <= a, |y| <= c, D(x) = (d1 + d2 |x| + d3 x^2) x with
    d1, d2, d3 >= 0 (odd, increasing, convex for x >= 0): D(a + c) - D(a)."""
    return _damping(d1, d2, d3, a + c) - _damping(d1, d2, d3, a)


def _heading_factors(mission: Mission, env: Envelope, aset: AssumedSet) -> tuple[float, float, str]:
    """(c_u, c_v): the largest |cos| and |sin| of the angle between the current's direction
    and the vehicle's heading, and what they assume. Every heading of a helix or of a route
    with turns (1, 1); with a direction sector, on a line or the parking approach, over the
    headings within asin(V/U) + 2 THETA_MAX of the path's azimuth (the crab and a margin)."""
    if env.sector is None or mission.kind == "waypoints" or (mission.kind == "path_following"
                                                               and mission.path.type == "helix"):  # fmt: skip
        why = "every direction" if env.sector is None else "a path of every heading: the sector does not tighten"
        return 1.0, 1.0, why
    from auvpf.run.missions import mission_path

    mp = mission_path(mission)
    t = np.asarray(path_eval(mp.kind, mp.prm, 0.0)[3:6])
    azimuth = math.atan2(t[1], t[0])
    spread = math.asin(min(1.0, env.speed / max(aset.U, 1e-9))) + 2.0 * THETA_MAX
    lo, hi = env.sector
    width = (hi - lo) % (2.0 * math.pi)
    beta = lo + np.linspace(0.0, width, 91)[:, None]
    psi = azimuth + np.linspace(-spread, spread, 91)[None, :]
    a = beta - psi
    return (float(np.abs(np.cos(a)).max()), float(np.abs(np.sin(a)).max()),
            f"the sector against headings within {spread:.3g} rad of the path's azimuth {azimuth:.4g} rad")  # fmt: skip


def current_bounds(vehicle, env: Envelope, aset: AssumedSet, c_u: float = 1.0, c_v: float = 1.0) -> tuple[list, dict]:
    """The bound of each axis of :func:`equivalent_disturbance` (N, N m) over every current of
    the envelope ``env`` and every motion of the set ``aset`` (docs/controller.md section
    8.4), and its terms by name. The body components of the current are bounded by
    |u_c| <= U_c = V c_u + W sin(theta), |v_c| <= V_c = V min(1, c_v + sin(theta) sin(phi)) +
    W sin(phi), |w_c| <= W_c = V (sin(theta) + sin(phi)) + W; |u_c v_c| <= min(U_c V_c,
    (V^2 + W^2)/2). Returns (six bounds, {axis: {term: value}})."""
    g = lambda k: float(getattr(vehicle, k))  # noqa: E731
    m11, m22, m33 = g("m11"), g("m22"), g("m33")
    V, W = env.speed, env.vertical
    st, sp = math.sin(aset.theta), math.sin(aset.phi)
    uc = V * c_u + W * st
    vc = V * min(1.0, c_v + st * sp) + W * sp
    wc = V * (st + sp) + W
    ucvc = min(uc * vc, 0.5 * (V * V + W * W))
    big_u, vr, wr, p, q, r = aset.U, aset.V_r, aset.W_r, aset.P, aset.Q, aset.R
    terms = {
        "u": {"Coriolis |m11 - m22| R |v_c|": abs(m11 - m22) * r * vc,
              "Coriolis |m33 - m11| Q |w_c|": abs(m33 - m11) * q * wc,
              "damping D_u(U + |u_c|) - D_u(U)": _grow(g("d11"), g("d_u2"), g("d_u3"), big_u, uc)},
        "v": {"Coriolis |m11 - m22| R |u_c|": abs(m11 - m22) * r * uc,
              "Coriolis |m22 - m33| P |w_c|": abs(m22 - m33) * p * wc,
              "damping D_v(V_r + |v_c|) - D_v(V_r)": _grow(g("d22"), g("d_v2"), g("d_v3"), vr, vc)},
        "w": {"Coriolis |m33 - m11| Q |u_c|": abs(m33 - m11) * q * uc,
              "Coriolis |m22 - m33| P |v_c|": abs(m22 - m33) * p * vc,
              "damping D_w(W_r + |w_c|) - D_w(W_r)": _grow(g("d33"), g("d_w2"), g("d_w3"), wr, wc)},
        "p": {"Munk |m22 - m33| (V_r |w_c| + W_r |v_c| + |v_c w_c|)": abs(m22 - m33) * (vr * wc + wr * vc + vc * wc)},
        "q": {"Munk |m33 - m11| (U |w_c| + W_r |u_c| + |u_c w_c|)": abs(m33 - m11) * (big_u * wc + wr * uc + uc * wc)},
        "r": {"Munk |m11 - m22| (U |v_c| + V_r |u_c| + |u_c v_c|)": abs(m11 - m22) * (big_u * vc + vr * uc + ucvc)},
    }  # fmt: skip
    return [sum(terms[a].values()) for a in AXES], terms


def current_at_start(mission: Mission) -> np.ndarray:
    """V_c(t0 = 0, z0), NED (m/s): the mission's current at the start's depth."""
    cur = pack_current(mission.current, 0.0, float(mission.simulation.duration))
    out = np.zeros(9)
    current_at(0.0, float(mission.initial.position[2]), cur, out)
    return out[0:3].copy()


def crab_start(vc, tangent, speed: float) -> tuple[float, float, tuple, float]:
    """The crab start at speed ``speed`` (m/s) through the water along the body axis on a path
    of unit tangent ``tangent`` (NED) in the current ``vc`` (NED, m/s): the pitch and heading
    (rad) at which the velocity over the ground points along the path, the body velocity over
    the ground (u, v, w) (m/s, phi = 0) and the ground speed k (m/s). Solves U e_b + V_c =
    k t, k > 0: k = t.V_c + sqrt(U^2 - |V_c|^2 + (t.V_c)^2), e_b = (k t - V_c)/U. ValueError
    when the current across the path exceeds U (no crab holds it) or k <= 0 (no headway)."""
    c = np.asarray(vc, dtype=float)
    t = np.asarray(tangent, dtype=float)
    t = t / np.linalg.norm(t)
    tc = float(t @ c)
    disc = speed * speed - float(c @ c) + tc * tc
    if disc < 0.0:
        cross = math.sqrt(max(float(c @ c) - tc * tc, 0.0))
        raise ValueError(f"the current across the path, {cross:.3g} m/s, exceeds the speed through the water "
                         f"{speed:.3g} m/s: no crab angle holds the path")  # fmt: skip
    k = tc + math.sqrt(disc)
    if k <= 0.0:
        raise ValueError(f"the current against the path, {-tc:.3g} m/s, leaves no headway at {speed:.3g} m/s "
                         "through the water")  # fmt: skip
    eb = (k * t - c) / speed
    psi = math.atan2(eb[1], eb[0])
    theta = math.atan2(-eb[2], math.hypot(eb[0], eb[1]))
    rm = np.asarray(j1(0.0, theta, psi)).reshape(3, 3)
    nu = rm.T @ (k * t)
    return theta, psi, (float(nu[0]), float(nu[1]), float(nu[2])), k


def _start_tangent(mission: Mission) -> tuple[np.ndarray, float]:
    """The unit tangent (NED) in the direction of travel at the path point nearest the
    start, and that point's s."""
    from auvpf.run.feasibility import nearest_s
    from auvpf.run.missions import mission_path

    mp = mission_path(mission)
    pos = np.asarray(mission.initial.position, dtype=float)
    s = nearest_s(mission, pos)
    if mp.kind == CHAIN:
        s = min(max(s, 0.0), float(mp.s_end))
    t = np.asarray(path_eval(mp.kind, mp.prm, s)[3:6], dtype=float)
    sign = -1.0 if mp.kind in (HELIX, LINE) and mission.kind == "path_following" and mission.speed.u0_star < 0 else 1.0
    return sign * t / np.linalg.norm(t), s


def _derive_start(mission: Mission, info: dict) -> dict:
    """The numbers of ``initial.attitude/velocity: auto`` (docs/controller.md section 8.5)."""
    ini = mission.initial
    speed = cruise_speed(mission)
    vc = current_at_start(mission) if mission.current is not None else np.zeros(3)
    if ini.attitude == "auto":
        t, s = _start_tangent(mission)
        try:
            theta, psi, nu, k = crab_start(vc, t, speed)
        except ValueError as exc:
            raise ConfigError([f"initial.attitude: auto: {exc} (expected a larger speed.u0_star, or a "
                               "weaker current)"]) from None  # fmt: skip
        att = [0.0, theta, psi]
        vel = [*nu, 0.0, 0.0, 0.0]
        info["start"] = {"attitude": att, "velocity": vel, "speed_through_water": speed, "ground_speed": k,
                         "path_s": s, "current": [float(a) for a in vc], "how": "crab start (auto)"}  # fmt: skip
    else:
        att = list(ini.attitude)
        rm = np.asarray(j1(*att)).reshape(3, 3)
        vel = [*(np.array([speed, 0.0, 0.0]) + rm.T @ vc).tolist(), 0.0, 0.0, 0.0]
        how = "cruising through the water (velocity: auto)"
        info["start"] = {"attitude": att, "velocity": vel, "speed_through_water": speed,
                         "current": [float(a) for a in vc], "how": how}  # fmt: skip
    return {"initial": ini.model_copy(update={"attitude": att, "velocity": vel})}


def _derive_bound(mission: Mission, env: Envelope | None, info: dict) -> dict:
    """``disturbance.assumed_bound: auto``: the applied disturbance's bound plus the current's."""
    base = mission.applied_bound()
    entry: dict = {"applied": base}
    if env is None:
        total = base
        entry["current"] = None
    else:
        aset = assumed_set(mission)
        c_u, c_v, why = _heading_factors(mission, env, aset)
        bounds, terms = current_bounds(mission.nominal, env, aset, c_u, c_v)
        total = [a + b for a, b in zip(base, bounds, strict=True)]
        entry["current"] = {"envelope": {"speed": env.speed, "vertical": env.vertical,
                                         "directions": None if env.sector is None else list(env.sector),
                                         "source": env.source, "headings": why},
                            "set": aset._asdict(), "bounds": bounds, "terms": terms}  # fmt: skip
    entry["assumed_bound"] = total
    info["disturbance"] = entry
    return {"disturbance": mission.disturbance.model_copy(update={"assumed_bound": total})}


def derive(mission: Mission) -> tuple[Mission, dict]:
    """The mission with every derived value in numbers, and what each came from:

    * ``initial.attitude/velocity: auto``: the crab start (:func:`crab_start`), or cruising
      through the water at the given attitude;
    * ``disturbance.assumed_bound: auto`` (the default in a current): the applied
      disturbance's bound plus :func:`current_bounds` over :func:`envelope_of`.

    A mission without any of these is returned as it is (the same object), with an empty
    dict. ConfigError when a derivation is impossible (no crab holds the path)."""
    info: dict = {}
    top: dict = {}
    if not mission.initial.derived:
        top.update(_derive_start(mission, info))
    if mission.bound_is_auto:
        top.update(_derive_bound(mission, envelope_of(mission), info))
    if not top:
        return mission, info
    return mission.model_copy(update=top), info


def format_derived(info: dict) -> str:
    """The derived values of :func:`derive` as ``auvpf check`` prints them: each axis's bound
    with the terms it comes from, the envelope and the set of the motion they assume, and
    the derived start. Empty when nothing was derived."""
    lines: list[str] = []
    dist = info.get("disturbance")
    if dist is not None:
        cur = dist["current"]
        if cur is None:
            lines.append("assumed_bound: auto: no current; the applied disturbance's bound")
        else:
            ev = cur["envelope"]
            lines.append(f"assumed_bound: auto, from {ev['source']}: horizontal speed <= {ev['speed']:.4g} m/s, "
                         f"vertical <= {ev['vertical']:.4g} m/s ({ev['headings']})")  # fmt: skip
            a = cur["set"]
            lines.append(f"  over the motion |u_r| <= {a['U']:.4g}, |v_r| <= {a['V_r']:.4g}, |w_r| <= {a['W_r']:.4g} "
                         f"m/s; |p| <= {a['P']:.4g}, |q| <= {a['Q']:.4g}, |r| <= {a['R']:.4g} rad/s; |theta| <= "
                         f"{a['theta']:.4g}, |phi| <= {a['phi']:.4g} rad (docs/controller.md section 8.4)")  # fmt: skip
        for i, ax in enumerate(AXES):
            unit = "N" if i < 3 else "N m"
            total = dist["assumed_bound"][i]
            parts = [f"applied {dist['applied'][i]:.4g}"]
            if cur is not None:
                parts += [f"{name} {v:.4g}" for name, v in cur["terms"][ax].items()]
            lines.append(f"  {ax}: {total:.4g} {unit} = " + " + ".join(parts))
    start = info.get("start")
    if start is not None:
        att = ", ".join(f"{v:.4g}" for v in start["attitude"])
        vel = ", ".join(f"{v:.4g}" for v in start["velocity"][0:3])
        lines.append(f"initial: {start['how']}: attitude ({att}) rad, velocity over the ground ({vel}) m/s, "
                     f"{start['speed_through_water']:.4g} m/s through the water")  # fmt: skip
    return "\n".join(lines)
