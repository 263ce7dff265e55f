"""The records of a sampled run: :class:`SensorModel`, the constants (the packed
specification of the four navigation outputs, the control rate, the delay, the seed), and
:class:`SenseWork`, what the loop over ticks keeps between ticks (the measured state and
the biases, each group's counters, the commands in flight)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from auvpf.sensing import SENSOR_GROUPS

__all__ = [
    "S_SIG",
    "S_BIAS",
    "S_TAU",
    "S_RATE",
    "S_DROP",
    "NSPEC",
    "G_UPDATES",
    "G_LOST",
    "G_KLAST",
    "NGRP",
    "Q_T",
    "NQCOL",
    "I_HEAD",
    "I_COUNT",
    "I_OUT",
    "I_TICK",
    "NIQ",
    "SensorModel",
    "NO_SENSING",
    "SenseWork",
    "sensor_model",
    "new_sense_work",
]

# columns of a group's row of SensorModel.spec: sigma (3), bias (3), bias_tau (3; 0: a
# constant bias), update rate (Hz; 0: the group is exact, the truth at every tick), dropout
S_SIG, S_BIAS, S_TAU, S_RATE, S_DROP = 0, 3, 6, 9, 10
NSPEC = 11

# columns of SenseWork.grp, per group: updates received, updates lost, tick of the last update
G_UPDATES, G_LOST, G_KLAST = 0, 1, 2
NGRP = 3

# the queue of commands in flight, SenseWork.queue rows: application time (s), then tau_u..tau_r
Q_T = 0
NQCOL = 5

# SenseWork.iq: queue head and count, next output sample, next tick
I_HEAD, I_COUNT, I_OUT, I_TICK = range(4)
NIQ = 4


class SensorModel(NamedTuple):
    """The constants of a sampled run (built by :func:`sensor_model`)."""

    spec: np.ndarray  # (4, NSPEC): one row per group of auvpf.sensing.SENSOR_GROUPS (S_* columns)
    rate: float  # Hz, the control rate
    delay: float  # s, from a measurement to the command it gives acting
    seed: int  # of the counter-based noise (auvpf.sensing.noise)


NO_SENSING = SensorModel(np.zeros((4, NSPEC)), 0.0, 0.0, 0)
"""A continuous run (no ``sensing`` key): never read."""


class SenseWork(NamedTuple):
    """What the loop over ticks keeps between ticks and chunks."""

    meas: np.ndarray  # (12,) the measured plant state, held between updates
    bias: np.ndarray  # (12,) each axis's current bias
    grp: np.ndarray  # (4, NGRP) per group: updates, lost updates, tick of the last update
    queue: np.ndarray  # (nq, NQCOL) ring of the commands in flight (application time, 4 commands)
    iq: np.ndarray  # int64 (NIQ,): queue head, count, next output sample, next tick
    applied: np.ndarray  # (4,) the command acting on the actuators now
    xc: np.ndarray  # (NX,) the state the controller sees: measured plant part, its own states
    dxc: np.ndarray  # (NX,) the controller's rates at the tick


def sensor_model(sensing) -> SensorModel:
    """The record of a validated :class:`auvpf.config.Sensing`: a group that is absent is
    exact (rate 0 in spec: the truth at every tick); a group's rate defaults to the
    control rate."""
    spec = np.zeros((4, NSPEC))
    for g, name in enumerate(SENSOR_GROUPS):
        grp = getattr(sensing, name)
        if grp is None:
            continue
        spec[g, S_SIG : S_SIG + 3] = grp.sigmas()
        spec[g, S_BIAS : S_BIAS + 3] = grp.biases()
        spec[g, S_TAU : S_TAU + 3] = grp.taus()
        spec[g, S_RATE] = float(sensing.control_rate if grp.rate is None else grp.rate)
        spec[g, S_DROP] = float(grp.dropout)
    return SensorModel(spec, float(sensing.control_rate), float(sensing.delay), int(sensing.seed))


def new_sense_work(sm: SensorModel, nx: int) -> SenseWork:
    """Fresh buffers for a sampled run of a closed-loop state of nx entries."""
    nq = int(np.ceil(sm.delay * sm.rate + 1e-9)) + 2
    grp = np.zeros((4, NGRP))
    grp[:, G_KLAST] = -1.0
    return SenseWork(np.zeros(12), np.zeros(12), grp, np.zeros((nq, NQCOL)), np.zeros(NIQ, dtype=np.int64),
                     np.zeros(4), np.zeros(nx), np.zeros(nx))  # fmt: skip
