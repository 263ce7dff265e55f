"""Bounds and starts derived from the current (issue 20, docs/controller.md sections 8.4 and
8.5): the closed form of the equivalent disturbance against the plant, the derived bounds
against the disturbance met along runs over the envelope, the crab start, and what
``auvpf check`` prints and refuses."""

import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from auvpf.cli import main
from auvpf.config import ConfigError, load_mission
from auvpf.config.current import ConstantCurrent, Envelope
from auvpf.layout import TRAJECTORY_COLUMNS
from auvpf.plants.diagonal import pack_vehicle, plant_rhs, plant_rhs_with_current
from auvpf.plants.kinematics import j1
from auvpf.run.currents import crab_start, derive, equivalent_disturbance
from auvpf.run.simulate import run

ROOT = Path(__file__).resolve().parents[1]
HELIX = ROOT / "missions" / "lauv-helix-current.yaml"
SURVEY = ROOT / "missions" / "remus100-survey.yaml"


def _in_current(path, velocity, envelope=None, **update):
    """The mission at ``path`` in a constant current ``velocity`` (NED, m/s), its assumed
    bound left to derive (unset: 'auto' in a current); ``update`` replaces top-level keys."""
    m = load_mission(path)
    cur = ConstantCurrent(model="constant", velocity=list(velocity), envelope=envelope)
    dist = m.disturbance.model_copy(update={"assumed_bound": None})
    return m.model_copy(update={"current": cur, "disturbance": dist, **update})


@pytest.mark.parametrize("seed", range(8))
def test_the_closed_form_is_the_plant_in_a_current_less_the_model(seed):
    """tau_eq = M (nu'_plant - nu'_model): the plant runs (13.1) on nu_r = nu - nu_c, the
    controller's model on nu (docs/controller.md section 8.4), to round-off."""
    rng = np.random.default_rng(seed)
    vehicle = load_mission(SURVEY).vehicle
    vp = pack_vehicle(vehicle)
    x = np.zeros(12)
    x[3:6] = rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-math.pi, math.pi)
    x[6:12] = rng.uniform(0.5, 2.0), *rng.uniform(-0.3, 0.3, 2), *rng.uniform(-0.3, 0.3, 3)
    vc = rng.uniform(-0.4, 0.4, 3)
    cur = np.zeros(9)
    cur[0:3] = vc
    tau, zero = (3.0, 0.1, -0.2, 0.4), np.zeros(6)
    with_c, without = np.zeros(12), np.zeros(12)
    plant_rhs_with_current(vp, x, *tau, zero, cur, with_c)
    plant_rhs(vp, x, *tau, zero, without)
    m = np.array([getattr(vehicle, f"m{i}{i}") for i in range(1, 7)])
    nu_c = np.asarray(j1(*x[3:6])).reshape(3, 3).T @ vc
    want = m * (with_c[6:12] - without[6:12])
    np.testing.assert_allclose(equivalent_disturbance(vehicle, x[6:12], nu_c), want, rtol=1e-10, atol=1e-10)


def test_the_derived_bounds_contain_the_true_disturbance():
    """LAUV helix, 8 directions at 0.3 m/s with a vertical part of +-0.03 m/s (alternating), one
    bound set derived from the envelope (0.3, 0.03), a start cruising through the water; 40 s
    each. At every saved sample the equivalent disturbance of the current lies within the
    derived bound of its axis."""
    env = Envelope(speed=0.3, vertical=0.03)
    worst = np.zeros(6)
    for k in range(8):
        b = 2.0 * math.pi * k / 8
        vz = 0.03 if k % 2 == 0 else -0.03
        m = _in_current(HELIX, (0.3 * math.cos(b), 0.3 * math.sin(b), vz), env)
        m = m.model_copy(update={
            "initial": m.initial.model_copy(update={"velocity": "auto"}),
            "simulation": m.simulation.model_copy(update={"duration": 40.0}),
        })  # fmt: skip
        res = run(m)
        assert res.status == "ok", res.reason
        bound = np.array(res.derived["disturbance"]["current"]["bounds"])
        tr = res.trajectory
        col = {n: i for i, n in enumerate(TRAJECTORY_COLUMNS)}
        for row in tr[::5]:
            att = row[[col["phi"], col["theta"], col["psi"]]]
            nu = row[[col[n] for n in ("u", "v", "w", "p", "q", "r")]]
            vc = row[[col["current_x"], col["current_y"], col["current_z"]]]
            nu_c = np.asarray(j1(*att)).reshape(3, 3).T @ vc
            tau = np.abs(equivalent_disturbance(m.vehicle, nu, nu_c))
            with np.errstate(divide="ignore", invalid="ignore"):
                worst = np.fmax(worst, np.where(bound > 0, tau / bound, 0.0))
    assert worst.max() < 1.0, worst


def test_the_crab_start_of_the_issue():
    """REMUS 100 on a lane north in 0.3 m/s east at 1.5 m/s through the water: heading
    -0.2014 rad (the hand value of issue 20), nu = (1.440, 0.294, 0) m/s over the ground."""
    theta, psi, nu, k = crab_start([0.0, 0.3, 0.0], [1.0, 0.0, 0.0], 1.5)
    assert theta == pytest.approx(0.0, abs=1e-12)
    assert psi == pytest.approx(-math.asin(0.3 / 1.5), abs=1e-12)
    assert psi == pytest.approx(-0.2014, abs=5e-5)
    assert k == pytest.approx(math.sqrt(1.5**2 - 0.3**2), rel=1e-12)
    np.testing.assert_allclose(nu, (1.440, 0.294, 0.0), atol=5e-4)
    r = np.asarray(j1(0.0, theta, psi)).reshape(3, 3)
    v_r = np.asarray(nu) - r.T @ np.array([0.0, 0.3, 0.0])  # through the water: along the body axis at 1.5
    np.testing.assert_allclose(v_r, (1.5, 0.0, 0.0), atol=1e-12)


def test_auto_start_and_bound_are_derived_in_numbers():
    m = _in_current(SURVEY, (0.0, 0.3, 0.0))
    m = m.model_copy(update={"initial": m.initial.model_copy(update={"attitude": "auto", "velocity": "auto"})})
    d, info = derive(m)
    assert isinstance(d.disturbance.assumed_bound, list) and d.initial.derived
    base, cur = info["disturbance"]["applied"], info["disturbance"]["current"]["bounds"]
    assert d.disturbance.assumed_bound == pytest.approx([a + b for a, b in zip(base, cur, strict=True)])
    assert info["start"]["how"] == "crab start (auto)"
    still = load_mission(ROOT / "missions" / "helix.yaml")
    assert derive(still) == (still, {})  # nothing to derive: the same mission


def test_check_prints_the_derived_bounds_and_their_terms(tmp_path):
    text = HELIX.read_text().replace("assumed_bound: [2.55, 10.75, 1.0, 0.1, 1.0, 5.6]", "assumed_bound: auto")
    assert "assumed_bound: auto" in text
    f = tmp_path / "helix-auto.yaml"
    f.write_text(text.replace("../configs/", f"{ROOT}/configs/"))
    out = CliRunner().invoke(main, ["check", str(f)])
    assert out.exit_code == 0, out.output
    assert "assumed_bound: auto, from the mission's current: horizontal speed <= 0.25 m/s" in out.output
    assert "  r: " in out.output and "Munk |m11 - m22| (U |v_c| + V_r |u_c| + |u_c v_c|)" in out.output


def test_a_crab_that_cannot_hold_the_path_is_refused():
    fast = _in_current(SURVEY, (0.0, 2.5, 0.0))
    fast = fast.model_copy(update={"initial": fast.initial.model_copy(update={"attitude": "auto", "velocity": "auto"})})
    with pytest.raises(ConfigError, match=r"initial.attitude: auto: the current across the path, 2.5 m/s, exceeds"):
        derive(fast)
