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
    "regularity", "path_distance", "chain_from_waypoints", "pack_chain", "Segment",
    "CORNER_MODES", "START_AT_FIRST", "corner_turn", "corner_reach", "waypoint_turns",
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


@njit(cache=True, error_model="numpy")
def _helix_distance(prm, x, y, z, s):
    """Distance from (x, y, z) to the nearest point of the whole helix, m: Newton's method
    on g(s) = (p_d(s) - p) . p_d'(s) = 0 from the parameters of the vehicle's bearing
    about the axis (and the opposite bearing) on the turn nearest its depth (dz != 0;
    else nearest s) and the turns either side, the smallest of the minima."""
    cx, cy, cz, R, dz, a0, sg = prm[0], prm[1], prm[2], prm[3], prm[4], prm[5], prm[6]
    two_pi = 2.0 * math.pi
    ref = (z - cz) / dz if dz != 0.0 else s
    best = math.inf
    rho = math.hypot(x - cx, y - cy)
    # the opposite bearing is at least R + rho away horizontally, the own bearing at most
    # sqrt((R - rho)^2 + (pi dz)^2) on its nearest turn: look there only when that can win
    sides = 1 if 4.0 * R * rho > (math.pi * dz) ** 2 else 2
    for side in range(sides):
        bearing = math.atan2(y - cy, x - cx) + side * math.pi
        s_b = sg * (bearing - a0)  # a parameter whose point lies on that bearing
        k0 = math.floor((ref - s_b) / two_pi + 0.5)
        for dk in range(-1, 2):
            u = s_b + (k0 + dk) * two_pi
            for _ in range(12):
                a = a0 + sg * u
                ca, sa = math.cos(a), math.sin(a)
                ex, ey, ez = cx + R * ca - x, cy + R * sa - y, cz + dz * u - z
                g = ex * (-R * sg * sa) + ey * (R * sg * ca) + ez * dz
                h = R * R + dz * dz - R * (ex * ca + ey * sa)
                if h <= 0.0:  # not locally convex: a bounded gradient step instead
                    step = -0.5 * math.copysign(1.0, g) * min(abs(g), 1.0)
                else:
                    step = -g / h
                    step = max(-1.0, min(1.0, step))
                u += step
                if abs(step) < 1e-13 * (1.0 + abs(u)):
                    break
            a = a0 + sg * u
            ex, ey, ez = cx + R * math.cos(a) - x, cy + R * math.sin(a) - y, cz + dz * u - z
            best = min(best, math.sqrt(ex * ex + ey * ey + ez * ez))
    return best


@njit(cache=True, error_model="numpy")
def _segment_distance(prm, o, x, y, z):
    """Distance from (x, y, z) to segment ``o`` (offset in prm) of a CHAIN, bounded by
    its ends, m."""
    length = prm[o + 2] - prm[o + 1]
    if prm[o] == SEG_ARC:
        R = prm[o + 6]
        qx, qy, qz = x - prm[o + 3], y - prm[o + 4], z - prm[o + 5]
        qa = qx * prm[o + 7] + qy * prm[o + 8] + qz * prm[o + 9]
        qb = qx * prm[o + 10] + qy * prm[o + 11] + qz * prm[o + 12]
        q2 = qx * qx + qy * qy + qz * qz
        g = math.atan2(qb, qa)
        if 0.0 <= g <= length / R:
            rho = math.sqrt(qa * qa + qb * qb)
            return math.sqrt(max(0.0, (rho - R) ** 2 + q2 - rho * rho))
        best = math.inf
        for gg in (0.0, length / R):  # the nearer end
            ex = prm[o + 3] + R * (math.cos(gg) * prm[o + 7] + math.sin(gg) * prm[o + 10]) - x
            ey = prm[o + 4] + R * (math.cos(gg) * prm[o + 8] + math.sin(gg) * prm[o + 11]) - y
            ez = prm[o + 5] + R * (math.cos(gg) * prm[o + 9] + math.sin(gg) * prm[o + 12]) - z
            best = min(best, math.sqrt(ex * ex + ey * ey + ez * ez))
        return best
    qx, qy, qz = x - prm[o + 3], y - prm[o + 4], z - prm[o + 5]
    u = max(0.0, min(length, qx * prm[o + 6] + qy * prm[o + 7] + qz * prm[o + 8]))
    ex, ey, ez = qx - u * prm[o + 6], qy - u * prm[o + 7], qz - u * prm[o + 8]
    return math.sqrt(ex * ex + ey * ey + ez * ez)


@njit(cache=True, error_model="numpy")
def path_distance(kind, prm, pos, s, out):
    """out[i] = distance from pos[i] (x, y, z, m) to the nearest point of the path, m:
    the whole helix, the whole line, or a CHAIN from its first segment's start to its
    last segment's end. s[i] (the path parameter of the virtual vessel) only seeds the
    search on a helix without climb. Compiled, one pass, no allocation."""
    for i in range(pos.shape[0]):
        x, y, z = pos[i, 0], pos[i, 1], pos[i, 2]
        if kind == HELIX:
            out[i] = _helix_distance(prm, x, y, z, s[i])
        elif kind == LINE:
            qx, qy, qz = x - prm[0], y - prm[1], z - prm[2]
            u = qx * prm[3] + qy * prm[4] + qz * prm[5]
            ex, ey, ez = qx - u * prm[3], qy - u * prm[4], qz - u * prm[5]
            out[i] = math.sqrt(ex * ex + ey * ey + ez * ez)
        else:
            best = math.inf
            for k in range(int(prm[0])):
                best = min(best, _segment_distance(prm, 1 + SEG_STRIDE * k, x, y, z))
            out[i] = best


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


CORNER_MODES = ("through", "cut")
"""``through``: the corner curve passes through the waypoint; ``cut``: one arc tangent to
both legs, which cuts inside the waypoint by R (1/cos(a/2) - 1)."""

START_AT_FIRST = 0.5
"""m: a start closer than this to waypoint 0 is at it (no lead-in leg)."""


def corner_turn(d_in, d_out) -> float:
    """Turn angle a at a corner from the unit direction ``d_in`` to ``d_out``, rad."""
    return math.acos(float(np.clip(np.dot(d_in, d_out), -1.0, 1.0)))


def through_phi(a: float) -> float:
    """phi of the corner curve through the waypoint (see :func:`chain_from_waypoints`):
    cos(phi) = (1 + cos(a/2))/2, rad."""
    return math.acos(0.5 * (1.0 + math.cos(0.5 * a)))


def corner_reach(a: float, corners: str) -> float:
    """Length of each leg that the corner curve of radius 1 m and turn a takes, m per m of
    radius: cut, tan(a/2); through, 2 sin(phi) + sin(a/2)."""
    if corners == "cut":
        return math.tan(0.5 * a)
    return 2.0 * math.sin(through_phi(a)) + math.sin(0.5 * a)


def _arc(s: float, x: np.ndarray, t: np.ndarray, m: np.ndarray, R: float, ang: float):
    """The arc of radius R from x, tangent t, turning by ang towards the unit normal m:
    (segment, end point, end tangent). In the form of CHAIN: centre c = x + R m,
    a = -m, b = t."""
    c = x + R * m
    seg = Segment(SEG_ARC, s, s + R * ang, (*c, R, *(-m), *t))
    cg, sg = math.cos(ang), math.sin(ang)
    return seg, c + R * (-cg * m + sg * t), sg * m + cg * t


def _route(points, start, min_horizontal: float = 1e-3):
    """The corner points of a waypoints route: (P, off, d, lengths, name), P the points
    (the start first when it is farther than START_AT_FIRST from waypoint 0: off = 1,
    else off = 0), d the unit direction and lengths the length of each leg, m, and
    name(j) the name of P[j] in messages. Raises ValueError for a repeated point or a
    vertical leg (Assumption 13.1, 13.14)."""
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or len(P) < 2:
        raise ValueError("need at least two waypoints of three coordinates each")
    off = 1 if start is not None and float(np.linalg.norm(np.asarray(start, float) - P[0])) > START_AT_FIRST else 0
    if off:
        P = np.vstack([np.asarray(start, dtype=float), P])

    def name(j: int) -> str:
        return "the start" if j < off else f"waypoint {j - off}"

    legs = np.diff(P, axis=0)
    lengths = np.linalg.norm(legs, axis=1)
    for i, (leg, length) in enumerate(zip(legs, lengths)):
        if length == 0.0:
            raise ValueError(f"{name(i + 1)} repeats {name(i)} (expected distinct consecutive points)")
        if math.hypot(leg[0], leg[1]) / length < min_horizontal:
            raise ValueError(
                f"the leg from {name(i)} to {name(i + 1)} is vertical, which breaks "
                "Assumption 13.1 (13.14) (expected a horizontal component)"
            )
    return P, off, legs / lengths[:, None], lengths, name


def _corners(points, radius: float, corners: str, start, min_horizontal: float = 1e-3):
    """The route of :func:`_route` with, at every corner P[j], its turn angle turn[j]
    (rad) and the length reach[j] (m) that its curve takes of each leg (0: a sharp
    corner). The corner at waypoint 0 after a lead-in leg from the start takes at most
    the lead-in: its radius is the smaller of ``radius`` and what fits (the user drew
    no lead-in to fit it to). Raises ValueError for a reversal or a radius too big for
    the legs the user gave."""
    if corners not in CORNER_MODES:
        raise ValueError(f"unknown corner mode {corners!r} (expected one of {', '.join(CORNER_MODES)})")
    P, off, d, lengths, name = _route(points, start, min_horizontal)
    n = len(P)
    turn = np.zeros(n)
    reach = np.zeros(n)  # tangent length T of the corner at P[j], m
    for j in range(1, n - 1):
        a = corner_turn(d[j - 1], d[j])
        turn[j] = a
        if a > math.pi - 1e-3:
            raise ValueError(
                f"{name(j)}: the path reverses there (a turn of {math.degrees(a):.2f} degrees; "
                "expected a turn of less than 180 degrees: add a waypoint to the side)"
            )
        if radius <= 0.0 or a <= 1e-9:
            continue
        reach[j] = radius * corner_reach(a, corners)
        room_in = lengths[j - 1] if j == 1 else 0.5 * lengths[j - 1]
        room_out = lengths[j] if j == n - 2 else 0.5 * lengths[j]
        room = min(room_in, room_out)
        if j == off == 1:
            reach[j] = min(reach[j], room)
        elif reach[j] > room * (1.0 + 1e-12):
            fit = room / corner_reach(a, corners)
            raise ValueError(
                f"{name(j)}: a corner radius of {radius:g} m does not fit its legs: the {corners} corner "
                f"turn of {math.degrees(a):.1f} degrees takes {reach[j]:.4g} m of each leg, and the "
                f"legs allow {room:.4g} m (expected a radius of at most {fit:.4g} m, or longer legs)"
            )
    return P, off, d, lengths, name, turn, reach


def waypoint_turns(points, radius: float, corners: str = "through", start=None) -> list[tuple[int, float, float]]:
    """(waypoint index, turn angle in rad, corner radius in m) of every corner of the
    route of :func:`chain_from_waypoints` (waypoint 0 too when the route has a lead-in
    leg; its radius may be smaller than ``radius``, see :func:`_corners`)."""
    P, off, _, _, _, turn, reach = _corners(points, radius, corners, start)
    return [
        (j - off, float(turn[j]), float(reach[j] / corner_reach(turn[j], corners)) if reach[j] > 0.0 else 0.0)
        for j in range(1, len(P) - 1)
    ]


def chain_from_waypoints(points, radius: float, corners: str = "through",
                         start=None, min_horizontal: float = 1e-3):  # fmt: skip
    """The path of a waypoints mission (section 13.6.2): straight legs through ``points``
    (N x 3, NED, m) in order, with a regular corner curve of radius ``radius`` (m) at
    every interior waypoint (none when radius is 0: a sharp corner), s the arc length.

    ``start`` (the vehicle's initial position, m), when given and farther than
    :data:`START_AT_FIRST` from waypoint 0, adds a lead-in leg from it to waypoint 0,
    which then is a corner too; s = 0 is then the start.

    Corner curves (``corners``), in the plane of the two legs, turn a = the angle between
    the legs:

    * ``through`` (default): four arcs of radius R, so that the path passes through the
      waypoint: from the point A = P - T d_in of the incoming leg, an arc turning outwards
      by phi, then one turning inwards by phi + a/2, which reaches the waypoint P with the
      tangent along the bisector of the legs; then the mirror image, to B = P + T d_out,
      with cos(phi) = (1 + cos(a/2))/2 (no net sideways shift over each half) and
      T = R (2 sin(phi) + sin(a/2)). The path is regular (|p_d'| = 1, Assumption 13.1,
      13.14), with p_d' continuous and p_d'' piecewise constant in magnitude 1/R.
    * ``cut``: one arc tangent to both legs, T = R tan(a/2), whose middle lies
      R (1/cos(a/2) - 1) inside the waypoint.

    Each corner may take at most half of a leg between two corners, or the whole of a
    leg to the start or to the last waypoint; the corner after the lead-in takes at most
    the lead-in (its radius shrinks to fit: :func:`_corners`). Returns (segments, s_at_waypoint).
    Raises ValueError naming the waypoint: a vertical leg or a repeated point, a path
    that reverses (a turn of 180 degrees, at any radius), a radius too big for its legs
    (with the largest that fits), a curve that turns through the vertical (Assumption
    13.1)."""
    P, off, d, lengths, name, turn, reach = _corners(points, radius, corners, start, min_horizontal)
    n = len(P)
    segs: list[Segment] = []
    s = 0.0
    s_pt = [0.0]  # s of P[j]
    for i in range(n - 1):
        p0 = P[i] + reach[i] * d[i]
        seg_len = lengths[i] - reach[i] - reach[i + 1]
        segs.append(Segment(SEG_LINE, s, s + seg_len, (*p0, *d[i], 0.0, 0.0, 0.0, 0.0)))
        s += seg_len
        j = i + 1
        if j == n - 1 or reach[j] == 0.0:
            s_pt.append(s)
            continue
        a = turn[j]
        R = reach[j] / corner_reach(a, corners)
        n_in = d[j] - (d[j] @ d[j - 1]) * d[j - 1]
        n_in /= np.linalg.norm(n_in)
        x = P[j] - reach[j] * d[j - 1]
        if corners == "cut":
            seg, _, _ = _arc(s, x, d[j - 1], n_in, R, a)
            segs.append(seg)
            s_pt.append(s + 0.5 * R * a)
            s = seg.s1
            continue
        phi = through_phi(a)
        t = d[j - 1]
        m = n_in  # inward normal, perpendicular to t in the plane of the corner
        for k, (sense, ang) in enumerate(((-1.0, phi), (1.0, phi + 0.5 * a), (1.0, phi + 0.5 * a), (-1.0, phi))):
            seg, x, t_new = _arc(s, x, t, sense * m, R, ang)
            m = sense * (math.cos(ang) * (sense * m) - math.sin(ang) * t)  # still inward
            t = t_new
            segs.append(seg)
            s = seg.s1
            if k == 1:
                s_pt.append(s)
    prm = pack_chain(segs)
    reg = regularity(CHAIN, prm)
    if reg["a2_min"] < min_horizontal:
        for k, sg in enumerate(segs):
            if sg.type == SEG_ARC and regularity(CHAIN, pack_chain([sg]))["a2_min"] < min_horizontal:
                j = int(np.searchsorted(np.asarray(s_pt), 0.5 * (sg.s0 + sg.s1)))
                raise ValueError(
                    f"{name(min(max(j, 1), n - 2))}: the corner curve turns through the vertical, which breaks "
                    "Assumption 13.1 (13.14) (expected a smaller radius or a gentler climb)"
                )
    return segs, np.array(s_pt[off:])
