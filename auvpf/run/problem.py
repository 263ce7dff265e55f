"""The one conversion from a validated :class:`auvpf.config.Mission` to the records and
arrays of the compiled core (:func:`build_problem`)."""

from __future__ import annotations

import math

import numpy as np

from auvpf.actuators import ACT_IDEAL, ACT_LIMITED
from auvpf.actuators.limited import N_ACT_STATES, NO_ACTUATORS, TURN_SPEED_FRACTION, ActuatorModel
from auvpf.config import AXES, Mission
from auvpf.config.actuators import RATE_ONLY_LAG
from auvpf.controllers import CONTROLLERS
from auvpf.controllers.interface import FOLLOW
from auvpf.controllers.speed import S_CHAPTER, S_CONE, SpeedLaw
from auvpf.core.guards import (
    AE_STAR,
    DE_STAR,
    GUARD_MARGIN,
    RATE_LIMIT,
    SPEED_LIMIT,
    Guards,
)
from auvpf.core.output import (
    NWPK,
    STEADY_FRACTION,
    W_S,
    W_X,
    W_Z,
)
from auvpf.core.records import Environment, Kinds, Problem
from auvpf.environment import ENV_CURRENT, ENV_SINUSOIDS
from auvpf.environment.currents import pack_current
from auvpf.plants import PLANT_DIAGONAL
from auvpf.plants.diagonal import pack_vehicle
from auvpf.sensing.model import NO_SENSING, sensor_model

__all__ = ["steady_from", "actuator_model", "build_problem"]


def steady_from(mission: Mission) -> float:
    """The start of the steady window, s: t0 + (1 - STEADY_FRACTION) duration with t0 = 0,
    the last 40 % of the requested duration (``steady.from_t`` of the summary)."""
    return (1.0 - STEADY_FRACTION) * mission.simulation.duration


def _three(values) -> tuple[float, float, float]:
    a, b, c = (float(v) for v in values)
    return a, b, c


def actuator_model(mission: Mission, n_x: int) -> ActuatorModel:
    """The record of the ``actuators`` key (:mod:`auvpf.actuators`), for a closed-loop
    state of n_x entries before the actuators' own: the actuator states x[n_x : n_x + 4]
    when any input has a rate limit or a lag, then the anti-windup filter states when the
    anti-windup is on and any input is limited; NO_ACTUATORS without the key."""
    acts = mission.actuators
    if acts is None:
        return NO_ACTUATORS
    offset = n_x if acts.dynamic else -1
    limited = any(a.rate is not None or math.isfinite(a.upper) or math.isfinite(a.lower) for a in acts.inputs())
    freeze = acts.anti_windup == "freeze" and limited
    aw_offset = n_x + (N_ACT_STATES if acts.dynamic else 0) if freeze else -1
    ins = acts.inputs()
    u_ref = float(acts.scale_with_speed or 0.0)

    def four(f):
        a, b, c, d = (float(f(i, a)) for i, a in enumerate(ins))
        return a, b, c, d

    def inv_tc(a):
        tc = a.time_constant if a.time_constant is not None else (RATE_ONLY_LAG if a.rate is not None else None)
        return 0.0 if tc is None else 1.0 / tc

    # only finite moment limits scale with speed (an unlimited input stays unlimited)
    scaled = four(lambda i, a: i > 0 and u_ref > 0.0 and math.isfinite(a.upper) and math.isfinite(a.lower))
    return ActuatorModel(
        hi=four(lambda i, a: a.upper), lo=four(lambda i, a: a.lower),
        rate=four(lambda i, a: math.inf if a.rate is None else a.rate), inv_tc=four(lambda i, a: inv_tc(a)),
        scaled=scaled, u_ref=u_ref, offset=int(offset), anti_windup=int(freeze), aw_offset=int(aw_offset),
    )  # fmt: skip


def build_problem(mission: Mission) -> Problem:
    """The one conversion from validated models to records and packed arrays.

    The path and speed law come from :func:`auvpf.run.missions.mission_path`, the
    controller's states and constants from its kind's setup
    (:class:`auvpf.controllers.ControllerKind`). With ``initial.s: auto`` the returned x0
    holds s = 0 and phase0 = FOLLOW; call :func:`auvpf.run.feasibility.prepare` (as
    :func:`auvpf.run.simulate.run` does) to choose s(t0) and the phase. A mission with
    values to derive (``auto``, or the bound of a current) is first derived
    (:func:`auvpf.run.currents.derive`); pass the derived mission on to ``prepare``."""
    from auvpf.run.currents import derive

    mission, _ = derive(mission)  # every 'auto' in numbers (the same mission when there is none)
    kind = CONTROLLERS[mission.controller]
    mp, speed = _path_and_speed(mission)
    cs = kind.make_setup(mission, speed, mp.kind, mp.prm)
    x0, env, timing, wpk, act = _common(mission, mp, cs.states)
    return Problem(
        x0=x0, vp=pack_vehicle(mission.vehicle), speed=speed, pkind=mp.kind, pprm=mp.prm, env=env,
        kinds=_kinds(mission), guards=_guards(mission, mp, act, kind.chapter), t0=0.0, nominal=cs.nominal,
        phase0=FOLLOW, steady_from=steady_from(mission), wpk=wpk,
        current=pack_current(mission.current, 0.0, timing["t_end"]), act=act, state_names=cs.names,
        state_bound=cs.bound, sensor=NO_SENSING if mission.sensing is None else sensor_model(mission.sensing),
        **cs.fields, **timing,
    )  # fmt: skip


def _guards(mission: Mission, mp, act, chapter: bool) -> Guards:
    """The run-time guards and the start rule: with the chapter's region of definition
    (``chapter``: d_e >= d_e*, a_e >= a_e* (13.40), |gamma|, |gamma_i| away from pi/2
    (13.40, 13.45), the start of section 13.5 with its cone, a_e^0 and, on a waypoint
    route, the turn back after a sharp corner), or only the guards that hold for every
    controller (finite values, speed, rate, |theta| near pi/2)."""
    end = _end_guard(mission, mp)
    if not chapter:
        return Guards(-math.inf, -math.inf, GUARD_MARGIN, 0.0, 0.0, 0.0, SPEED_LIMIT, RATE_LIMIT, chapter=False,
                      **end)  # fmt: skip
    ini = mission.initial
    back = mission.waypoints.turn_angle if mission.kind == "waypoints" else 0.0
    return Guards(DE_STAR, AE_STAR, GUARD_MARGIN, float(ini.cone_half_angle), float(ini.a_e_min), float(back),
                  SPEED_LIMIT, RATE_LIMIT, TURN_SPEED_FRACTION * act.u_ref, **end)  # fmt: skip


def _end_guard(mission: Mission, mp) -> dict:
    """The Guards fields of ``waypoints.end_within`` (ARRIVED): the run ends when the
    vehicle is within end_within of the last waypoint once s has passed the second to
    last one (so that a route coming back near its end earlier does not stop it)."""
    if mission.kind != "waypoints" or mission.waypoints.end_within is None:
        return {}
    ex, ey, ez = mp.end_point
    return {"end_radius": float(mission.waypoints.end_within), "end_s": float(mp.s_waypoints[-2]),
            "end_x": float(ex), "end_y": float(ey), "end_z": float(ez)}  # fmt: skip


def _kinds(mission: Mission) -> Kinds:
    """The kind of each part for the mission, as the codes of the parts' registries."""
    return Kinds(
        plant=PLANT_DIAGONAL,
        environment=ENV_SINUSOIDS if mission.current is None else ENV_CURRENT,
        actuators=ACT_IDEAL if mission.actuators is None else ACT_LIMITED,
        controller=CONTROLLERS.code(mission.controller),
    )


def _path_and_speed(mission: Mission):
    """The mission's path (:func:`auvpf.run.missions.mission_path`) and the speed law record."""
    from auvpf.run.missions import mission_path

    sp = mission.speed
    mp = mission_path(mission)
    chi3 = float(sp.chi3) if sp.law == "13.44" else 0.0
    cone = mission.s_law == "cone" and CONTROLLERS[mission.controller].chapter
    lam_in, lam_out = sp.angles
    speed = SpeedLaw(kind=int(mp.u0_kind), u0_star=float(sp.u0_star), chi1=float(sp.chi1), chi2=float(sp.chi2),
                     chi3=chi3, p_p=_three(mp.end_point), s_end=float(mp.s_end),
                     s_law=S_CONE if cone else S_CHAPTER, cone_in=math.cos(lam_in) if cone else 1.0,
                     cone_out=math.cos(lam_out) if cone else 0.0)  # fmt: skip
    return mp, speed


def _common(mission: Mission, mp, states: np.ndarray):
    """What both controllers' problems share: x0 (the controller's states after s), the
    environment record, the integration timing and the waypoint array."""
    axes = mission.disturbance_axes()
    k = max(1, max(len(axes[a].sinusoids) for a in AXES))
    db = np.zeros(6)
    da, dw, dph = np.zeros((6, k)), np.zeros((6, k)), np.zeros((6, k))
    for i, a in enumerate(AXES):
        db[i] = axes[a].bias
        for j, sn in enumerate(axes[a].sinusoids):
            da[i, j], dw[i, j], dph[i, j] = sn.amplitude, sn.frequency, sn.phase
    ini = mission.initial
    s0 = mp.s0 if mp.s0 is not None else (0.0 if ini.s == "auto" else float(ini.s))
    x0 = np.concatenate([ini.position, ini.attitude, ini.velocity, [s0], states]).astype(np.float64)
    act = actuator_model(mission, x0.shape[0])
    # the actuator states and the anti-windup filter, set by feasibility.prepare
    n_act = (N_ACT_STATES if act.offset >= 0 else 0) + (N_ACT_STATES if act.aw_offset >= 0 else 0)
    x0 = np.concatenate([x0, np.zeros(n_act)])
    sim = mission.simulation
    wpk = np.zeros((0, NWPK))
    if mission.kind == "waypoints":
        pts = np.asarray(mission.waypoints.points, dtype=np.float64)
        wpk = np.zeros((pts.shape[0], NWPK))
        wpk[:, W_X : W_Z + 1] = pts
        wpk[:, W_S] = mp.s_waypoints
    if sim.method != "rk4":
        timing = dict(
            dt=sim.first_step, n_steps=sim.n_outputs, every=1, method=sim.method, out_dt=sim.output_step,
            t_end=sim.duration, rtol=float(sim.rtol), atol=float(sim.atol), min_step=float(sim.min_step),
            max_steps=int(sim.max_steps),
        )  # fmt: skip
    else:
        timing = dict(dt=sim.step, n_steps=sim.n_steps, every=sim.every, out_dt=sim.output_step,
                      t_end=sim.n_steps * sim.step)  # fmt: skip
    return x0, Environment(db, da, dw, dph, np.asarray(mp.calm, dtype=np.float64)), timing, wpk, act
