"""The compiled core: the closed loop (13.1), (13.43), (13.49), (13.60) and its explicit
Runge-Kutta integrators, compiled with numba (``@njit(cache=True)``).

Only kernels and the records they take live here; run orchestration (packing a
mission, the start rules of section 13.5, chunking, the result) lives above, in
:mod:`auvpf.run.simulate` and :mod:`auvpf.run.feasibility`.

Records (NamedTuples; numba passes them at no cost and keeps the cache):

* :class:`Model` - everything constant over a run: the vehicle
  (:class:`auvpf.plants.diagonal.VehicleParams`), the gains (:class:`auvpf.controllers.do_pan.control.Gains`),
  the speed law (:class:`auvpf.controllers.speed.SpeedLaw`), the path (kind and packed
  parameters), the projection bounds and widths (13.52), the environment
  (:class:`Environment`) and the ocean current (:class:`auvpf.environment.currents.Current`);
* :class:`Guards` - the run-time guards and the start rule of section 13.5;
* :class:`Work` - the per-evaluation outputs of :func:`closed_loop_rhs` (e, ed, F, G,
  aux, tau_e), read by name through :func:`auvpf.core.closed_loop.evaluate`;
* :class:`Stepper` - the integrator state (x, previous x, phase, t0 of path
  following, step size, counters) and its stage scratch;
* :class:`Output` - the saved rows and the running extremes.

The Runge-Kutta methods are data (Butcher tableaus, checked when built); one stage
helper (:func:`_stage`) serves both integrators and the PI step-size control is its own
function (:func:`_pi_step`).

Run-time guards (checked at every step on the accepted state, before stepping on):
the run stops with status "failed" when the state or an input is not finite, when
d_e < d_e* or a_e < a_e* (13.40), when |gamma1| or |gamma2| (13.40) or |gamma| (13.45)
comes within ``GUARD_MARGIN`` of pi/2, or when |theta| does (J2 singular, 13.2), or
when the body speed exceeds ``SPEED_LIMIT`` or the body rate ``RATE_LIMIT`` (a diverging
closed loop, stopped before its numbers overflow)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from auvpf.actuators import ACT_IDEAL
from auvpf.actuators.limited import (
    A_SAT,
    A_TAU,
    A_W,
    apply_actuators,
    aw_weights,
)
from auvpf.controllers import CTL_ALOS_PID, CTL_DO_PAN
from auvpf.controllers.alos_pid import alos_anti_windup, alos_control
from auvpf.controllers.do_pan.control import control
from auvpf.controllers.errors import CF as E_CF, CT as E_CT, RJ as E_RJ, SF as E_SF, ST as E_ST
from auvpf.controllers.interface import (
    AAE,
    AB,
    ACG,
    ADE,
    ADUDV,
    ADUDW,
    AF21,
    AF22,
    AG1,
    AG2,
    APD,
    ARD,
    ASD,
    ATP,
    ATQ,
    ATR,
    ATU,
    AU0,
    AUD,
    AUDK,
    AUT,
    AV2DK,
    AVT1,
    AVT3,
)
from auvpf.core.records import Problem, new_work
from auvpf.environment import ENV_CURRENT, ENV_SINUSOIDS
from auvpf.environment.currents import current_at
from auvpf.environment.disturbance import sinusoidal_disturbance
from auvpf.layout import X_S, X_TH
from auvpf.plants import PLANT_DIAGONAL
from auvpf.plants.diagonal import plant_rhs_current, plant_rhs_trig
from auvpf.plants.kinematics import body_current_velocity
from auvpf.sensing.hold import held_controller

__all__ = ["Evaluation", "evaluate", "closed_loop_rhs"]


@dataclass(frozen=True)
class Evaluation:
    """The closed loop evaluated once at (t, x), by name (:func:`evaluate`); the
    controller's outputs are read by the chapter's names (``rec.u_d``, ``rec.gamma1``)."""

    dx: np.ndarray  # (NX,) f(t, x)
    aux: np.ndarray  # (NAUX,) controller.A* layout, as named below
    e: np.ndarray  # (NE,) error coordinates (auvpf.controllers.errors)
    ed: np.ndarray  # (NED_,) their rates
    F: np.ndarray  # (3, N3) regressor F (13.58)
    G: np.ndarray  # (3, N4) regressor G (13.58)
    tau_e: np.ndarray  # (6,) disturbances (13.8)
    current: np.ndarray  # (NCUR,) V_c, dV_c/dt, dV_c/dz, NED (zeros without a current)
    act: np.ndarray | None = None  # (NACT,) applied inputs and saturation flags (actuators limited), else None

    def __iter__(self):  # (dx, aux, e), as evaluate returned before the named fields
        return iter((self.dx, self.aux, self.e))

    u0 = property(lambda s: float(s.aux[AU0]))  # m/s, speed of the virtual vessel (13.44)
    s_dot = property(lambda s: float(s.aux[ASD]))  # s' (13.43)
    u_d = property(lambda s: float(s.aux[AUD]))  # m/s, surge virtual control (13.42)
    u_tilde = property(lambda s: float(s.aux[AUT]))  # m/s, u - u_d (13.41)
    v2d = property(lambda s: s.aux[APD : ARD + 1].copy())  # rad/s, (p_d, q_d, r_d) (13.55)
    tau = property(
        lambda s: s.aux[ATU : ATR + 1].copy()
    )  # commanded (tau_u N, tau_p, tau_q, tau_r N m) (13.48), (13.59)
    tau_applied = property(
        lambda s: s.tau if s.act is None else s.act[A_TAU : A_TAU + 4].copy()
    )  # what acts on the plant
    saturated = property(lambda s: np.zeros(4, dtype=bool) if s.act is None else s.act[A_SAT : A_SAT + 4] != 0.0)
    u_d_known_rate = property(lambda s: float(s.aux[AUDK]))  # m/s^2, known part of u_d' (13.47)
    dud_dv = property(lambda s: float(s.aux[ADUDV]))  # du_d/dv
    dud_dw = property(lambda s: float(s.aux[ADUDW]))  # du_d/dw
    v2_tilde = property(lambda s: s.aux[AVT1 : AVT3 + 1].copy())  # rad/s, v2 - v2d (13.54)
    gamma1 = property(lambda s: float(s.aux[AG1]))  # rad (13.32)
    gamma2 = property(lambda s: float(s.aux[AG2]))  # rad (13.32)
    d_e = property(lambda s: float(s.aux[ADE]))  # m (13.11)
    a_e = property(lambda s: float(s.aux[AAE]))  # m (13.40)
    cos_gamma = property(lambda s: float(s.aux[ACG]))  # a1/d_e (13.16)
    f_2gamma = property(lambda s: s.aux[AF21 : AF22 + 1].copy())  # rad/s, (13.38) rows 2, 3
    v2d_known_rate = property(lambda s: s.aux[AV2DK : AV2DK + 3].copy())  # rad/s^2, known part of v2d'
    dv2d_dv1 = property(lambda s: s.aux[AB : AB + 9].reshape(3, 3).copy())  # 1/m, (13.58)


def evaluate(prob: Problem, t: float, x: np.ndarray, phase: int | None = None) -> Evaluation:
    """The closed loop at (t, x) in ``phase`` (default prob.phase0), with t0 of (13.44)
    = prob.t0, as new arrays (not for loops). Unpacks as (dx, aux, e)."""
    work = new_work()
    dx = np.zeros_like(x)
    closed_loop_rhs(t, x, prob.phase0 if phase is None else phase, prob.t0, prob.model, work, dx)
    act = None if prob.kinds.actuators == ACT_IDEAL else work.act
    return Evaluation(dx, work.aux, work.e, work.ed, work.F, work.G, work.tau_e, work.current, act)


# --------------------------------------------------------------------------- compiled core
@njit(cache=True, error_model="numpy", inline="always")
def closed_loop_rhs(t, x, phase, t0, model, work, dx):
    """dx = f(t, x) of the whole closed loop in ``phase`` (controller.TURN or FOLLOW),
    with t0 (s) the start of path following (13.44), assembled from the four parts
    (docs/architecture.md), of the kinds ``model.kinds``: the environment (disturbances, 13.8),
    the controller (13.41)-(13.61, with the estimate rates into dx[X_TH:]), the
    actuators and the plant (13.1); dx[X_S] = s' (13.43). Fills ``work`` (:class:`Work`)."""
    # the kinds, codes of the parts' registries chosen once per run: one branch per part
    # (a dispatch function per part, in between, cost 270 ns an evaluation)
    kd = model.kinds
    tau_e = work.tau_e
    if kd.environment == ENV_SINUSOIDS:
        sinusoidal_disturbance(t, x, model.env, tau_e)  # (13.8)
    elif kd.environment == ENV_CURRENT:
        sinusoidal_disturbance(t, x, model.env, tau_e)  # (13.8)
        current_at(t, x[2], model.current, work.current)  # V_c(t, z), docs/controller.md section 8
    sd = 0.0
    if kd.sampled != 0:  # sampled-data control: the command of the last tick is held in aux (auvpf.sensing)
        sd = held_controller(x, work.e, dx)
    elif kd.controller == CTL_DO_PAN:
        if kd.actuators == ACT_IDEAL:
            sd = control(t, x, phase, t0, model.ctl, work, dx[X_TH:])  # (13.41)-(13.61)
        else:  # with the anti-windup's weights, functions of the state (auvpf.actuators.limited.aw_weights)
            sd = control(t, x, phase, t0, model.ctl, work, dx[X_TH:], aw_weights(x, model.act))
    elif kd.controller == CTL_ALOS_PID:
        sd = alos_control(t, x, t0, model.alos, work, dx[X_TH:])  # auvpf.controllers.alos_pid (Fossen and Aguiar 2024)
    e, aux = work.e, work.aux
    if kd.actuators == ACT_IDEAL:
        tau = (aux[ATU], aux[ATP], aux[ATQ], aux[ATR])
    else:  # limits, rates, lags (auvpf.actuators); then alos_pid's anti-windup (do_pan's is in control)
        am = model.act
        u_flow = x[6]  # the surge speed through the water (the fins' flow)
        if kd.environment == ENV_CURRENT:  # u - u_c, u_c = (J1^T V_c)_1, the plant's (vehicle.body_current)
            u_flow -= body_current_velocity(work.current, e[E_RJ : E_RJ + 9])[0]
        tau = apply_actuators(x, aux, am, work.act, dx, u_flow)
        if am.anti_windup != 0 and kd.controller == CTL_ALOS_PID and kd.sampled == 0:
            alos_anti_windup(work.act[A_W:], dx[X_TH:])  # conditional integration of the PIDs
    if kd.plant == PLANT_DIAGONAL:
        if kd.environment == ENV_CURRENT:  # (13.1) on nu_r = nu - nu_c, docs/controller.md section 8
            plant_rhs_current(model.vehicle, x, (e[E_CF], e[E_SF], e[E_CT], e[E_ST]), e[E_RJ : E_RJ + 9], tau,
                              tau_e, work.current, dx)  # fmt: skip
        else:
            plant_rhs_trig(model.vehicle, x, e[E_CF], e[E_SF], e[E_CT], e[E_ST], e[E_RJ : E_RJ + 9], tau, tau_e,
                           dx)  # (13.1) # fmt: skip
    dx[X_S] = sd  # (13.43)


@njit(cache=True, error_model="numpy")
def _closed_loop_call(t, x, phase, t0, model, work, dx):
    """:func:`closed_loop_rhs` as a call, not inlined: for the evaluations the integrators
    make seldom (at a change of phase, after a clip of the estimates, before a stop), so
    that its code is inlined only into the stage loops (a copy inlined at every call site
    doubled the cold compile time)."""
    closed_loop_rhs(t, x, phase, t0, model, work, dx)
