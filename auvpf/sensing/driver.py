"""The sampled-data loop (the ``sensing`` mission key; docs/controller.md section 11),
compiled: a loop over the controller's ticks t_k = t0 + k / control_rate and, between
them, over the breaks where an input of the plant changes or a sample is saved.

At a tick (:func:`_tick`): the sensors are sampled (:func:`auvpf.sensing.measure.sense`);
the controller is evaluated once on the measured state (the closed loop of the run's
kinds, :func:`auvpf.core.closed_loop._closed_loop_call`, on x with its plant part
replaced by the measurement: the same code as the continuous controller's); the phase
changes where section 13.5 says so and the chapter's guards are checked on that
evaluation (what the vehicle can know); the controller's own states (s, the estimates,
alos_pid's integrators and filters) take one step of forward Euler over the period, then
the clip to the projection set; the command joins the queue, to act ``delay`` later.

Between ticks the plant, the actuators, the current and the disturbances run
continuously on the true state with the command held (``model.kinds.sampled``,
:mod:`auvpf.sensing.hold`), integrated by the run's integrator segment by segment
(:func:`auvpf.integrators.segments.advance`): a segment ends at every break (a tick, a
command's application time, an output time), so no step crosses one.
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from auvpf.actuators import ACT_IDEAL
from auvpf.actuators.limited import A_UF
from auvpf.controllers.interface import ATU, FOLLOW, TURN
from auvpf.core.borrow import borrowed
from auvpf.core.closed_loop import _closed_loop_call
from auvpf.core.guards import _guard, start_ok, turn_again
from auvpf.core.output import NCOL, _peaks, _record
from auvpf.core.records import F_SWITCH, F_T, F_T0, I_PHASE
from auvpf.core.stepper import _all_finite, _clip_estimates, _stop
from auvpf.integrators.segments import advance
from auvpf.layout import X_S, X_TH
from auvpf.sensing.measure import sense
from auvpf.sensing.model import I_COUNT, I_HEAD, I_OUT, Q_T, SensorModel

__all__ = ["TIME_TOL", "SampledRun", "run_ticks"]

TIME_TOL = 1e-9
"""s: two break times closer than this are one break (a tick, an output time and an
application time that coincide up to rounding)."""


class SampledRun(NamedTuple):
    """The timing of a sampled run."""

    t0: float  # s, the start
    t_end: float  # s, the end (t0 + duration)
    out_dt: float  # s, between saved samples: t_j = t0 + j out_dt, j < n_out; t_n_out = t_end
    n_out: int
    n_ticks: int  # ticks k = 0 .. n_ticks - 1 (t_k < t_end)
    n_c: int  # the controller's states after s in x: x[X_TH : X_TH + n_c]
    sm: SensorModel


@njit(cache=True, error_model="numpy", inline="always")
def _out_time(run, j):
    return run.t_end if j >= run.n_out else run.t0 + j * run.out_dt


@njit(cache=True, error_model="numpy")
def _tick(k, t, st, model, gd, run, sw, work):
    """The controller at tick k (time t) on the measured state: returns 0 or a guard code."""
    x, fs, istate = st.x, st.fs, st.istate
    xc, dxc = sw.xc, sw.dxc
    sense(k, x, run.sm, sw)
    for i in range(x.shape[0]):
        xc[i] = x[i]
    for i in range(12):
        xc[i] = sw.meas[i]
    phase = istate[I_PHASE]
    _closed_loop_call(t, xc, phase, fs[F_T0], model, work, dxc)
    if phase == TURN and start_ok(xc, work.aux, gd):  # section 13.5, on what the vehicle knows
        phase = FOLLOW
        istate[I_PHASE] = phase
        if fs[F_SWITCH] < 0.0:
            fs[F_SWITCH] = t
        fs[F_T0] = t
        _closed_loop_call(t, xc, phase, fs[F_T0], model, work, dxc)
    elif phase == FOLLOW and gd.turn_again > 0.0 and turn_again(xc, work.aux, gd):
        phase = TURN
        istate[I_PHASE] = phase
        _closed_loop_call(t, xc, phase, fs[F_T0], model, work, dxc)
    code = _guard(xc, dxc, work.aux, gd, phase, work.act[A_UF])
    if code != 0:
        return code
    period = 1.0 / run.sm.rate
    for i in range(X_S, X_TH + run.n_c):  # forward Euler over the period (docs/controller.md 11.2)
        x[i] += period * dxc[i]
    _clip_estimates(x, model.ctl.bound, model.ctl.mu)  # the projection set, in discrete time
    q, iq = sw.queue, sw.iq
    slot = (iq[I_HEAD] + iq[I_COUNT]) % q.shape[0]
    q[slot, Q_T] = t + run.sm.delay
    for i in range(4):
        q[slot, 1 + i] = work.aux[ATU + i]
        if k == 0:  # before the first command acts, it is the one in force (the loop was running)
            sw.applied[i] = work.aux[ATU + i]
    iq[I_COUNT] += 1
    return 0


@njit(cache=True, error_model="numpy", inline="always")
def _next_break(t, t_next, run, sw):
    """The first break after t: the next tick t_next, output time or application time."""
    tb = min(t_next, _out_time(run, sw.iq[I_OUT]))
    if sw.iq[I_COUNT] > 0:
        tb = min(tb, sw.queue[sw.iq[I_HEAD], Q_T])
    if t_next - tb <= TIME_TOL:
        tb = t_next
    return tb


@njit(cache=True, error_model="numpy")
def _halt(code, st, model, sw, out, work, row):
    """A guard tripped at (st.fs[F_T], st.x): record the last state (core.stepper._stop)."""
    t = st.fs[F_T]
    if _all_finite(st.x, work.aux, work.e):
        _closed_loop_call(t, st.x, st.istate[I_PHASE], st.fs[F_T0], model, work, st.k[0])
    new = _stop(t, st, st.istate[I_PHASE], model, work, out, row)
    if new > row:
        for i in range(12):
            out.traj[row, NCOL + i] = sw.meas[i]
    return new


@njit(cache=True, error_model="numpy", nogil=True)
def run_ticks(st, k_begin, k_end, row, models, gd, seg, run, sw, out, work):
    """Ticks k_begin .. k_end - 1 (and the breaks up to the next tick, or the end): st.x
    in place. ``models`` = (the run's model, the same with kinds.sampled = 1); ``seg``
    the integrator's segment record (auvpf.integrators.segments). Records a row at every
    output time (the measured state in columns NCOL..NCOL + 11).

    Returns (status, k, row): status 0, ARRIVED or a guard code, k the next tick."""
    st, out, work, sw = borrowed(st), borrowed(out), borrowed(work), borrowed(sw)
    model, held = borrowed(models[0]), borrowed(models[1])
    x, fs, k0 = st.x, st.fs, st.k[0]
    aux, limited = work.aux, model.kinds.actuators != ACT_IDEAL
    q, iq = sw.queue, sw.iq
    for k in range(k_begin, k_end):
        t = run.t0 + k / run.sm.rate
        fs[F_T] = t
        code = _tick(k, t, st, model, gd, run, sw, work)
        if code != 0:
            return code, k, _halt(code, st, held, sw, out, work, row)
        t_next = run.t_end if k + 1 >= run.n_ticks else min(run.t_end, run.t0 + (k + 1) / run.sm.rate)
        last = k + 1 >= run.n_ticks
        while True:
            if not last and t >= t_next - TIME_TOL:
                break  # the next tick evaluates, checks and records at t_next, after its measurement
            while iq[I_COUNT] > 0 and q[iq[I_HEAD], Q_T] <= t + TIME_TOL:  # the commands due act
                for i in range(4):
                    sw.applied[i] = q[iq[I_HEAD], 1 + i]
                iq[I_HEAD] = (iq[I_HEAD] + 1) % q.shape[0]
                iq[I_COUNT] -= 1
            for i in range(4):
                aux[ATU + i] = sw.applied[i]
            fs[F_T] = t
            _closed_loop_call(t, x, st.istate[I_PHASE], fs[F_T0], held, work, k0)
            code = _guard(x, k0, aux, gd, st.istate[I_PHASE], work.act[A_UF])
            if code != 0:
                return code, k, _halt(code, st, held, sw, out, work, row)
            _peaks(t, x, aux, work.act, limited, out.pk, out.wpk)
            while iq[I_OUT] <= run.n_out and t >= _out_time(run, iq[I_OUT]) - TIME_TOL:
                _record(row, t, x, st.istate[I_PHASE], held, work, out)
                for i in range(12):
                    out.traj[row, NCOL + i] = sw.meas[i]
                row += 1
                iq[I_OUT] += 1
            if t >= t_next - TIME_TOL:
                break
            tb = _next_break(t, t_next, run, sw)
            code = advance(st, tb, held, gd, seg, out, work)
            if code != 0:
                return code, k, _halt(code, st, held, sw, out, work, row)
            t = tb
    return 0, k_end, row
