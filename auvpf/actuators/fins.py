"""The actuators of the full plant (:mod:`auvpf.plants.torpedo`): a propeller, a rudder
and stern planes, each a first-order lag with a magnitude limit, as published (Fossen
2021 sec. 8.4.2; PythonVehicleSimulator's REMUS 100: 0.1 s for the fins, 1 s for the
propeller, 15 deg and 1525 rpm).

The commands (delta_r_c, delta_s_c rad; n_c rpm) drive

    delta' = (sat(delta_c) - sat(delta)) / T_delta,   n' = (sat(n_c) - sat(n)) / T_n,

sat the clip to the limit: the applied values sat(delta), sat(n) are what the plant
receives (:func:`fin_lags`). The three actuator states (delta_r, delta_s, n) sit in x
after the plant's twelve (``offset``). ``auvpf drive`` feeds them the schedule's commands
(:mod:`auvpf.core.open_loop`).
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from auvpf.plants.torpedo import NO_TORPEDO, Choices, Fin, Propeller

__all__ = ["N_FIN_STATES", "FinsModel", "NO_FINS", "fins_model", "fin_lags"]

N_FIN_STATES = 3
"""Actuator states of the full plant at the end of x: rudder (rad), stern planes (rad), propeller (rpm)."""


class FinsModel(NamedTuple):
    """The actuators of the full plant."""

    rudder: Fin  # the plant's rudder (lift, position, limit, lag)
    stern: Fin  # the stern planes
    prop: Propeller  # the propeller
    choices: Choices  # the plant's choices (advance speed, current frame), as the plant
    min_speed: float  # m/s, the floor of the flow speed in a fin inversion (not used in open loop)
    offset: int  # index of the first actuator state (rudder) in x (-1: none)


NO_FINS = FinsModel(NO_TORPEDO.rudder, NO_TORPEDO.stern, NO_TORPEDO.prop, NO_TORPEDO.choices, 1.0, -1)
"""The record of a run with other actuators (never read)."""


def fins_model(tp, min_speed: float, offset: int) -> FinsModel:
    """The record of a torpedo plant's actuators (``tp``: :class:`auvpf.plants.torpedo.TorpedoParams`)."""
    return FinsModel(tp.rudder, tp.stern, tp.prop, tp.choices, float(min_speed), int(offset))


@njit(cache=True, error_model="numpy", inline="always")
def _clip(v, lim):
    return min(max(v, -lim), lim)


@njit(cache=True, error_model="numpy", inline="always")
def fin_lags(fm, x, off, cmd, dx):
    """The published actuators: the applied values sat(x[off:off + 3]) (rudder rad, stern
    planes rad, propeller rpm), returned, and their rates dx[off:off + 3] =
    (sat(cmd) - applied)/T towards the commands ``cmd`` (clipped here to the limits)."""
    fr, fs, pr = fm.rudder, fm.stern, fm.prop
    d_r = _clip(x[off], fr.limit)
    d_s = _clip(x[off + 1], fs.limit)
    n = _clip(x[off + 2], pr.limit)
    dx[off] = (_clip(cmd[0], fr.limit) - d_r) / fr.time_constant
    dx[off + 1] = (_clip(cmd[1], fs.limit) - d_s) / fs.time_constant
    dx[off + 2] = (_clip(cmd[2], pr.limit) - n) / pr.time_constant
    return d_r, d_s, n
