"""Segments: the integrators as the sampled-data loop (:mod:`auvpf.sensing.driver`) calls
them, through one interface, :func:`advance`: advance the closed loop from the time of
its state to exactly t_b, with the inputs held, never stepping past t_b, keeping the step
controller's state from one segment to the next.

The contract of an ``advance`` function (``st``: :class:`auvpf.core.records.Stepper`):

* on entry, st.x is the state at t_a = st.fs[F_T], and st.k[0] and ``work`` hold f(t_a, x)
  on the segment's inputs (the loop evaluates it at every break, since the inputs jump
  there); the guards hold at (t_a, x);
* it steps st.x to exactly t_b and sets st.fs[F_T] = t_b; it never evaluates f past t_b;
* after every accepted step it flushes the anti-windup filters, checks the guards
  (:func:`auvpf.core.guards._guard`) and folds the state into the running extremes
  (:func:`auvpf.core.output._peaks`); it keeps the step start in st.xprev
  (:func:`auvpf.core.stepper._keep_previous`) for the record of a stop;
* it returns 0, or the code of a guard (auvpf.core.guards.Guard) with st.x the state
  that tripped it at st.fs[F_T].

Each integrator kind has a segment record, the data its ``advance`` takes (fixed steps:
:class:`FixedSegments`; adaptive steps: :class:`AdaptiveSegments`); :func:`advance`
chooses the function by the record's class, when the loop is compiled
(:data:`ADVANCE`), so the loop is written once and compiled (and cached) per kind.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit
from numba.extending import overload

from auvpf.actuators import ACT_IDEAL
from auvpf.actuators.limited import A_UF, flush_filters
from auvpf.core.closed_loop import closed_loop_rhs
from auvpf.core.guards import G_MAX_STEPS, G_MIN_STEP, _guard
from auvpf.core.output import _peaks
from auvpf.core.records import F_H, F_HMAX, F_HMIN, F_NACC, F_NREJ, F_T, F_T0, I_PHASE, Grid, Problem
from auvpf.core.stepper import _keep_previous, _stage
from auvpf.integrators import INTEGRATORS
from auvpf.integrators.adaptive import _error_norm, _pi_step
from auvpf.integrators.tableaus import EmbeddedTableau, Tableau

__all__ = ["FixedSegments", "AdaptiveSegments", "advance_fixed", "advance_adaptive", "ADVANCE", "advance",
           "segments_for"]  # fmt: skip


class FixedSegments(NamedTuple):
    """Fixed steps of ``tab``: a segment of length L takes n = ceil(L / h) equal steps."""

    tab: Tableau
    h: float  # s, the largest step (simulation.step)


class AdaptiveSegments(NamedTuple):
    """Adaptive steps of the embedded pair ``pair`` with the settings of ``grid`` (rtol,
    atol, hmin, max_steps; its output times are not used: the loop's breaks are the
    segments' ends)."""

    pair: EmbeddedTableau
    grid: Grid


@njit(cache=True, error_model="numpy", inline="always")
def _accepted(t, st, model, gd, out, work):
    """After an accepted step to (t, x) with st.k[0] = f(t, x): the guards, the running
    extremes. Returns the guard code."""
    x = st.x
    code = _guard(x, st.k[0], work.aux, gd, st.istate[I_PHASE], work.act[A_UF])
    _peaks(t, x, work.aux, work.act, model.kinds.actuators != ACT_IDEAL, out.pk, out.wpk)
    return code


@njit(cache=True, error_model="numpy")
def advance_fixed(st, t_b, model, gd, seg, out, work):
    """Fixed steps from st.fs[F_T] to exactly t_b: n = ceil((t_b - t_a) / seg.h) equal steps."""
    x, k, xs, fs = st.x, st.k, st.xs, st.fs
    A, b, c = seg.tab.a, seg.tab.b, seg.tab.c
    ns, nx = b.shape[0], x.shape[0]
    t_a = fs[F_T]
    n = max(1, int(math.ceil((t_b - t_a) / seg.h - 1e-9)))
    h = (t_b - t_a) / n
    fs[F_NACC] += n
    fs[F_HMIN] = min(fs[F_HMIN], h)
    fs[F_HMAX] = max(fs[F_HMAX], h)
    phase = st.istate[I_PHASE]
    for m in range(n):
        t = t_a + m * h
        if m > 0:  # the first stage of the first step is the loop's evaluation at t_a
            closed_loop_rhs(t, x, phase, fs[F_T0], model, work, k[0])
            fs[F_T] = t
            code = _accepted(t, st, model, gd, out, work)
            if code != 0:
                return code
        _keep_previous(t, st)
        for i in range(1, ns):
            _stage(x, k, A, i, h, xs)
            closed_loop_rhs(t + c[i] * h, xs, phase, fs[F_T0], model, work, k[i])
        for i in range(ns):
            bi = h * b[i]
            for j in range(nx):
                x[j] += bi * k[i, j]
        flush_filters(x, model.act)
    fs[F_T] = t_b
    return 0


@njit(cache=True, error_model="numpy")
def advance_adaptive(st, t_b, model, gd, seg, out, work):
    """Adaptive steps of a first-same-as-last pair from st.fs[F_T] to exactly t_b, the last
    step landing on t_b; the trial step st.fs[F_H] and the PI controller's memory carry
    over from segment to segment."""
    x, k, xs, er, fs = st.x, st.k, st.xs, st.er, st.fs
    pair, grid = seg.pair, seg.grid
    A, c, eb = pair.a, pair.c, pair.e
    ns, nx = c.shape[0], x.shape[0]
    t = fs[F_T]
    phase = st.istate[I_PHASE]
    rejected = False
    while True:
        h = fs[F_H]
        land = t + 1.01 * h >= t_b  # no sliver of a step before a break
        hh = t_b - t if land else h
        for i in range(1, ns):
            _stage(x, k, A, i, hh, xs)
            closed_loop_rhs(t + c[i] * hh, xs, phase, fs[F_T0], model, work, k[i])
        err = _error_norm(x, xs, k, eb, hh, grid.rtol, grid.atol, er)
        hnew = _pi_step(err, h, hh, land, rejected, pair.control, fs)
        if err <= 1.0:  # accept (a NaN fails the test)
            rejected = False
            _keep_previous(t, st)
            for m in range(nx):
                x[m] = xs[m]
                k[0, m] = k[ns - 1, m]
            t = t_b if land else t + hh
            fs[F_T] = t
            fs[F_NACC] += 1.0
            fs[F_HMIN] = min(fs[F_HMIN], hh)
            fs[F_HMAX] = max(fs[F_HMAX], hh)
            flush_filters(x, model.act)
            code = _accepted(t, st, model, gd, out, work)
            if code == 0 and fs[F_NACC] >= grid.max_steps and t < grid.t_end:
                code = G_MAX_STEPS
            if code != 0:
                return code
            if land:
                return 0
        else:
            fs[F_NREJ] += 1.0
            rejected = True
            if hnew < grid.hmin:  # st.x stays the step start (work holds a rejected stage)
                return G_MIN_STEP


ADVANCE = {FixedSegments: advance_fixed, AdaptiveSegments: advance_adaptive}
"""The ``advance`` function of each segment record class."""


def advance(st, t_b, model, gd, seg, out, work):
    """Advance the closed loop to exactly t_b (the contract in the module docstring), by
    the function of ``seg``'s class in :data:`ADVANCE`. Compiled code only."""
    raise NotImplementedError("advance is called from compiled code only")


@overload(advance, jit_options={"cache": True})
def _advance(st, t_b, model, gd, seg, out, work):
    fn = ADVANCE.get(getattr(seg, "instance_class", None))
    if fn is None:
        return None

    def impl(st, t_b, model, gd, seg, out, work):
        return fn(st, t_b, model, gd, seg, out, work)

    return impl


def segments_for(prob: Problem) -> FixedSegments | AdaptiveSegments:
    """The segment record of the run's integrator (``prob.method``)."""
    kind = INTEGRATORS[prob.method]
    if kind.adaptive:
        grid = Grid(prob.t0, prob.out_dt, prob.t0 + prob.t_end, prob.n_steps, prob.rtol, prob.atol, prob.min_step,
                    prob.max_steps)  # fmt: skip
        return AdaptiveSegments(kind.tableau, grid)
    return FixedSegments(kind.tableau, prob.dt)
