"""Mission kinds: the reference path and speed law of each, and their outcome metrics.

path_following
    The mission's own path (helix or line) with the speed law (13.44).
parking (section 13.6.1)
    The approach curve is the straight line through the parking point p_p along the
    parking orientation e_p = (cos theta_p cos psi_p, cos theta_p sin psi_p, -sin theta_p)
    (NED, theta positive nose up), parametrised by the signed distance from p_p:
    p_d(s) = p_p + s e_p, so s = 0 is the parking point. The virtual vessel moves with
    u0 = u0* (1 - exp(-chi1 d_ep)) exp(-chi2 d_e) (13.96), d_ep = |p_d(s) - p_p|, u0* > 0,
    so it runs towards p_p and stops there; the vehicle, which heads at the virtual
    vessel (gamma1, gamma2 -> 0), ends behind p_p on the line, pointing along e_p.
    A line is regular (13.14) unless vertical, which the parking pitch limit excludes;
    a line "pointing the wrong way" (the vehicle ahead of p_p or facing away) is not
    replaced by a curve: the initial path point is taken behind both the vehicle and p_p
    (see :func:`parking_window`) and, if the vehicle faces away from it, section 13.5's
    turn comes first. The applied disturbance fades near p_p (Parking.calm_radius).
waypoints (section 13.6.2)
    Straight legs through the waypoints, with circular arcs of the given radius at the
    corners (paths.chain_from_waypoints), s the arc length. The virtual vessel stops at
    the last waypoint: (13.96) with d_ep the path length left. As for parking, the
    applied disturbance fades near the last waypoint (Waypoints.calm_radius), where the
    vehicle stops (Remark 13.4: it could not hold a position against it)."""

from __future__ import annotations

import math
import re
from itertools import pairwise
from pathlib import Path
from typing import NamedTuple

import numpy as np

from auvpf.config import DEFAULT_CORNER_RADIUS, MAX_COORDINATE, MAX_WAYPOINTS, printable
from auvpf.controllers import speed
from auvpf.paths.geometry import CHAIN, LINE, chain_points, pack_path, path_eval
from auvpf.paths.waypoints import chain_from_waypoints, pack_chain, waypoint_turns

__all__ = [
    "MissionPath",
    "parking_direction",
    "mission_path",
    "search_window",
    "parking_metrics",
    "REACH_MARGIN",
    "waypoint_metrics",
    "DEFAULT_PARKING_SPEED",
    "DEFAULT_SIMULATION",
    "BUILT_NAMES",
    "default_config",
    "Points",
    "points_file_kind",
    "load_points",
    "parking_mission_mapping",
    "waypoints_mission_mapping",
]


class MissionPath(NamedTuple):
    kind: int  # paths.HELIX, LINE or CHAIN
    prm: np.ndarray
    u0_kind: int  # controller.U0_PATH, U0_PARK or U0_ARRIVE
    end_point: tuple  # p_p (parking) or the last waypoint, m; zeros for path following
    s_end: float  # path parameter of the end point
    calm: tuple  # (x, y, z, radius): disturbance fade (radius 0: none)
    s0: float | None  # s(t0) when given by the mission, None for 'auto'
    s_waypoints: np.ndarray | None  # s of every waypoint (waypoints)


def parking_direction(theta_p: float, psi_p: float) -> np.ndarray:
    """Unit vector of the parking orientation in NED (theta positive nose up)."""
    return np.array([math.cos(theta_p) * math.cos(psi_p), math.cos(theta_p) * math.sin(psi_p), -math.sin(theta_p)])


def mission_path(mission) -> MissionPath:
    """Pack the reference path and speed law of a mission."""
    s0 = None if mission.initial.s == "auto" else float(mission.initial.s)
    if mission.kind == "path_following":
        kind, prm = pack_path(mission.path)
        return MissionPath(kind, prm, speed.U0_PATH, (0.0, 0.0, 0.0), 0.0, (0.0, 0.0, 0.0, 0.0), s0, None)
    if mission.kind == "parking":
        pk = mission.parking
        e = parking_direction(pk.attitude[1], pk.attitude[2])
        prm = np.array([*pk.position, *e], dtype=np.float64)
        pp = tuple(float(v) for v in pk.position)
        return MissionPath(LINE, prm, speed.U0_PARK, pp, 0.0, (*pp, pk.calm_radius), s0, None)
    wp = mission.waypoints
    segs, s_wp = chain_from_waypoints(wp.points, wp.radius, wp.corners, start=mission.initial.position)
    last = tuple(float(v) for v in wp.points[-1])
    return MissionPath(
        CHAIN, pack_chain(segs), speed.U0_ARRIVE, last, float(s_wp[-1]), (*last, wp.calm_radius), s0, s_wp
    )


def _nearest_s(kind: int, prm: np.ndarray, point: np.ndarray, lo: float, hi: float) -> float:
    grid = np.linspace(lo, hi, 4001)
    if kind == CHAIN:
        pts = chain_points(prm, grid)
    else:
        pts = np.array([path_eval(kind, prm, s)[:3] for s in grid])
    i = int(np.argmin(np.linalg.norm(pts - point, axis=1)))
    return float(grid[i])


def search_window(mission, mp: MissionPath, position: np.ndarray) -> tuple[float, float]:
    """The range of s in which ``initial.s: auto`` looks for s(t0) (docs/controller.md):

    * helix: from the nearest path point s_c (searched within +-2 pi of the parameter
      at the vehicle's depth) to half a turn ahead, s_c + pi (behind, if u0* < 0);
    * line: from the foot of the perpendicular s_c to s_c + max(2 d_c, 20 m), d_c the
      distance to the line (behind, if u0* < 0);
    * waypoints: from the nearest point of the chain to max(2 d_c, 20 m) ahead, within
      the chain;
    * parking: with s_v the vehicle's position along the approach line (s = 0 at p_p),
      L = approach_length or max(20 m, d_0/2) (d_0 the distance to p_p) and
      W = max(2 d_c, 20 m): [min(s_v, -L - W), -L] when s_v < -L (a point ahead of the
      vehicle that leaves at least L of straight approach; the window reaches behind the
      vehicle when it would be shorter than W, where no point ahead may be far enough,
      a_e >= a_e^0), else [-L - W - (s_v + L), -L] (a point behind both p_p and the
      vehicle, which turns first if it faces away)."""
    if mission.kind == "parking":
        pp = np.asarray(mp.end_point)
        e = mp.prm[3:6]
        sv = float((position - pp) @ e)
        d0 = float(np.linalg.norm(position - pp))
        dc = float(np.linalg.norm((position - pp) - sv * e))
        L = mission.parking.approach_length or max(20.0, 0.5 * d0)
        if sv < -L:  # the vehicle is behind the approach zone: a point ahead of it, before -L,
            return min(sv, -L - max(2.0 * dc, 20.0)), -L  # or behind it when that leaves less than W
        return -L - max(2.0 * dc, 20.0) - (sv + L), -L  # a point behind p_p and the vehicle
    sign = 1.0 if mission.speed.u0_star > 0 else -1.0
    if mp.kind == LINE:
        p0, e = mp.prm[0:3], mp.prm[3:6]
        sc = float((position - p0) @ e)
        dc = float(np.linalg.norm((position - p0) - sc * e))
        w = max(2.0 * dc, 20.0)
        return (sc, sc + w) if sign > 0 else (sc - w, sc)
    if mp.kind == CHAIN:
        sc = _nearest_s(mp.kind, mp.prm, position, 0.0, mp.s_end)
        dc = float(np.linalg.norm(np.asarray(path_eval(mp.kind, mp.prm, sc)[:3]) - position))
        return sc, min(mp.s_end, sc + max(2.0 * dc, 20.0))
    # helix
    cz, dz = mp.prm[2], mp.prm[4]
    sm = (position[2] - cz) / dz if abs(dz) > 0 else 0.0
    sc = _nearest_s(mp.kind, mp.prm, position, sm - 2 * math.pi, sm + 2 * math.pi)
    return (sc, sc + math.pi) if sign > 0 else (sc - math.pi, sc)


# --------------------------------------------------------------------------- outcomes
def parking_metrics(result) -> dict:
    """Final errors of a parking run: position error |eta1 - p_p| (m), attitude errors
    theta - theta_p and psi - psi_p wrapped to (-pi, pi] (rad), and the speed |v1| (m/s),
    all at the last sample."""
    cols = {n: i for i, n in enumerate(result.columns)}
    last = result.trajectory[-1]
    pk = result.mission.parking
    pos = last[[cols["x"], cols["y"], cols["z"]]]
    dpsi = (last[cols["psi"]] - pk.attitude[2] + math.pi) % (2 * math.pi) - math.pi
    return {
        "final_position_error": float(np.linalg.norm(pos - np.asarray(pk.position))),
        "final_pitch_error": float(last[cols["theta"]] - pk.attitude[1]),
        "final_heading_error": float(dpsi),
        "final_roll": float(last[cols["phi"]]),
        "final_speed": float(np.linalg.norm(last[[cols["u"], cols["v"], cols["w"]]])),
        "t": float(last[cols["t"]]),
    }


REACH_MARGIN = 0.3
"""m: a waypoint is reached when the vehicle's closest approach to it is at most
delta_e + REACH_MARGIN (the look-ahead distance d_e settles at delta_e by design, and the
through corner curves pass each waypoint within it; issue 9, item 4)."""


def waypoint_metrics(result) -> dict:
    """Closest approach of the vehicle to each waypoint (m) and its time (s), over every
    accepted integration step (kept inside the compiled loop: ``result.peaks``, see
    :func:`auvpf.run.simulate.peak_figures`), and the distance to the last waypoint at the
    last saved sample (the final state).

    Waypoint i is looked for while the virtual vessel is between waypoints i-1 and i+1
    (s_{i-1} <= s <= s_{i+1}), so that a route that comes back near an earlier waypoint
    does not count twice. It is reached when its closest approach is at most its
    ``reached_within_m`` (a list, per waypoint): delta_e + :data:`REACH_MARGIN`, plus,
    with ``corners: cut``, the depth R (1/cos(a/2) - 1) by which the arc of its corner
    passes inside it by design, and for the last waypoint at least ``waypoints.end_within``
    when it is set; ``not_reached`` lists the
    indices of the others, and ``in_order`` means every waypoint reached, at increasing
    times. ``end_within_m`` is ``waypoints.end_within`` (null: unset) and ``arrived``
    whether the run ended there (at t_end, within end_within_m of the last waypoint)."""
    cols = {n: i for i, n in enumerate(result.columns)}
    last = result.trajectory[-1]
    pts = np.asarray(result.mission.waypoints.points, dtype=float)
    out = [dict(w) for w in result.peaks["waypoints"]]
    wp, base = result.mission.waypoints, float(result.mission.gains.delta_e + REACH_MARGIN)
    within = [base] * len(out)
    if wp.corners == "cut":  # the arc passes inside the waypoint by R (1/cos(a/2) - 1) by design
        for i, a, radius, _ in waypoint_turns(wp.points, wp.radius, wp.corners, result.mission.initial.position):
            within[i] = base + radius * (1.0 / math.cos(0.5 * a) - 1.0)
    if wp.end_within is not None:  # arriving within end_within of the last waypoint reaches it
        within[-1] = max(within[-1], float(wp.end_within))
    missed = [
        w["index"]
        for w, lim in zip(out, within, strict=True)
        if w["closest_approach"] is None or not w["closest_approach"] <= lim
    ]
    times = [w["t"] for w in out]
    in_order = not missed and all(a <= b for a, b in pairwise(times))
    final = float(np.linalg.norm(last[[cols["x"], cols["y"], cols["z"]]] - pts[-1]))
    return {
        "waypoints": out,
        "reached_within_m": within,
        "not_reached": missed,
        "in_order": in_order,
        "final_distance_to_last": final,
        "end_within_m": wp.end_within,
        "arrived": bool(getattr(result, "arrived", False)),
    }


# --------------------------------------------------------------------------- building missions
DEFAULT_PARKING_SPEED = {"law": "13.96", "u0_star": 2.0, "chi1": 0.1, "chi2": 0.5}


DEFAULT_SIMULATION = {"step": 0.002, "output_step": 0.1}


BUILT_NAMES = {"parking": "park-from-options", "waypoints": "waypoints-from-options"}
"""Default names (and output folders runs/NAME/) of the missions that auvpf park and auvpf
waypoints build from options: not those of the example missions (parking, waypoints), so
that a built run never takes an example's output folder."""


def default_config(kind: str, name: str) -> Path:
    """The shipped configs/<kind>/<name>.yaml (:mod:`auvpf.shipped`).
    FileNotFoundError if the installation lacks it."""
    from auvpf.shipped import data_root

    path = data_root() / "configs" / kind / f"{name}.yaml"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: default {kind[:-1]} file not found (auvpf is installed without its data)")
    return path


class Points(NamedTuple):
    points: list[list[float]]  # (x, y, z) of each waypoint, NED, m
    lines: list[int]  # the line of each point in its file


def _first_line(text: str) -> str:
    return next((ln.strip() for ln in text.splitlines() if ln.strip()), "")


def _csv_fields(line: str) -> list[str]:
    """The fields of one CSV line (quotes as CSV has them: ``"0","250"``), stripped."""
    import csv

    try:
        return [f.strip() for f in next(csv.reader([line]), [])]
    except csv.Error:
        return [f.strip() for f in line.split(",")]


def _is_csv(text: str) -> bool:
    return [f.replace(" ", "").lower() for f in _csv_fields(_first_line(text))] == ["x", "y", "z"]


_PLAIN_NUMBER = re.compile(r"(?a)^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")
"""A CSV field that is a number: plain decimal or scientific notation, ASCII digits only
(Python's float() also takes 6_0, inf, nan and other scripts' digits)."""


def _csv_problem(fields: list[str]) -> str | None:
    """What is wrong with the fields of a CSV row of waypoints, or None."""
    odd = [f for f in fields if f and not _PLAIN_NUMBER.match(f) and _float_or_none(f) is not None]
    if len(fields) == 3 and odd and all(_float_or_none(f) is not None for f in fields):
        return (f"{printable(repr(odd[0]))} is not a plain decimal number (expected three numbers x,y,z in "
                "decimal or scientific notation, such as 60, 6.0 or 6e1)")  # fmt: skip
    if len(fields) != 3 or not all(_PLAIN_NUMBER.match(f) for f in fields):
        return None  # the general message
    far = [float(f) for f in fields if abs(float(f)) > MAX_COORDINATE]
    if far:
        return f"coordinate {far[0]:g} m is beyond any route (expected |x|, |y|, |z| at most {MAX_COORDINATE:g} m)"
    return None


def _float_or_none(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def points_file_kind(text: str) -> str | None:
    """What a file given as waypoints holds, told apart by its content: ``"csv"`` (its
    first line that is not empty is the header ``x,y,z``), ``"yaml"`` (a YAML list),
    ``"mission"`` (a YAML mapping, or text that is not YAML or breaks a reading limit,
    which the mission loader then reports), or None when it cannot be told (for example
    numbers without the CSV header). Read within the limits of
    :func:`auvpf.config.parse_yaml`."""
    from auvpf.config import ConfigError, parse_yaml

    if _is_csv(text):
        return "csv"
    first = _first_line(text)
    try:
        data = parse_yaml(text, "points", "waypoints")
    except ConfigError:
        return None if "," in first and ":" not in first else "mission"
    if isinstance(data, list):
        return "yaml"
    if isinstance(data, dict):
        return "mission"
    return None


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def load_points(path: Path, text: str | None = None) -> Points:
    """Waypoints from a CSV file with the header line ``x,y,z`` or a YAML list of
    [x, y, z] (m, NED), with the line of each point, read within the limits of
    :func:`auvpf.config.read_text_file` and :func:`auvpf.config.parse_yaml` (``text``:
    the file's text, already read). Raises ValueError listing every problem, one line
    each, as ``FILE: line N: what is wrong (what was expected)``."""
    from auvpf.config import ConfigError, parse_yaml, read_text_file
    from auvpf.config.yamlfile import _display

    shown = _display(Path(path))  # as every message shows a file
    try:
        if text is None:
            text = read_text_file(path, "waypoints", "CSV" if Path(path).suffix.lower() == ".csv" else "YAML")
        data = None if _is_csv(text) else parse_yaml(text, shown, "waypoints")
    except ConfigError as exc:
        raise ValueError("\n".join(exc.messages)) from None
    problems: list[str] = []
    points: list[list[float]] = []
    lines: list[int] = []
    if data is None and _is_csv(text):
        rows = text.splitlines()
        start = next(i for i, ln in enumerate(rows) if ln.strip()) + 1  # the header's index, plus one
        for i, ln in enumerate(rows[start:], start=start + 1):
            ln = ln.strip()
            if not ln:
                continue
            parts = _csv_fields(ln)
            problem = _csv_problem(parts)
            if problem is not None:
                problems.append(f"{shown}: line {i}: {problem}")
                continue
            if len(parts) != 3 or not all(_PLAIN_NUMBER.match(p) and _float_or_none(p) is not None for p in parts):
                problems.append(f"{shown}: line {i}: expected three finite numbers x,y,z (got {printable(repr(ln))})")
                continue
            points.append([float(p) for p in parts])
            lines.append(i)
    elif isinstance(data, list):
        for i, value in enumerate(data):
            line = data.lines[i] if hasattr(data, "lines") else i + 1
            if not (isinstance(value, list) and len(value) == 3 and all(_is_number(v) for v in value)):
                got = printable(repr(list(value) if isinstance(value, list) else value))
                problems.append(f"{shown}: line {line}: expected [x, y, z], three finite numbers (got {got})")
                continue
            far = [float(v) for v in value if abs(v) > MAX_COORDINATE]
            if far:
                problems.append(f"{shown}: line {line}: coordinate {far[0]:g} m is beyond any route (expected |x|, "
                                f"|y|, |z| at most {MAX_COORDINATE:g} m)")  # fmt: skip
                continue
            points.append([float(v) for v in value])
            lines.append(line)
    else:
        problems.append(f"{shown}: line 1: not a points file: expected the CSV header 'x,y,z' or a YAML list of "
                        f"[x, y, z] (got {printable(repr(_first_line(text)[:40]))})")  # fmt: skip
    if not problems and len(points) < 2:
        problems.append(f"{shown}: at least two waypoints are needed (got {len(points)})")
    if not problems and len(points) > MAX_WAYPOINTS:
        problems.append(f"{shown}: line {lines[MAX_WAYPOINTS]}: more than {MAX_WAYPOINTS} waypoints (got "
                        f"{len(points)}; expected a route of at most {MAX_WAYPOINTS} points)")  # fmt: skip
    if problems:
        raise ValueError("\n".join(problems))
    return Points(points, lines)


def _common(name, kind, start, attitude, vehicle, gains, duration) -> dict:
    return {
        "name": name,
        "kind": kind,
        "vehicle": str(vehicle or default_config("vehicles", "stand-in")),
        "gains": str(gains or default_config("gains", "stand-in")),
        "initial": {"position": list(start), "attitude": list(attitude), "s": "auto"},
        "speed": dict(DEFAULT_PARKING_SPEED),
        "disturbance": {"preset": "chapter"},
        "simulation": {"duration": duration, **DEFAULT_SIMULATION},
    }


def parking_mission_mapping(start, attitude, target, heading, pitch=0.0, vehicle=None, gains=None,
                            duration=300.0, name=BUILT_NAMES["parking"]) -> dict:  # fmt: skip
    """A parking mission (section 13.6.1) as a mapping, with defaults from configs/."""
    m = _common(name, "parking", start, attitude, vehicle, gains, duration)
    m["parking"] = {"position": list(target), "attitude": [0.0, pitch, heading]}
    return m


def waypoints_mission_mapping(start, attitude, points, radius=DEFAULT_CORNER_RADIUS, vehicle=None, gains=None,
                              duration=None, name=BUILT_NAMES["waypoints"], corners="through",
                              end_within=None) -> dict:  # fmt: skip
    """A waypoints mission (section 13.6.2) as a mapping, with defaults from configs/.
    The default duration allows the route at 1.5 m/s plus 120 s."""
    if duration is None:
        pts = np.asarray([start, *points], dtype=float)
        duration = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)) / 1.5 + 120.0)
    m = _common(name, "waypoints", start, attitude, vehicle, gains, round(duration, 1))
    m["waypoints"] = {"points": [list(map(float, p)) for p in points], "radius": radius, "corners": corners}
    if end_within is not None:
        m["waypoints"]["end_within"] = end_within
    return m
