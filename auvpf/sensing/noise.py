"""Counter-based noise: a deviate is a pure function of integers, (seed, stream, j), with
no generator state (splitmix64 hashes, Box-Muller). So the noise repeats bit for bit,
does not depend on the integrator, the chunking, the output step or the batch workers,
and is the same for every controller: the measurement noise depends on (seed, update
index) only, never on the state (common random numbers in ``auvpf compare``)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["K_WHITE", "K_BIAS", "K_DROP", "K_BIAS0", "stream", "splitmix64", "uniform", "gauss"]

# the kinds of stream of a group's axis: white noise, bias innovation, dropout, initial bias
K_WHITE, K_BIAS, K_DROP, K_BIAS0 = range(4)


@njit(cache=True, inline="always")
def stream(group, kind, axis):
    """The stream of (group, kind, axis): 16 group + 4 kind + axis."""
    return 16 * group + 4 * kind + axis


@njit(cache=True, inline="always")
def splitmix64(z):
    """The splitmix64 finaliser (Steele, Lea and Flood, OOPSLA 2014) of a uint64, modulo 2^64."""
    z = z + np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@njit(cache=True)
def uniform(seed, stream, j):
    """A uniform deviate in (0, 1), 53 bits, of the integers (seed, stream, j) >= 0."""
    h = splitmix64(np.uint64(seed) * np.uint64(0x100000001B3) ^ np.uint64(stream))
    h = splitmix64(h ^ np.uint64(j))
    return float((h >> np.uint64(11)) + np.uint64(1)) * (1.0 / 9007199254740994.0)


@njit(cache=True)
def gauss(seed, stream, j):
    """A standard normal deviate of (seed, stream, j): Box-Muller on the uniforms of the
    streams 2 stream and 2 stream + 1."""
    u1 = uniform(seed, 2 * stream, j)
    u2 = uniform(seed, 2 * stream + 1, j)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)
