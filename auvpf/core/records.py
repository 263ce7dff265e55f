"""The records the compiled core runs on (NamedTuples; numba passes them at no cost and
keeps the cache): :class:`Model`, everything constant over a run; :class:`Work`, the
per-evaluation outputs of the closed loop; :class:`Stepper`, the integrator state and its
scratch; :class:`Output`, where the integrators write; :class:`Steps` and :class:`Grid`,
fixed and adaptive timing; :class:`Problem`, one run as records and arrays."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from auvpf.actuators.limited import (
    NACT,
    NO_ACTUATORS,
    ActuatorModel,
)
from auvpf.controllers.alos_pid import NO_ALOS, AlosModel
from auvpf.controllers.do_pan import parameters
from auvpf.controllers.do_pan.control import ControlModel, Gains
from auvpf.controllers.errors import NE, NED_
from auvpf.controllers.interface import NAUX
from auvpf.controllers.speed import SpeedLaw
from auvpf.core.guards import Guards
from auvpf.core.output import NWPK
from auvpf.environment.currents import NCUR, NO_CURRENT, Current
from auvpf.integrators import INTEGRATORS
from auvpf.plants.diagonal import VehicleParams
from auvpf.sensing.model import NO_SENSING, SensorModel

__all__ = [
    "Kinds",
    "I_PHASE",
    "I_PREV",
    "F_SWITCH",
    "F_T",
    "F_TPREV",
    "F_H",
    "F_ERROLD",
    "F_NACC",
    "F_NREJ",
    "F_HMIN",
    "F_HMAX",
    "F_T0",
    "NFS",
    "Environment",
    "Model",
    "Work",
    "Stepper",
    "Output",
    "Steps",
    "Grid",
    "Problem",
    "new_work",
]


class Kinds(NamedTuple):
    """The kind of each part for one run: the codes of the parts' registries
    (:data:`auvpf.plants.PLANTS`, :data:`auvpf.environment.ENVIRONMENTS`,
    :data:`auvpf.actuators.ACTUATORS`, :data:`auvpf.controllers.CONTROLLERS`), on which
    the compiled closed loop branches."""

    plant: int
    environment: int
    actuators: int
    controller: int
    sampled: int = 0  # 1: between the controller's ticks (auvpf.sensing): its command held, its states still


# indices of the integer state istate: phase, whether xprev holds the previous state
I_PHASE, I_PREV = range(2)


# indices of the float state fs: time of the TURN -> FOLLOW switch (-1: none), time of the
# state and of xprev; adaptive steps only: next trial step, previous error norm, accepted
# and rejected steps, smallest and largest accepted step; t0 of (13.44), the start of
# path following (the run's start, then the time of the last TURN -> FOLLOW switch)
F_SWITCH, F_T, F_TPREV, F_H, F_ERROLD, F_NACC, F_NREJ, F_HMIN, F_HMAX, F_T0 = range(10)


NFS = 10


# --------------------------------------------------------------------------- records
class Environment(NamedTuple):
    """Disturbance forces and moments tau_E(t) (13.8), per axis (u, v, w, p, q, r):
    bias db[i] + sum_k da[i, k] sin(dw[i, k] t + dph[i, k]) (N, N m), faded near a
    point: calm = (x, y, z, R), factor 1 - exp(-(r/R)^4) (R = 0: never)."""

    db: np.ndarray  # (6,) biases
    da: np.ndarray  # (6, K) amplitudes
    dw: np.ndarray  # (6, K) angular frequencies, rad/s
    dph: np.ndarray  # (6, K) phases, rad
    calm: np.ndarray  # (4,) fade centre (m) and radius R (m)


class Model(NamedTuple):
    """Everything that stays constant over a run, as :func:`closed_loop_rhs` reads it."""

    vehicle: VehicleParams  # the plant (13.3)-(13.6)
    ctl: ControlModel  # the controller's constants, path and projection (controller.ControlModel)
    env: Environment  # disturbances (13.8)
    kinds: Kinds  # the kind of each part (the parts' registries)
    current: Current = (
        NO_CURRENT  # the ocean current (auvpf.environment.currents; read with kinds.environment == current)
    )
    act: ActuatorModel = NO_ACTUATORS  # the actuators (auvpf.actuators; NO_ACTUATORS with kind ideal)
    alos: AlosModel = NO_ALOS  # the constants of alos_pid (auvpf.controllers.alos_pid; NO_ALOS for do_pan, never read)


class Work(NamedTuple):
    """What one evaluation of :func:`closed_loop_rhs` writes besides dx."""

    e: np.ndarray  # (NE,) error coordinates (auvpf.controllers.errors)
    ed: np.ndarray  # (NED_,) their rates (auvpf.controllers.errors)
    F: np.ndarray  # (3, N3) regressor F (13.58)
    G: np.ndarray  # (3, N4) regressor G (13.58)
    aux: np.ndarray  # (NAUX,) virtual controls, inputs, diagnostics (controller.A* indices)
    tau_e: np.ndarray  # (6,) disturbances applied (13.8), N and N m
    current: (
        np.ndarray
    )  # (NCUR,) V_c (m/s), dV_c/dt (m/s^2), dV_c/dz (1/s), NED (auvpf.environment.currents.current_at)
    act: np.ndarray  # (NACT,) applied inputs and saturation flags (auvpf.actuators; kind limited only)


class Stepper(NamedTuple):
    """The state of an integration, carried between chunks, and its scratch."""

    x: np.ndarray  # (NX,) the closed-loop state, advanced in place
    xprev: np.ndarray  # (NX,) the state at the previous step start (istate[I_PREV] == 1)
    istate: np.ndarray  # int64 (I_PHASE, I_PREV): phase, whether xprev holds a state
    fs: np.ndarray  # float (NFS,): times, step size, counters, t0 of (13.44) (F_* indices)
    k: np.ndarray  # (stages, NX) stage derivatives
    xs: np.ndarray  # (NX,) stage state
    er: np.ndarray  # (NX,) local error estimate (adaptive steps)


class Output(NamedTuple):
    """Where the integrators write: saved rows and running extremes."""

    traj: np.ndarray  # (rows, len(TRAJECTORY_COLUMNS))
    est: np.ndarray  # (rows, 1 + n_c): t, then the controller's states (do_pan: every estimate)
    pk: np.ndarray  # (NPK,) running extremes (P_* indices)
    wpk: np.ndarray  # (waypoints, NWPK) closest approaches (W_* columns)


class Steps(NamedTuple):
    """Fixed steps: t_n = t0 + n dt, n = 0 .. n_total; a row every ``every`` steps."""

    t0: float  # s
    dt: float  # s
    n_total: int
    every: int


class Grid(NamedTuple):
    """Adaptive steps: output times t_j = t0 + j out_dt (t_n_out = t_end), and the
    step-size control's settings."""

    t0: float  # s
    out_dt: float  # s
    t_end: float  # s
    n_out: int
    rtol: float
    atol: float
    hmin: float  # s, the smallest step allowed
    max_steps: int


class Problem(NamedTuple):
    """One run as records and arrays (built by :func:`auvpf.run.problem.build_problem`)."""

    x0: np.ndarray  # (NX,) closed-loop initial state
    vp: VehicleParams  # true plant parameters
    gains: Gains  # controller constants
    speed: SpeedLaw  # speed law of the virtual vessel
    pkind: int
    pprm: np.ndarray
    bound: np.ndarray  # omega_M of each estimate (13.52)
    mu: np.ndarray  # projection width of each estimate (13.52)
    env: Environment  # disturbances (13.8)
    kinds: Kinds  # the kind of each part (the parts' registries)
    guards: Guards  # guards and start rule
    t0: float
    dt: float  # rk4: the step; dopri5: the first trial step, s
    n_steps: int  # rk4: steps; dopri5: output intervals
    every: int  # rk4: steps per output sample; dopri5: 1
    nominal: np.ndarray  # (NTH,) nominal value of each estimated quantity
    phase0: int  # controller.FOLLOW or controller.TURN
    method: str = "rk4"  # simulation.method, a kind of auvpf.integrators.INTEGRATORS
    out_dt: float = 0.0  # s, output step
    t_end: float = 0.0  # s, duration
    rtol: float = 0.0  # adaptive: relative tolerance
    atol: float = 0.0  # adaptive: absolute tolerance
    min_step: float = 0.0  # adaptive: smallest step, s
    max_steps: int = 0  # adaptive: most steps
    steady_from: float = 0.0  # s, start of the steady window, t0 + (1 - STEADY_FRACTION) duration
    wpk: np.ndarray = np.zeros((0, NWPK))  # waypoints: x, y, z (m), s (W_* columns); the rest is output
    current: Current = NO_CURRENT  # the ocean current (auvpf.environment.currents)
    act: ActuatorModel = NO_ACTUATORS  # the actuators (kinds.actuators: limited), auvpf.actuators
    alos: AlosModel = NO_ALOS  # alos_pid's constants (kinds.controller == CTL_ALOS_PID)
    state_names: tuple[str, ...] = ()  # the controller's states in x after s (ControllerSetup.names)
    state_bound: np.ndarray = np.zeros(0)  # their bounds in figures and summaries (ControllerSetup.bound; NaN: none)
    sensor: SensorModel = NO_SENSING  # sampled-data control on measured states (auvpf.sensing; rate 0: continuous)

    @property
    def sampled(self) -> bool:
        """Whether the controller runs sampled, on measured states (the ``sensing`` key)."""
        return self.sensor.rate > 0.0

    @property
    def adaptive(self) -> bool:
        return INTEGRATORS[self.method].adaptive

    @property
    def model(self) -> Model:
        ctl = ControlModel(self.gains, self.speed, self.pkind, self.pprm, self.bound, self.mu)
        return Model(self.vp, ctl, self.env, self.kinds, self.current, self.act, self.alos)


def new_work() -> Work:
    """Fresh per-evaluation arrays for :func:`closed_loop_rhs`."""
    return Work(
        np.zeros(NE),
        np.zeros(NED_),
        np.zeros((3, parameters.N3)),
        np.zeros((3, parameters.N4)),
        np.zeros(NAUX),
        np.zeros(6),
        np.zeros(NCUR),
        np.zeros(NACT),
    )
