"""The measurement at a tick (:func:`sense`): each navigation output updates at its own
rate, at the ticks where floor(k rate / control_rate) grows; an update is the true value
plus the axis's bias plus white noise, or, when it is lost (dropout), nothing: the last
value is held. Biases advance at every update, lost or not."""

from __future__ import annotations

import math

from numba import njit

from auvpf.sensing import BIAS_CONSTANT, BIAS_GAUSS_MARKOV, BIAS_NONE
from auvpf.sensing.model import G_KLAST, G_LOST, G_UPDATES, S_BIAS, S_DROP, S_RATE, S_SIG, S_TAU
from auvpf.sensing.noise import K_BIAS, K_BIAS0, K_DROP, K_WHITE, gauss, stream, uniform

__all__ = ["update_index", "bias_kind", "sense"]


@njit(cache=True, inline="always")
def update_index(k, rate, control_rate):
    """The index j of a group's latest update at tick k: floor(k rate / control_rate)."""
    return int(math.floor(k * rate / control_rate + 1e-9))


@njit(cache=True, inline="always")
def bias_kind(sigma_b, tau):
    """The kind of an axis's bias (auvpf.sensing.BIAS_MODELS)."""
    if sigma_b <= 0.0:
        return BIAS_NONE
    return BIAS_GAUSS_MARKOV if tau > 0.0 else BIAS_CONSTANT


@njit(cache=True, error_model="numpy")
def sense(k, x, sm, sw):
    """The measured plant state at tick k (t = k / sm.rate from the start) into sw.meas,
    from the true state x (:class:`auvpf.sensing.model.SensorModel` sm,
    :class:`auvpf.sensing.model.SenseWork` sw). A group with rate 0 is exact."""
    spec, meas, bias, grp, f, seed = sm.spec, sw.meas, sw.bias, sw.grp, sm.rate, sm.seed
    for g in range(4):
        r = spec[g, S_RATE]
        if r <= 0.0:  # exact: the truth, sampled
            for a in range(3):
                meas[3 * g + a] = x[3 * g + a]
            continue
        j = update_index(k, r, f)
        if k > 0 and j == update_index(k - 1, r, f):
            continue  # no update at this tick: the last value is held
        dt = (k - grp[g, G_KLAST]) / f  # since the group's previous update (exact interval)
        grp[g, G_KLAST] = k
        for a in range(3):
            sb, tau = spec[g, S_BIAS + a], spec[g, S_TAU + a]
            kind = bias_kind(sb, tau)
            i = 3 * g + a
            if kind == BIAS_NONE:
                bias[i] = 0.0
            elif j == 0 or grp[g, G_UPDATES] + grp[g, G_LOST] == 0.0:  # the first update: drawn (stationary)
                bias[i] = sb * gauss(seed, stream(g, K_BIAS0, a), 0)
            elif kind == BIAS_GAUSS_MARKOV:  # exact discretisation over dt
                ph = math.exp(-dt / tau)
                bias[i] = ph * bias[i] + sb * math.sqrt(1.0 - ph * ph) * gauss(seed, stream(g, K_BIAS, a), j)
        p = spec[g, S_DROP]
        if k > 0 and p > 0.0 and uniform(seed, stream(g, K_DROP, 0), j) < p:
            grp[g, G_LOST] += 1.0
            continue  # lost: the last value is held
        grp[g, G_UPDATES] += 1.0
        for a in range(3):
            i = 3 * g + a
            meas[i] = x[i] + bias[i] + spec[g, S_SIG + a] * gauss(seed, stream(g, K_WHITE, a), j)
