"""Paths (13.13), (13.14) and the waypoint chains of section 13.6.2: continuity,
tangents, regularity and the segment switching rule."""

import math

import numpy as np
import pytest

from auvpf.paths import (
    CHAIN,
    SEG_ARC,
    SEG_LINE,
    chain_from_waypoints,
    pack_chain,
    path_eval,
    path_segment,
    regularity,
)

POINTS = [[0, 0, 0], [120, 0, 10], [120, 100, 10], [0, 100, 30], [-40, 20, 20]]


@pytest.mark.parametrize("radius", [0.0, 15.0])
def test_chain_is_continuous_and_passes_every_waypoint(radius):
    segs, s_wp = chain_from_waypoints(POINTS, radius)
    prm = pack_chain(segs)
    for a, b in zip(segs, segs[1:]):
        assert a.s1 == b.s0
        left = np.array(path_eval(CHAIN, prm, a.s1 - 1e-9)[:3])
        right = np.array(path_eval(CHAIN, prm, a.s1 + 1e-9)[:3])
        np.testing.assert_allclose(left, right, atol=1e-7, err_msg="p_d jumps at a segment end")
    if radius == 0.0:
        for p, s in zip(POINTS, s_wp):
            np.testing.assert_allclose(path_eval(CHAIN, prm, s)[:3], p, atol=1e-9)
    else:  # the arcs cut the corners: the path passes within R (1/cos(a/2) - 1) of each
        for i, (p, s) in enumerate(zip(POINTS, s_wp)):
            d = np.linalg.norm(np.array(path_eval(CHAIN, prm, s)[:3]) - p)
            assert d <= (radius if 0 < i < len(POINTS) - 1 else 1e-9)


def test_tangents_are_unit_and_match_finite_differences():
    segs, _ = chain_from_waypoints(POINTS, 15.0)
    prm = pack_chain(segs)
    h = 1e-5
    for sg in segs:
        for s in np.linspace(sg.s0 + 1e-3, sg.s1 - 1e-3, 7):
            P = np.array(path_eval(CHAIN, prm, s))
            fd1 = (np.array(path_eval(CHAIN, prm, s + h)[:3]) - np.array(path_eval(CHAIN, prm, s - h)[:3])) / (2 * h)
            fd2 = (np.array(path_eval(CHAIN, prm, s + h)[3:6]) - np.array(path_eval(CHAIN, prm, s - h)[3:6])) / (2 * h)
            np.testing.assert_allclose(P[3:6], fd1, atol=1e-7, err_msg="p_d'")
            np.testing.assert_allclose(P[6:9], fd2, atol=1e-6, err_msg="p_d''")
            assert np.linalg.norm(P[3:6]) == pytest.approx(1.0)  # s is arc length


def test_arc_blend_is_tangent_to_both_legs():
    segs, _ = chain_from_waypoints(POINTS, 15.0)
    prm = pack_chain(segs)
    for a, b in zip(segs, segs[1:]):
        ta = np.array(path_eval(CHAIN, prm, a.s1 - 1e-9)[3:6])
        tb = np.array(path_eval(CHAIN, prm, b.s0 + 1e-9)[3:6])
        np.testing.assert_allclose(ta, tb, atol=1e-6, err_msg="tangent jumps where an arc meets a leg")
    assert [sg.type for sg in segs] == [SEG_LINE, SEG_ARC] * 3 + [SEG_LINE]


def test_sharp_corners_have_tangent_jumps():
    """Without arcs p_d' jumps at the corners: the source of the gamma peaks (13.6.2)."""
    segs, _ = chain_from_waypoints(POINTS, 0.0)
    prm = pack_chain(segs)
    a = segs[0]
    ta = np.array(path_eval(CHAIN, prm, a.s1 - 1e-9)[3:6])
    tb = np.array(path_eval(CHAIN, prm, a.s1 + 1e-9)[3:6])
    assert math.degrees(math.acos(ta @ tb)) > 80.0


def test_switching_rule_segment_changes_at_the_end():
    segs, s_wp = chain_from_waypoints(POINTS, 0.0)
    prm = pack_chain(segs)
    assert path_segment(CHAIN, prm, -5.0) == 0  # before the first leg: the first leg extends
    for k, sg in enumerate(segs):
        assert path_segment(CHAIN, prm, sg.s0 + 1e-9) == k
        assert path_segment(CHAIN, prm, sg.s1 - 1e-9) == k
    assert path_segment(CHAIN, prm, segs[-1].s1 + 50.0) == len(segs) - 1  # the last leg extends


def test_regularity_of_chain():
    segs, _ = chain_from_waypoints(POINTS, 15.0)
    reg = regularity(CHAIN, pack_chain(segs))
    assert reg["a3_min"] == reg["a3_max"] == 1.0
    assert reg["a2_min"] > 0.9  # legs climb gently: horizontal part of the unit tangent


@pytest.mark.parametrize(
    "points,message",
    [
        ([[0, 0, 0], [0, 0, 50]], "the leg from waypoint 0 to waypoint 1 is vertical"),
        ([[0, 0, 0], [10, 0, 0], [10, 0, 0]], "waypoint 2 repeats waypoint 1"),
        ([[0, 0, 0], [10, 0, 0], [10, 0.0, 40.0], [20, 0, 40]], "the leg from waypoint 1 to waypoint 2 is vertical"),
    ],
)
def test_infeasible_legs_are_refused_with_their_index(points, message):
    with pytest.raises(ValueError, match=message):
        chain_from_waypoints(points, 0.0)
