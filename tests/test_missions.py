"""Mission kinds: turn first (section 13.5), parking (13.6.1) and waypoints (13.6.2)."""

import numpy as np
import pytest
from helpers import ROOT

from auvpf import controller as C
from auvpf import missions as M
from auvpf import simulate as S
from auvpf.config import ConfigError, load_mission, mission_from_mapping, resolved_mission_dict

MISSIONS = ROOT / "missions"


def _col(r, name):
    return r.trajectory[:, list(r.columns).index(name)]


@pytest.fixture(scope="module")
def turn_first():
    return S.run(load_mission(MISSIONS / "helix-turn-first.yaml"))


@pytest.fixture(scope="module")
def parking():
    return S.run(load_mission(MISSIONS / "parking.yaml"))


@pytest.fixture(scope="module")
def waypoints():
    return S.run(load_mission(MISSIONS / "waypoints.yaml"))


# ---------------------------------------------------------------- turn first
def test_facing_away_start_is_infeasible_and_turns_first(turn_first):
    r = turn_first
    rule = [c for c in r.feasibility if c["name"].startswith("start rule")][0]
    assert not rule["holds"]
    phase = _col(r, "phase")
    assert phase[0] == C.TURN and phase[-1] == C.FOLLOW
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
    r = S.run(m)
    assert r.switch_time is None and np.all(_col(r, "phase") == C.FOLLOW)
    names = {c["equation"] + " " + c["name"]: c for c in r.feasibility}
    assert names["13.40 d_e >= d_e*"]["holds"] and names["13.45 |gamma| < pi/2"]["holds"]
    # the chapter's own case misses the proof's sufficient condition sigma2 > 2 k1 (13.77)
    assert not names["13.77 sigma2 > 2 k1"]["holds"]
    assert names["13.77 sigma2 > 2 k1"]["value"] == pytest.approx(2 * (2 + 0.85 * 70) / (0.85 * 215))


# ---------------------------------------------------------------- parking
def test_parking_ends_at_the_pose(parking):
    r = parking
    assert r.status == "ok", r.reason
    out = M.parking_metrics(r)
    delta_e = r.mission.gains.delta_e
    assert out["final_position_error"] <= delta_e + 0.5
    assert abs(out["final_heading_error"]) < 0.1
    assert abs(out["final_pitch_error"]) < 0.1
    assert out["final_speed"] < 0.05


def test_parking_approach_is_the_line_through_the_pose(parking):
    r = parking
    pk = r.mission.parking
    e = M.parking_direction(pk.attitude[1], pk.attitude[2])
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
    out = M.waypoint_metrics(r)
    assert out["in_order"]
    for w in out["waypoints"]:
        assert w["closest_approach"] is not None and w["closest_approach"] < 2.0, w
    assert out["final_distance_to_last"] < 2.0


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
        assert np.max(np.abs(est[j + 1] - est[j]) / (1 + np.abs(est[j]))) < 0.05
        assert abs(_col(r, "x")[j + 1] - _col(r, "x")[j]) < 1.0


def test_gamma_peaks_at_the_corners(waypoints):
    """Section 13.6.2: a peak in the orientation errors at every waypoint, above the calm
    level of the legs on both sides (measured: 3.3 to 19.5 times it, 0.007 to 0.072 rad;
    with the projection bounds of 1.15 |nominal| before the box bounds, 15 to 22 times)."""
    r = waypoints
    t, g2 = _col(r, "t"), np.abs(_col(r, "gamma2"))
    times = [w["t"] for w in M.waypoint_metrics(r)["waypoints"][1:-1]]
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
