"""Mission kinds: turn first (section 13.5), parking (13.6.1) and waypoints (13.6.2)."""

import math
import re

import numpy as np
import pytest

from auvpf.config import DEFAULT_CORNER_RADIUS, ConfigError, load_mission, mission_from_mapping, resolved_mission_dict
from auvpf.controllers import interface
from auvpf.run import missions, simulate
from helpers import ROOT

MISSIONS = ROOT / "missions"


def _col(r, name):
    return r.trajectory[:, list(r.columns).index(name)]


@pytest.fixture(scope="module")
def turn_first():
    return simulate.run(load_mission(MISSIONS / "helix-turn-first.yaml"))


@pytest.fixture(scope="module")
def parking():
    return simulate.run(load_mission(MISSIONS / "parking.yaml"))


@pytest.fixture(scope="module")
def waypoints():
    return simulate.run(load_mission(MISSIONS / "waypoints.yaml"))


# ---------------------------------------------------------------- turn first
def test_facing_away_start_is_infeasible_and_turns_first(turn_first):
    r = turn_first
    rule = [c for c in r.feasibility if c["name"].startswith("start rule")][0]
    assert not rule["holds"]
    phase = _col(r, "phase")
    assert phase[0] == interface.TURN and phase[-1] == interface.FOLLOW
    assert r.switch_time is not None and 5.0 < r.switch_time < 60.0
    # surge off while turning (section 13.5)
    t = _col(r, "t")
    assert np.all(_col(r, "tau_u")[t < r.switch_time - 0.05] == 0.0)
    # phase changes once
    assert np.count_nonzero(np.diff(phase)) == 1


def test_turn_first_ends_on_the_helix(turn_first):
    r = turn_first
    assert r.status == "ok", r.reason
    steady = _col(r, "t") >= 240.0
    assert _col(r, "d_e")[steady].max() < 1.0
    for name in ("gamma1", "gamma2", "phi"):
        assert np.abs(_col(r, name)[steady]).max() < 0.1, name


def test_feasible_start_follows_at_once():
    m = load_mission(MISSIONS / "helix.yaml")
    m = m.model_copy(update={"simulation": m.simulation.model_copy(update={"duration": 1.0})})
    r = simulate.run(m)
    assert r.switch_time is None and np.all(_col(r, "phase") == interface.FOLLOW)
    names = {c["equation"] + " " + c["name"]: c for c in r.feasibility}
    assert names["13.40 d_e >= d_e*"]["holds"] and names["13.45 |gamma| < pi/2"]["holds"]
    # the chapter's own case misses the proof's sufficient condition sigma2 > 2 k1 (13.77)
    assert not names["13.77 sigma2 > 2 k1"]["holds"]
    assert names["13.77 sigma2 > 2 k1"]["value"] == pytest.approx(2 * (2 + 0.85 * 70) / (0.85 * 215))


# ---------------------------------------------------------------- parking
def test_parking_ends_at_the_pose(parking):
    r = parking
    assert r.status == "ok", r.reason
    out = missions.parking_metrics(r)
    delta_e = r.mission.gains.delta_e
    assert out["final_position_error"] <= delta_e + 0.5
    assert abs(out["final_heading_error"]) < 0.1
    assert abs(out["final_pitch_error"]) < 0.1
    assert out["final_speed"] < 0.05


def test_parking_approach_is_the_line_through_the_pose(parking):
    r = parking
    pk = r.mission.parking
    e = missions.parking_direction(pk.attitude[1], pk.attitude[2])
    pd = r.trajectory[:, [list(r.columns).index(n) for n in ("x_d", "y_d", "z_d")]]
    off = pd - np.asarray(pk.position)
    np.testing.assert_allclose(off - np.outer(off @ e, e), 0.0, atol=1e-9)
    assert r.initial_s < 0.0  # the initial path point is behind the parking point
    assert np.all(np.diff(_col(r, "s")) >= -1e-12)  # the virtual vessel moves towards it


def test_parking_roll_is_refused(tmp_path):
    data = resolved_mission_dict(load_mission(MISSIONS / "parking.yaml"))
    data["parking"]["attitude"] = [0.1, 0.0, 0.0]
    with pytest.raises(ConfigError) as exc:
        mission_from_mapping(data, tmp_path / "p.yaml")
    assert "phi_p must be 0" in exc.value.messages[0]


# ---------------------------------------------------------------- waypoints
def test_waypoints_are_passed_in_order_and_the_run_ends_at_the_last(waypoints):
    r = waypoints
    assert r.status == "ok", r.reason
    out = missions.waypoint_metrics(r)
    assert out["in_order"]
    for w in out["waypoints"]:  # through every waypoint, the first one too (the lead-in leg)
        assert w["closest_approach"] is not None and w["closest_approach"] < 0.2 + 0.3, w
    assert out["final_distance_to_last"] < 2.0


def test_in_order_means_every_waypoint_reached_in_order(waypoints, tmp_path):
    """A waypoint is reached within delta_e + 0.3 m (missions.REACH_MARGIN); a run that
    stops before the last one is not 'in order' (before: 'in order' with the last
    waypoint 18 m away)."""
    out = missions.waypoint_metrics(waypoints)
    assert out["not_reached"] == [] and out["reached_within_m"] == [0.2 + missions.REACH_MARGIN] * 6
    pts = [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0, 40.0, 2.0]]
    m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], pts, 4.0, VEHICLE, GAINS, duration=40.0)
    r = simulate.run(mission_from_mapping(m, tmp_path / "short.yaml"))
    assert r.status == "ok", r.reason
    out = missions.waypoint_metrics(r)
    times = [w["t"] for w in out["waypoints"]]
    assert times == sorted(times)  # increasing times alone are not enough
    assert out["waypoints"][2]["closest_approach"] > 5.0 and out["not_reached"] == [2] and not out["in_order"]


def test_switching_rule_segments_advance_and_states_carry_over(waypoints):
    r = waypoints
    seg = _col(r, "segment")
    assert seg[0] == 0 and seg[-1] == seg.max()
    assert np.all(np.diff(seg) >= 0)  # segments only advance
    jumps = np.flatnonzero(np.diff(seg))
    assert len(jumps) == int(seg.max())
    est = r.estimates[:, 1:]
    s = _col(r, "s")
    for j in jumps:  # s, the state and the estimates are continuous across a switch
        assert abs(s[j + 1] - s[j]) < 1.0
        # a reset would move them to 0.7 x nominal (30 %); at the short arcs of a corner the
        # fast adaptation moves one by up to 6 % in the 0.1 s between two samples
        assert np.max(np.abs(est[j + 1] - est[j]) / (1 + np.abs(est[j]))) < 0.1
        assert abs(_col(r, "x")[j + 1] - _col(r, "x")[j]) < 1.0


def test_gamma_peaks_at_the_corners(waypoints):
    """Section 13.6.2: a peak in the orientation errors at every waypoint, above the calm
    level of the legs on both sides (measured: 3.3 to 19.5 times it, 0.007 to 0.072 rad;
    with the projection bounds of 1.15 |nominal| before the box bounds, 15 to 22 times)."""
    r = waypoints
    t, g2 = _col(r, "t"), np.abs(_col(r, "gamma2"))
    times = [w["t"] for w in missions.waypoint_metrics(r)["waypoints"][1:-1]]
    for tc in times:
        calm = max(g2[(t > tc - 40) & (t < tc - 10)].max(), g2[(t > tc + 25) & (t < tc + 45)].max())
        near = g2[(t > tc - 10) & (t < tc + 15)].max()
        assert near > 2.5 * calm, f"corner at t = {tc}: peak {near:.3g} rad, calm {calm:.3g} rad"


def test_vertical_leg_is_refused_naming_its_waypoint(tmp_path):
    data = resolved_mission_dict(load_mission(MISSIONS / "waypoints.yaml"))
    data["waypoints"]["points"][3] = [50.0, 140.0, 60.0]
    with pytest.raises(ConfigError) as exc:
        mission_from_mapping(data, tmp_path / "w.yaml")
    assert any("the leg from waypoint 2 to waypoint 3 is vertical" in m for m in exc.value.messages)


# ---------------------------------------------------------------- corners (issue 9, item 4)
VEHICLE, GAINS = ROOT / "configs/vehicles/stand-in.yaml", ROOT / "configs/gains/stand-in.yaml"


@pytest.mark.parametrize("radius", [0.0, DEFAULT_CORNER_RADIUS])
def test_corner_sweep_is_refused_before_the_run_or_taken(tmp_path, radius):
    """Corners of 30 to 180 degrees on the shipped vehicle and gains: each list is either
    refused before the run, naming the waypoint, its turn and the smallest radius that
    works (or the reversal), or run to the end, finite, through every waypoint within
    delta_e + 0.3 m."""
    taken, refused = [], []
    for deg in range(30, 181, 15):
        a = math.radians(deg)
        pts = [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0 + 40.0 * math.cos(a), 40.0 * math.sin(a), 0.0]]
        m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], pts, radius, VEHICLE, GAINS)
        try:
            mission = mission_from_mapping(m, tmp_path / f"corner-{deg}.yaml")
        except ConfigError as exc:
            text = " ".join(exc.messages)
            if deg == 180:
                assert "waypoint 1: the path reverses there" in text
            else:
                assert re.search(rf"waypoints\.radius: waypoint 1: a turn of {deg}\.0 degrees cannot be taken at "
                                 r"radius 0 m \(expected a radius >= 0\.5 m", text), text  # fmt: skip
            refused.append(deg)
            continue
        r = simulate.run(mission)
        assert r.status == "ok", (deg, r.reason)
        assert np.isfinite(r.trajectory).all() and r.t_end == mission.simulation.duration
        for w in missions.waypoint_metrics(r)["waypoints"]:
            assert w["closest_approach"] < 0.2 + 0.3, (deg, w)
        taken.append(deg)
    if radius == 0.0:  # sharp corners take turns up to 45 degrees
        assert taken == [30, 45] and refused == list(range(60, 181, 15))
    else:
        assert taken == list(range(30, 166, 15)) and refused == [180]


@pytest.mark.parametrize("radius", [0.0, DEFAULT_CORNER_RADIUS])
def test_vertical_corner_sweep_is_refused_before_the_run_or_taken(tmp_path, radius):
    """Corners in the vertical plane (a level leg, then a climb or a dive of 10 to 90
    degrees) on the shipped vehicle and gains: each list is refused before the run
    (a sharp change of climb above config.SHARP_CLIMB_MAX, or a piece steeper than
    paths.MAX_PATH_CLIMB: Assumption 13.1 with its margin), or run to the end, finite,
    with |theta| well inside pi/2 (before: a curve through the vertical passed validation
    and the run diverged)."""
    taken, refused = [], []
    for deg in range(10, 91, 10):
        for sign in (1.0, -1.0):
            a = math.radians(deg)
            pts = [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0 + 40.0 * math.cos(a), 0.0, sign * 40.0 * math.sin(a)]]
            m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], pts, radius, VEHICLE, GAINS)
            try:
                mission = mission_from_mapping(m, tmp_path / f"v{deg}.yaml")
            except ConfigError as exc:
                text = " ".join(exc.messages)
                assert re.search(
                    r"waypoints\.(radius: waypoint 1: a change of climb of|points: the leg from "
                    r"waypoint 1 to waypoint 2 (climbs|dives|is vertical)|points: waypoint 1: the corner curve "
                    r"reaches a flight-path angle of)",
                    text,
                ), text
                refused.append(deg)
                continue
            r = simulate.run(mission)
            assert r.status == "ok", (deg, sign, r.reason)
            assert np.isfinite(r.trajectory).all() and r.t_end == mission.simulation.duration
            assert np.abs(_col(r, "theta")).max() < 0.5 * math.pi - 0.2, (deg, sign)
            taken.append(deg)
    if radius == 0.0:  # a sharp change of climb of at most 20 degrees
        assert taken == [10, 10, 20, 20] and refused == [d for d in range(30, 91, 10) for _ in (0, 1)]
    else:  # the through curve swings out: 30 degree legs reach 40.6 degrees, 40 degree legs 54
        assert taken == [d for d in (10, 20, 30) for _ in (0, 1)] and refused == [
            d for d in range(40, 91, 10) for _ in (0, 1)
        ]


def test_a_start_far_outside_the_path_range_is_refused(tmp_path):
    """initial.s beyond the waypoint chain, past the parking point, or far out on a helix
    is refused before the run (issue 11, item 7)."""
    cases = {
        "waypoints.yaml": (2000.0, "initial.s: 2000 m is outside the waypoint chain (expected 0 <= s <= "),
        "parking.yaml": (5.0, "initial.s: 5 m is past the parking point"),
        "helix.yaml": (1e15, "initial.s: 1e+15 rad is far outside the path's meaningful range (expected |s| <= 1e+06"),
    }
    for name, (s0, message) in cases.items():
        data = resolved_mission_dict(load_mission(MISSIONS / name))
        data["initial"]["s"] = s0
        with pytest.raises(ConfigError) as exc:
            mission_from_mapping(data, tmp_path / name)
        assert any(message in m for m in exc.value.messages), exc.value.messages
        data["initial"]["s"] = 0.0 if name != "waypoints.yaml" else 10.0
        mission_from_mapping(data, tmp_path / name)  # inside the range: accepted


# ---------------------------------------------------------------- waypoints.end_within
def _end_within_run(tmp_path, pts, end_within, duration):
    m = missions.waypoints_mission_mapping(
        [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], pts, 4.0, VEHICLE, GAINS, duration=duration
    )
    m["waypoints"]["end_within"] = end_within
    return simulate.run(mission_from_mapping(m, tmp_path / "end.yaml"))


def test_end_within_ends_the_run_ok_at_the_last_waypoint(tmp_path):
    """waypoints.end_within: the run ends (status ok, not a guard) at the first step start
    within end_within of the last waypoint, and that waypoint counts as reached."""
    pts = [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0, 40.0, 2.0]]
    r = _end_within_run(tmp_path, pts, 1.0, 150.0)
    assert r.status == "ok" and r.reason == "" and r.guard == {} and r.arrived
    last = r.trajectory[-1]
    d_end = np.linalg.norm(last[1:4] - np.array(pts[-1]))
    assert d_end <= 1.0 and r.t_end < 150.0
    d_before = np.linalg.norm(r.trajectory[-2, 1:4] - np.array(pts[-1]))
    assert d_before > 1.0  # the sample before, 0.1 s earlier, was still outside
    out = missions.waypoint_metrics(r)
    assert out["arrived"] and out["end_within_m"] == 1.0 and out["in_order"] and out["not_reached"] == []
    assert out["reached_within_m"][-1] == 1.0 and out["final_distance_to_last"] == pytest.approx(d_end)
    # unset, the same route runs to the duration and does not report an arrival
    m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], pts, 4.0, VEHICLE, GAINS, duration=150.0)
    full = simulate.run(mission_from_mapping(m, tmp_path / "full.yaml"))
    assert full.status == "ok" and not full.arrived and full.t_end == pytest.approx(150.0)
    assert not missions.waypoint_metrics(full)["arrived"] and missions.waypoint_metrics(full)["end_within_m"] is None
    # up to the arrival the two runs are the same run
    n = len(r.trajectory) - 1
    assert np.array_equal(r.trajectory[:n], full.trajectory[:n])


def test_end_within_waits_for_the_last_leg(tmp_path):
    """A route that starts next to its last waypoint does not end at once: the arrival
    counts only once s has passed the second to last waypoint."""
    pts = [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0, 30.0, 0.0], [0.0, 2.0, 0.0]]
    r = _end_within_run(tmp_path, pts, 3.0, 200.0)
    assert r.status == "ok" and r.arrived and r.t_end > 60.0
    assert missions.waypoint_metrics(r)["in_order"]


def test_end_within_must_be_positive(tmp_path):
    m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0]], 4.0,
                                    VEHICLE, GAINS, duration=10.0)  # fmt: skip
    m["waypoints"]["end_within"] = 0.0
    with pytest.raises(ConfigError) as exc:
        mission_from_mapping(m, tmp_path / "bad.yaml")
    assert exc.value.messages == [f"{tmp_path / 'bad.yaml'}: waypoints.end_within: must be > 0 (got 0.0)"]


def test_a_start_within_end_within_is_refused_by_validate(tmp_path):
    """validate (and check) refuse a waypoints mission that would end at t = 0 with one
    line naming waypoints.end_within (before: a KeyError traceback)."""
    from click.testing import CliRunner

    from auvpf.cli.app import main

    m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]], 4.0,
                                    VEHICLE, GAINS, duration=10.0)  # fmt: skip
    m["waypoints"]["end_within"] = 15.0
    path = tmp_path / "m.yaml"
    path.write_text(__import__("yaml").safe_dump(m))
    for command in ("validate", "check"):
        res = CliRunner().invoke(main, [command, str(path)])
        assert res.exit_code == 2, res.output
        lines = [ln for ln in res.output.splitlines() if "end_within" in ln]
        # an end_within of at least the last leg is refused by itself (issue 25): the
        # start conditions' message, "the run would end at t = 0", needs it beyond the leg
        assert lines == [
            f"{path}: waypoints.end_within: must be less than the length of the last leg, 10 m (got 15: the run "
            f"would end, arrived, without flying the leg) (line {_line(path)})"
        ], res.output
    r = _end_within_run(tmp_path, [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0], [40.0, 40.0, 2.0]], 1.0, 150.0)
    assert r.arrived  # and the adaptive integrators end on arrival as well:
    m = missions.waypoints_mission_mapping([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [[0.0, 0.0, 0.0], [40.0, 0.0, 0.0],
                                    [40.0, 40.0, 2.0]], 4.0, VEHICLE, GAINS, duration=150.0)  # fmt: skip
    m["waypoints"]["end_within"] = 1.0
    m["simulation"] = {"method": "bs3", "rtol": 1e-6, "atol": 1e-6, "output_step": 0.1, "duration": 150.0}
    a = simulate.run(mission_from_mapping(m, tmp_path / "bs3.yaml"))
    assert a.status == "ok" and a.arrived and abs(a.t_end - r.t_end) < 0.5
    assert np.linalg.norm(a.trajectory[-1, 1:4] - np.array([40.0, 40.0, 2.0])) <= 1.0


def _line(path):
    return next(i for i, ln in enumerate(path.read_text().splitlines(), 1) if ln.strip().startswith("end_within"))
