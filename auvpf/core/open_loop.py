"""The full plant in open loop (``auvpf drive``): the published actuators
(:func:`auvpf.actuators.fins.fin_lags`) driving the torpedo plant
(:func:`auvpf.plants.torpedo.torpedo_rhs`) from commands held piecewise constant, and its
fixed-step RK4 integration between the breakpoints of a schedule (:func:`drive_rk4`).

State: x[0:12] = (eta, nu) as the closed loop's, x[12:15] = (delta_r rad, delta_s rad,
n rpm), the actuators' states."""

from __future__ import annotations

import math

from numba import njit

from auvpf.actuators.fins import fin_lags
from auvpf.plants.torpedo import torpedo_rhs

__all__ = ["N_OPEN", "NDRIVE", "open_loop_rhs", "drive_rk4"]

N_OPEN = 15
"""Entries of the open-loop state: eta, nu, then rudder, stern planes and propeller."""


NDRIVE = 19
"""Columns of a saved row: t, x[0:12], the applied rudder, stern planes and rpm, and the
commands within the limits (:data:`auvpf.layout.DRIVE_COLUMNS`)."""


@njit(cache=True, error_model="numpy")
def open_loop_rhs(tp, fm, x, cmd, cur, tau_e, dx, tau_act):
    """dx = f(x) of the full plant under the commands ``cmd`` (rudder rad, stern planes
    rad, propeller rpm; clipped to the limits by the lags), in the current ``cur`` (9
    entries) with the disturbance tau_e (6); the actuators' generalized force into
    tau_act (7). Returns the applied (rudder, stern, rpm)."""
    applied = fin_lags(fm, x, 12, cmd, dx)
    torpedo_rhs(tp, x, applied, tau_e, cur, dx, tau_act)
    return applied


@njit(cache=True, error_model="numpy")
def _row(out, j, t, x, applied, cmd):
    out[j, 0] = t
    for i in range(12):
        out[j, 1 + i] = x[i]
    for i in range(3):
        out[j, 13 + i] = applied[i]
        out[j, 16 + i] = cmd[i]


@njit(cache=True, error_model="numpy")
def drive_rk4(tp, fm, x, nodes, cmds, h_max, record, cur, out, scratch):
    """Classical RK4 from nodes[0] to nodes[-1], in place on x (15 entries): over each
    interval [nodes[k], nodes[k + 1]] the commands cmds[k] (3: rad, rad, rpm, within the
    limits) and ceil(span / h_max) steps of equal size, so that every node is reached
    exactly (a schedule's breakpoints are nodes). Writes a row (:data:`NDRIVE` columns) for
    each node k with record[k] != 0, the commands those of the interval that starts there
    (the last node: the last commands). ``scratch``: (6, 15) work space. Returns (rows
    written, 0) or (rows, 1) when the state stopped being finite (the last row is the last
    finite state)."""
    k1, k2, k3, k4, xs = scratch[0], scratch[1], scratch[2], scratch[3], scratch[4]
    tau_e = scratch[5, 0:6]
    tau_act = scratch[5, 6:13]
    for i in range(6):
        tau_e[i] = 0.0
    n = x.shape[0]
    row = 0
    last = nodes.shape[0] - 1
    for k in range(last + 1):
        cmd = (cmds[min(k, last - 1), 0], cmds[min(k, last - 1), 1], cmds[min(k, last - 1), 2])
        if record[k] != 0:
            applied = open_loop_rhs(tp, fm, x, cmd, cur, tau_e, k1, tau_act)
            _row(out, row, nodes[k], x, applied, cmd)
            row += 1
        if k == last:
            break
        span = nodes[k + 1] - nodes[k]
        steps = max(1, int(math.ceil(span / h_max - 1e-9)))
        h = span / steps
        for _ in range(steps):
            open_loop_rhs(tp, fm, x, cmd, cur, tau_e, k1, tau_act)
            for i in range(n):
                xs[i] = x[i] + 0.5 * h * k1[i]
            open_loop_rhs(tp, fm, xs, cmd, cur, tau_e, k2, tau_act)
            for i in range(n):
                xs[i] = x[i] + 0.5 * h * k2[i]
            open_loop_rhs(tp, fm, xs, cmd, cur, tau_e, k3, tau_act)
            for i in range(n):
                xs[i] = x[i] + h * k3[i]
            open_loop_rhs(tp, fm, xs, cmd, cur, tau_e, k4, tau_act)
            ok = True
            for i in range(n):
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                if not math.isfinite(x[i]):
                    ok = False
            if not ok:
                return row, 1
    return row, 0
