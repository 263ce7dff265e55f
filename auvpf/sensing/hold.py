"""The controller part of the closed loop between ticks (``model.kinds.sampled``): the
controller does not run; its command, held in ``work.aux`` by the loop over ticks
(:mod:`auvpf.sensing.driver`), goes to the actuators, and its own states do not move.
What the plant reads of the controller's evaluation, the sines and cosines of the
attitude and J1 (13.2), is computed here from the true state."""

from __future__ import annotations

import math

from numba import njit

from auvpf.controllers.errors import CF, CT, RJ, SF, ST
from auvpf.layout import X_TH
from auvpf.plants.kinematics import j1_trig

__all__ = ["held_controller"]


@njit(cache=True, error_model="numpy", inline="always")
def held_controller(x, e, dx):
    """Between ticks: the trigonometry of the true attitude and J1 into the error record
    e (auvpf.controllers.errors: CF, SF, CT, ST, RJ), zero rates for s and the
    controller's states (dx[X_TH:]; the actuators then write their own). Returns s' = 0."""
    cf, sf = math.cos(x[3]), math.sin(x[3])
    ct, st = math.cos(x[4]), math.sin(x[4])
    R = j1_trig(cf, sf, ct, st, math.cos(x[5]), math.sin(x[5]))
    for i in range(9):
        e[RJ + i] = R[i]
    e[CF], e[SF], e[CT], e[ST] = cf, sf, ct, st
    for i in range(X_TH, dx.shape[0]):
        dx[i] = 0.0
    return 0.0
