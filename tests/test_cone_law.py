"""The cone law of s' (docs/controller.md section 4.17, controllers.do_pan.cone): every exact
derivative of the surge and attitude loops holds with it, (13.46) holds for any s', it is
(13.43) inside the cone and does not wait outside it, and it keeps the northward-current
helix of issue 20 away from the singular direction of (13.40)."""

import math
from pathlib import Path

import numpy as np
import pytest
from test_controller import _fd, _kinematic_direction

from auvpf.config import load_mission
from auvpf.controllers import errors as E
from auvpf.controllers.interface import ADUDV, ADUDW, APD, AQD, ARD, ATP, ATQ, ATR, ATU, AUD, AUDK, AUT, AV2DK
from auvpf.controllers.speed import S_CONE
from auvpf.layout import X_S
from auvpf.paths.geometry import path_eval
from auvpf.run.problem import build_problem
from helpers import evaluate, helix_mission, random_feasible_state

ROOT = Path(__file__).resolve().parents[1]
SEEDS = range(12)


def _cone(m, angles=(0.3, 1.3)):
    return m.model_copy(update={"speed": m.speed.model_copy(update={"s_law": "cone", "cone_angles": list(angles)})})


@pytest.fixture(scope="module", params=["helix", "parking"])
def prob(request):
    m = helix_mission() if request.param == "helix" else load_mission(ROOT / "missions" / "parking.yaml")
    return build_problem(_cone(m))


def test_the_law_is_chosen():
    p = build_problem(_cone(helix_mission()))
    assert p.speed.s_law == S_CONE and p.speed.cone_in == pytest.approx(math.cos(0.3))
    assert build_problem(helix_mission()).speed.s_law == 0  # still water: (13.43)


@pytest.mark.parametrize("seed", SEEDS)
def test_known_part_of_u_d_dot(prob, seed):
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 0.7
    dx, aux, *_ = evaluate(prob, t, x)
    fd = _fd(prob, t, x, _kinematic_direction(dx), 1e-6, lambda r: r[1][AUD])
    assert aux[AUDK] == pytest.approx(fd, rel=1e-6, abs=1e-6)


@pytest.mark.parametrize("seed", SEEDS)
def test_known_part_of_v2d_dot(prob, seed):
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 2.1
    dx, aux, *_ = evaluate(prob, t, x)
    fd = _fd(prob, t, x, _kinematic_direction(dx), 1e-6, lambda r: r[1][APD : ARD + 1])
    np.testing.assert_allclose(aux[AV2DK : AV2DK + 3], fd, rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize("seed", SEEDS)
def test_du_d_dv_dw_and_not_du(prob, seed):
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 1.3
    _, aux, *_ = evaluate(prob, t, x)
    for i, idx in ((7, ADUDV), (8, ADUDW)):
        d = np.zeros_like(x)
        d[i] = 1.0
        fd = _fd(prob, t, x, d, 1e-6, lambda r: r[1][AUD], dt=0.0)
        assert aux[idx] == pytest.approx(fd, rel=1e-6, abs=1e-7)
    d = np.zeros_like(x)
    d[6] = 1.0  # s' does not depend on u: du_d/du = 0, as in 13.42
    assert _fd(prob, t, x, d, 1e-6, lambda r: r[1][AUD], dt=0.0) == pytest.approx(0.0, abs=1e-7)


@pytest.mark.parametrize("seed", SEEDS)
def test_13_46_holds_for_the_cone_law(prob, seed):
    x = random_feasible_state(prob, np.random.default_rng(seed))
    dx, aux, e, ed, *_ = evaluate(prob, 0.9, x)
    g = prob.gains
    cg = e[E.A1] / e[E.DE]
    want = -g.k1 * cg * (e[E.DE] - g.delta_e) - cg * aux[AUT]
    assert ed[E.DDE] == pytest.approx(want, rel=1e-10, abs=1e-10)


@pytest.mark.parametrize("seed", SEEDS)
def test_inside_the_cone_it_is_13_43(seed):
    """A cone wider than every direction (cos(lambda_in) = -1): the cone law gives 13.43's s' and u_d."""
    ch = build_problem(helix_mission())
    wide = ch._replace(speed=ch.speed._replace(s_law=S_CONE, cone_in=-1.0, cone_out=-2.0))
    x = random_feasible_state(ch, np.random.default_rng(seed))
    a = evaluate(ch, 0.8, x)
    b = evaluate(wide, 0.8, x)
    np.testing.assert_allclose(b[0], a[0], rtol=1e-11, atol=1e-11)  # dx, with s'
    for i in (AUD, AUDK, APD, AQD, ARD, ATU, ATP, ATQ, ATR):
        assert b[1][i] == pytest.approx(a[1][i], rel=1e-10, abs=1e-10)


def test_outside_the_cone_the_virtual_vessel_does_not_wait():
    p = build_problem(_cone(helix_mission(), (0.3, 0.6)))
    x = random_feasible_state(p, np.random.default_rng(3))
    P = np.array(path_eval(p.pkind, p.pprm, x[X_S]))
    t_ = P[3:6] / np.linalg.norm(P[3:6])
    n = np.cross(t_, [0.0, 0.0, 1.0])
    n /= np.linalg.norm(n)
    x[0:3] = P[0:3] - 30.0 * n  # abeam of p_d(s), 30 m off: lambda = pi/2
    x[5] = math.atan2(n[1], n[0])
    x[4] = 0.0
    dx, aux, e, *_ = evaluate(p, 50.0, x)
    sl = p.speed
    u0n = sl.u0_star * (1.0 - sl.chi1 * math.exp(-sl.chi2 * 50.0))
    assert dx[X_S] * e[E.SIG] == pytest.approx(u0n, rel=1e-12)  # b = 1: no wait factor, no cos(gamma)


def _north(law: str | None):
    """missions/lauv-helix-current.yaml with its 0.25 m/s east current replaced by 0.1 m/s north
    (issue 20), and speed.s_law = law (None: the default, which is 'cone' in a current)."""
    m = load_mission(ROOT / "missions" / "lauv-helix-current.yaml")
    return m.model_copy(update={"current": m.current.model_copy(update={"velocity": [0.1, 0.0, 0.0]}),
                                "speed": m.speed.model_copy(update={"s_law": law})})  # fmt: skip


def test_the_northward_current_helix_converges():
    """Issue 20: the LAUV helix in 0.1 m/s north stops with (13.43) at |gamma2| -> pi/2
    (guard 5, t = 26.83 s); with the cone law (the default in a current) it converges, the
    steady distance to the path 0.022 m (measured)."""
    from auvpf.core.guards import Guard
    from auvpf.report.summary import summarise
    from auvpf.run.simulate import run

    assert _north(None).s_law == "cone"
    s = summarise(run(_north(None)))
    assert s["status"] == "ok" and s["converged"]
    assert s["steady"]["dist_path_max"] <= 0.03
    assert s["steady"]["d_e_max"] <= s["converged_within_m"]
    chapter = run(_north("13.43"))  # without the remedy
    assert chapter.status == "failed" and chapter.guard["code"] == int(Guard.GAMMA2)
