"""Reference paths p_d(s) (13.13) with their first and second derivatives in s.

A path is packed as an integer kind and a float64 parameter array; both loops of the
controller need p_d, p_d' = dp_d/ds and p_d'' = d^2 p_d/ds^2 (docs/reading-notes.md, trap 6).
Earth frame NED, m; s in rad for a helix and in m for a line.

Kinds
-----
HELIX (0), prm = (cx, cy, cz, R, dz, a0, sign):
    p_d(s) = (cx + R cos a, cy + R sin a, cz + dz s),  a = a0 + sign s.
    |p_d'| = sqrt(R^2 + dz^2), horizontal part R: regular (13.14) for R > 0.
LINE (1), prm = (x0, y0, z0, ex, ey, ez) with (ex, ey, ez) a unit vector:
    p_d(s) = (x0, y0, z0) + s e;  |p_d'| = 1, horizontal part sqrt(ex^2 + ey^2),
    regular (13.14) unless vertical.
CHAIN (2), regular segments joined end to end (section 13.6.2), s the arc length:
    prm = (n, seg_0, ..., seg_{n-1}), each seg of SEG_STRIDE floats
    (type, s0, s1, ten parameters):
    line (type 0): (p0 (3), e (3), unused (4)): p_d = p0 + (s - s0) e;
    arc  (type 1): (c (3), R, a (3), b (3)): p_d = c + R (cos g a + sin g b),
                   g = (s - s0)/R, with a, b orthonormal.
    The segment that holds s is the first with s < s1 (the last one extends past its
    end, the first before its start): when the virtual vessel reaches a segment's end,
    s runs on and the segment changes; p_d is continuous, p_d' jumps at a sharp corner.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

__all__ = [
    "HELIX", "LINE", "CHAIN", "SEG_STRIDE", "pack_path", "path_eval", "path_segment",
    "regularity", "chain_from_waypoints", "pack_chain", "Segment",
]  # fmt: skip

HELIX = 0
LINE = 1
CHAIN = 2
SEG_STRIDE = 13
SEG_LINE, SEG_ARC = 0, 1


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


@njit(cache=True, error_model="numpy")
def path_segment(kind, prm, s):
    """Index of the segment of a CHAIN that holds s (0 for the other kinds)."""
    if kind != CHAIN:
        return 0
    n = int(prm[0])
    for k in range(n - 1):
        if s < prm[1 + SEG_STRIDE * k + 2]:
            return k
    return n - 1


@njit(cache=True, error_model="numpy")
def path_eval(kind, prm, s):
    """(p_d, p_d', p_d'') at s as a 9-tuple (xd, yd, zd, xd', yd', zd', xd'', yd'', zd'')."""
    if kind == CHAIN:
        o = 1 + SEG_STRIDE * path_segment(kind, prm, s)
        ds = s - prm[o + 1]
        if prm[o] == SEG_ARC:
            R = prm[o + 6]
            g = ds / R
            cg, sg = math.cos(g), math.sin(g)
            a0, a1, a2 = prm[o + 7], prm[o + 8], prm[o + 9]
            b0, b1, b2 = prm[o + 10], prm[o + 11], prm[o + 12]
            return (
                prm[o + 3] + R * (cg * a0 + sg * b0),
                prm[o + 4] + R * (cg * a1 + sg * b1),
                prm[o + 5] + R * (cg * a2 + sg * b2),
                -sg * a0 + cg * b0, -sg * a1 + cg * b1, -sg * a2 + cg * b2,
                -(cg * a0 + sg * b0) / R, -(cg * a1 + sg * b1) / R, -(cg * a2 + sg * b2) / R,
            )  # fmt: skip
        return (
            prm[o + 3] + ds * prm[o + 6], prm[o + 4] + ds * prm[o + 7], prm[o + 5] + ds * prm[o + 8],
            prm[o + 6], prm[o + 7], prm[o + 8],
            0.0, 0.0, 0.0,
        )  # fmt: skip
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
    their minimum and maximum over s (constant for a helix and a line; for a chain, over
    every segment, sampled densely on arcs)."""
    if kind == HELIX:
        a3 = math.hypot(prm[3], prm[4])
        a2 = abs(prm[3])
        return {"a3_min": a3, "a3_max": a3, "a2_min": a2, "a2_max": a2}
    if kind == LINE:
        a2 = math.hypot(prm[3], prm[4])
        return {"a3_min": 1.0, "a3_max": 1.0, "a2_min": a2, "a2_max": a2}
    a2s = []
    for k in range(int(prm[0])):
        o = 1 + SEG_STRIDE * k
        for s in np.linspace(prm[o + 1], prm[o + 2], 65 if prm[o] == SEG_ARC else 2):
            P = path_eval(kind, prm, min(s, prm[o + 2] - 1e-12) if k < int(prm[0]) - 1 else s)
            a2s.append(math.hypot(P[3], P[4]))
    return {"a3_min": 1.0, "a3_max": 1.0, "a2_min": min(a2s), "a2_max": max(a2s)}


class Segment(NamedTuple):
    """One regular segment of a chain, in Python form (see CHAIN)."""

    type: int  # SEG_LINE or SEG_ARC
    s0: float
    s1: float
    params: tuple  # 10 floats


def pack_chain(segments: list[Segment]) -> np.ndarray:
    prm = np.zeros(1 + SEG_STRIDE * len(segments))
    prm[0] = len(segments)
    for k, sg in enumerate(segments):
        o = 1 + SEG_STRIDE * k
        prm[o], prm[o + 1], prm[o + 2] = sg.type, sg.s0, sg.s1
        prm[o + 3 : o + 13] = sg.params
    return prm


def chain_from_waypoints(points, radius: float = 0.0, min_horizontal: float = 1e-3):
    """Straight legs through ``points`` (N x 3, NED, m), with circular arcs of ``radius``
    (m) tangent to both legs at every corner when radius > 0 (each arc's radius is
    reduced where the legs are too short to hold it: the tangent length R tan(a/2) is at
    most half of either leg).

    Returns (segments, s_at_waypoint). Raises ValueError naming the waypoint index of a
    leg that is vertical, of zero length, or of an arc that breaks Assumption 13.1."""
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or len(P) < 2:
        raise ValueError("need at least two waypoints of three coordinates each")
    legs = np.diff(P, axis=0)
    lengths = np.linalg.norm(legs, axis=1)
    for i, (leg, length) in enumerate(zip(legs, lengths)):
        if length == 0.0:
            raise ValueError(f"waypoint {i + 1} repeats waypoint {i} (expected distinct consecutive points)")
        if math.hypot(leg[0], leg[1]) / length < min_horizontal:
            raise ValueError(
                f"the leg from waypoint {i} to waypoint {i + 1} is vertical, which breaks "
                "Assumption 13.1 (13.14) (expected a horizontal component)"
            )
    d = legs / lengths[:, None]
    # tangent length at each interior corner
    tang = np.zeros(len(P))
    radii = np.zeros(len(P))
    for i in range(1, len(P) - 1):
        cosang = float(np.clip(d[i - 1] @ d[i], -1.0, 1.0))
        ang = math.acos(cosang)
        if radius > 0.0 and ang > 1e-9:
            if ang > math.pi - 1e-6:
                raise ValueError(f"waypoint {i}: the path reverses there (expected a turn of less than 180 degrees)")
            t = radius * math.tan(ang / 2.0)
            t = min(t, 0.5 * lengths[i - 1], 0.5 * lengths[i])
            tang[i] = t
            radii[i] = t / math.tan(ang / 2.0)
    segs: list[Segment] = []
    s = 0.0
    s_wp = [0.0]
    for i in range(len(P) - 1):
        start = P[i] + tang[i] * d[i]
        end_len = lengths[i] - tang[i] - tang[i + 1]
        segs.append(Segment(SEG_LINE, s, s + end_len, (*start, *d[i], 0.0, 0.0, 0.0, 0.0)))
        s += end_len
        if i + 1 < len(P) - 1 and radii[i + 1] > 0.0:
            R = radii[i + 1]
            ang = math.acos(float(np.clip(d[i] @ d[i + 1], -1.0, 1.0)))
            A = P[i + 1] - tang[i + 1] * d[i]
            n_in = d[i + 1] - (d[i + 1] @ d[i]) * d[i]
            n_in /= np.linalg.norm(n_in)
            c = A + R * n_in
            segs.append(Segment(SEG_ARC, s, s + R * ang, (*c, R, *(-n_in), *d[i])))
            s_wp.append(s + 0.5 * R * ang)
            s += R * ang
        else:
            s_wp.append(s)
    prm = pack_chain(segs)
    reg = regularity(CHAIN, prm)
    if reg["a2_min"] < min_horizontal:
        for k, sg in enumerate(segs):
            if sg.type == SEG_ARC:
                sub = pack_chain([sg])
                if regularity(CHAIN, sub)["a2_min"] < min_horizontal:
                    corner = 1 + sum(1 for x in segs[:k] if x.type == SEG_ARC)
                    raise ValueError(
                        f"waypoint {corner}: the corner arc turns through the vertical, which breaks "
                        "Assumption 13.1 (13.14) (expected a smaller radius or a gentler climb)"
                    )
    return segs, np.array(s_wp)
