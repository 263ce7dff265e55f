"""Reference paths p_d(s) (13.13) with their first and second derivatives in s.

A path is packed as an integer kind and a float64 parameter array; both loops of the
controller need p_d, p_d' = dp_d/ds and p_d'' = d^2 p_d/ds^2 (reading-notes trap 6).
Earth frame NED, m; s in rad for a helix and in m for a line.

Kinds
-----
HELIX (0), prm = (cx, cy, cz, R, dz, a0, sign):
    p_d(s) = (cx + R cos a, cy + R sin a, cz + dz s),  a = a0 + sign s.
    |p_d'| = sqrt(R^2 + dz^2), horizontal part R: regular (13.14) for R > 0.
LINE (1), prm = (x0, y0, z0, ex, ey, ez) with (ex, ey, ez) a unit vector:
    p_d(s) = (x0, y0, z0) + s e;  |p_d'| = 1, horizontal part sqrt(ex^2 + ey^2),
    regular (13.14) unless vertical.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["HELIX", "LINE", "pack_path", "path_eval", "regularity"]

HELIX = 0
LINE = 1


def pack_path(path) -> tuple[int, np.ndarray]:
    """(kind, prm) for a :class:`auvpf.config.Helix` or :class:`auvpf.config.Line`."""
    if path.type == "helix":
        sign = 1.0 if path.turn == "clockwise" else -1.0
        cx, cy, cz = path.centre
        prm = [cx, cy, cz, path.radius, path.dz_per_rad, path.start_angle, sign]
        return HELIX, np.array(prm, dtype=np.float64)
    if path.type == "line":
        d = np.asarray(path.end, float) - np.asarray(path.start, float)
        e = d / np.linalg.norm(d)
        return LINE, np.array([*path.start, *e], dtype=np.float64)
    raise ValueError(f"unknown path type {path.type!r}")


@njit(cache=True)
def path_eval(kind, prm, s):
    """(p_d, p_d', p_d'') at s as a 9-tuple (xd, yd, zd, xd', yd', zd', xd'', yd'', zd'')."""
    if kind == HELIX:
        R, dz, sg = prm[3], prm[4], prm[6]
        a = prm[5] + sg * s
        ca, sa = math.cos(a), math.sin(a)
        return (
            prm[0] + R * ca, prm[1] + R * sa, prm[2] + dz * s,
            -R * sg * sa, R * sg * ca, dz,
            -R * ca, -R * sa, 0.0,
        )  # fmt: skip
    # LINE
    return (
        prm[0] + s * prm[3], prm[1] + s * prm[4], prm[2] + s * prm[5],
        prm[3], prm[4], prm[5],
        0.0, 0.0, 0.0,
    )  # fmt: skip


def regularity(kind: int, prm: np.ndarray) -> dict:
    """The constants of Assumption 13.1 (13.14): a3 = |p_d'| and a2 = |(x_d', y_d')|,
    their minimum and maximum over s (both are constant for these kinds)."""
    if kind == HELIX:
        a3 = math.hypot(prm[3], prm[4])
        a2 = abs(prm[3])
    else:
        a3 = 1.0
        a2 = math.hypot(prm[3], prm[4])
    return {"a3_min": a3, "a3_max": a3, "a2_min": a2, "a2_max": a2}
