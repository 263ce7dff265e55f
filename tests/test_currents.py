"""Ocean currents (issue 13 item 2): the mission key ``current``, the Gauss-Markov
series, the relative-velocity plant and the body-frame derivative of nu_c
(docs/controller.md section 8)."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation
from test_vehicle import _matrix_form

from auvpf.config import Mission, resolved_mission_dict
from auvpf.config.current import ConstantCurrent, GaussMarkovCurrent
from auvpf.environment.currents import NCUR, current_at, gauss_markov_series, pack_current
from auvpf.layout import TRAJECTORY_COLUMNS
from auvpf.plants.diagonal import pack_vehicle, plant_rhs_with_current
from auvpf.plants.kinematics import body_current, j1, j2_inv
from auvpf.run import simulate
from auvpf.run.problem import build_problem
from helpers import DISTINCT, helix_mission
from mission_files import helix_text, write_mission

ZERO6 = np.zeros(6)
COL = {c: i for i, c in enumerate(TRAJECTORY_COLUMNS)}


def gm(**kw) -> GaussMarkovCurrent:
    spec = dict(model="gauss_markov", seed=7, step=0.5,
                speed=dict(mean=0.5, time_constant=10.0, noise=0.05 / math.sqrt(5.0), limits=[0.0, 2.0]),
                azimuth=dict(mean=1.0, time_constant=40.0, noise=0.02, limits=[-2.0, 4.0]))  # fmt: skip
    spec.update(kw)
    return GaussMarkovCurrent.model_validate(spec)


def at(cur, t, z):
    out = np.zeros(NCUR)
    current_at(t, z, cur, out)
    return out


# --------------------------------------------------------------------------- the plant
def _matrix_form_in_current(veh, x, tau, tau_e, nuc, dnuc):
    """(13.1) in matrix form with v1 -> v1 - nu_c in the Coriolis, damping and mass terms
    (tests/test_vehicle._matrix_form on the relative velocity), kinematics on nu:
    nu' = nu_r' + (nu_c', 0)."""
    xr = x.copy()
    xr[6:9] -= nuc
    out = _matrix_form(veh, xr, tau, tau_e)
    R = Rotation.from_euler("ZYX", x[5:2:-1]).as_matrix()
    out[0:3] = R @ x[6:9]  # the kinematics see the velocity over ground
    out[6:9] += dnuc
    return out


@pytest.mark.parametrize("seed", range(4))
def test_relative_velocity_plant_equals_the_matrix_form(seed):
    """plant_rhs_with_current against (13.1) on nu_r written out in matrix form, on a
    vehicle whose parameters all differ, with a current that varies in time and depth."""
    rng = np.random.default_rng(seed)
    x = np.concatenate([rng.uniform(-50, 50, 3), rng.uniform(-0.8, 0.8, 3), rng.uniform(-2, 2, 6)])
    tau, tau_e = tuple(rng.uniform(-300, 300, 4)), rng.uniform(-50, 50, 6)
    cur = rng.uniform(-1, 1, NCUR)
    dx = np.zeros(13)
    plant_rhs_with_current(pack_vehicle(DISTINCT), x, *tau, tau_e, cur, dx)
    R = Rotation.from_euler("ZYX", x[5:2:-1]).as_matrix()
    nuc = R.T @ cur[0:3]
    zdot = (R @ x[6:9])[2]
    dnuc = R.T @ (cur[3:6] + cur[6:9] * zdot) - np.cross(x[9:12], nuc)
    np.testing.assert_allclose(dx[:12], _matrix_form_in_current(DISTINCT, x, tau, tau_e, nuc, dnuc),
                               rtol=1e-12, atol=1e-12)  # fmt: skip


def test_body_frame_derivative_of_the_current_against_finite_differences():
    """d/dt (R^T V_c(t, z(t))) along a smooth motion: body_current's nu_c' against a
    central difference of nu_c, for a Gauss-Markov current with a depth profile (inside
    one sample interval and one profile interval, where V_c is smooth)."""
    spec = gm(depth_profile=[[0.0, 1.0], [50.0, 0.4]], elevation=dict(mean=0.2, time_constant=20.0, noise=0.02,
                                                                     limits=[-1.0, 1.0]))  # fmt: skip
    cur = pack_current(spec, 0.0, 100.0)
    t1 = 30.0 + 0.25  # the middle of the interval [30, 30.5] of the grid

    def motion(t):  # eta2, eta2', z, z' of a smooth manoeuvre
        s = t - t1
        eta2 = np.array([0.3 + 0.4 * s, -0.2 + 0.3 * s * s, 1.0 - 0.7 * s])
        deta2 = np.array([0.4, 0.6 * s, -0.7])
        return eta2, deta2, 20.0 + 3.0 * s, 3.0

    def nu_c(t):
        eta2, _, z, _ = motion(t)
        return np.asarray(j1(*eta2)).reshape(3, 3).T @ at(cur, t, z)[0:3]

    eta2, deta2, z, zdot = motion(t1)
    omega = np.asarray(j2_inv(eta2[0], eta2[1])).reshape(3, 3) @ deta2  # v2 = J2^-1 eta2' (13.2)
    nuc, dnuc = body_current(at(cur, t1, z), j1(*eta2), *omega, zdot)
    np.testing.assert_allclose(nuc, nu_c(t1), rtol=1e-14)
    h = 1e-4
    fd = (nu_c(t1 + h) - nu_c(t1 - h)) / (2.0 * h)
    np.testing.assert_allclose(dnuc, fd, rtol=1e-6, atol=1e-9)
    assert np.all(np.abs(dnuc) > 1e-3), "every term of the derivative takes part"


def test_a_vehicle_with_every_input_off_drifts_with_a_constant_current():
    """Zero inputs and disturbances (the plant alone, no controller): from rest at a tilted
    attitude, the earth-frame velocity J1 nu tends to the current and nu_r = nu - R^T V_c to
    zero (damping acts on nu_r only), on a vehicle whose parameters all differ."""
    vc = np.array([0.4, -0.3, 0.1])
    cur = np.concatenate([vc, np.zeros(6)])
    vp = pack_vehicle(DISTINCT)
    dx = np.zeros(13)

    def f(t, x):
        plant_rhs_with_current(vp, x, 0.0, 0.0, 0.0, 0.0, ZERO6, cur, dx)
        return dx[:12].copy()

    x0 = np.zeros(12)
    x0[3:6] = [0.2, -0.3, 1.0]
    sol = solve_ivp(f, (0.0, 400.0), x0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    assert sol.success
    x = sol.y[:, -1]
    R = np.asarray(j1(*x[3:6])).reshape(3, 3)
    np.testing.assert_allclose(R @ x[6:9], vc, atol=1e-6, err_msg="earth-frame velocity -> V_c")
    np.testing.assert_allclose(x[6:9] - R.T @ vc, 0.0, atol=1e-6, err_msg="nu_r -> 0")
    np.testing.assert_allclose(x[9:12], 0.0, atol=1e-6, err_msg="no rotation")
    early = sol.sol(1.0)
    assert np.linalg.norm(np.asarray(j1(*early[3:6])).reshape(3, 3) @ early[6:9] - vc) > 0.05, "it had to drift"


def test_the_plant_holds_on_a_simulated_trajectory_with_a_current():
    """The saved samples of a closed-loop run in a constant current with a depth profile
    (so that dV_c/dz z' enters), on a vehicle whose parameters all differ, against the
    relative-velocity plant evaluated on the recorded inputs, disturbances and current."""
    h = 0.0005
    m = helix_mission(vehicle=DISTINCT, duration=5.0, step=h, output_step=h)
    spec = ConstantCurrent(model="constant", velocity=[0.3, -0.4, 0.05], depth_profile=[[-100.0, 1.5], [100.0, 0.5]])
    # the bound it was written for, the applied disturbance's (a bound derived from this current: mismatch 0.66)
    bound = m.applied_bound()
    m = m.model_copy(update={"current": spec, "disturbance": m.disturbance.model_copy(update={"assumed_bound": bound})})
    r = simulate.run(m)
    assert r.status == "ok", r.reason
    tr = r.trajectory
    p = build_problem(m)
    fd = (tr[2:, 1:13] - tr[:-2, 1:13]) / (2 * h)
    dx = np.zeros(13)
    worst = 0.0
    for i in range(int(1.0 / h), len(tr) - 1, 7):
        row = tr[i]
        cur = at(p.current, row[0], row[COL["z"]])
        np.testing.assert_array_equal(cur[0:3], row[COL["current_x"] : COL["current_z"] + 1])
        plant_rhs_with_current(p.vp, row[1:14], row[COL["tau_u"]], row[COL["tau_p"]], row[COL["tau_q"]],
                               row[COL["tau_r"]], row[COL["tau_Eu"] : COL["tau_Er"] + 1], cur, dx)  # fmt: skip
        worst = max(worst, float(np.max(np.abs(fd[i - 1] - dx[:12]) / (1.0 + np.abs(dx[:12])))))
    assert worst < 1e-3, f"largest relative mismatch with the plant: {worst:.2e}"
    # the current changes the run: without it the same samples break the plant
    row = tr[int(2.0 / h)]
    plant_rhs_with_current(
        p.vp,
        row[1:14],
        *row[COL["tau_u"] : COL["tau_r"] + 1],
        row[COL["tau_Eu"] : COL["tau_Er"] + 1],
        np.zeros(NCUR),
        dx,
    )
    assert np.max(np.abs(fd[int(2.0 / h) - 1] - dx[:12]) / (1.0 + np.abs(dx[:12]))) > 1e-2


# --------------------------------------------------------------------------- the series
def test_gauss_markov_current_has_its_mean_and_correlation_time_and_stays_within_limits():
    """Over 2e5 s at h = 0.5 s (4e5 samples; limits 30 standard deviations away, never
    touched): the time average of the speed within 5 standard errors of its mean (the
    standard error of the mean of an OU process over a duration D is sd sqrt(2 T / D) =
    5e-4 m/s), its standard deviation sigma sqrt(T/2) within 2 %, and the correlation
    time from the lag-1 autocorrelation exp(-h/T) within 5 % (about 4.5 standard errors:
    sd(rho) = sqrt((1 - rho^2)/N), T = -h / ln rho)."""
    spec = gm()
    n = 400_000
    speed, azimuth, elevation = gauss_markov_series(spec, n)
    for x, p in ((speed, spec.speed), (azimuth, spec.azimuth)):
        sd = p.noise * math.sqrt(p.time_constant / 2.0)
        se = sd * math.sqrt(2.0 * p.time_constant / (n * spec.step))
        assert abs(x.mean() - p.mean) < 5.0 * se
        assert x.std() == pytest.approx(sd, rel=0.02)
        d = x - x.mean()
        rho = float(d[1:] @ d[:-1] / (d @ d))
        assert -spec.step / math.log(rho) == pytest.approx(p.time_constant, rel=0.05)
    assert np.all(elevation == 0.0)


def test_gauss_markov_current_is_clipped_to_its_limits():
    """Tight limits on a noisy process: every sample inside them, and both reached."""
    spec = gm(speed=dict(mean=0.5, time_constant=5.0, noise=0.2, limits=[0.3, 0.6]))
    speed = gauss_markov_series(spec, 20_000)[0]
    assert speed.min() == 0.3 and speed.max() == 0.6
    assert 0.0 < np.mean((speed == 0.3) | (speed == 0.6)) < 0.9


def test_the_same_seed_repeats_the_current_bit_for_bit_and_another_seed_does_not():
    a, b = pack_current(gm(), 0.0, 500.0), pack_current(gm(), 0.0, 500.0)
    assert a.vc.tobytes() == b.vc.tobytes()
    c = pack_current(gm(seed=8), 0.0, 500.0)
    assert np.max(np.abs(a.vc - c.vc)) > 1e-3
    # through a whole run: the trajectories are equal byte for byte
    m = helix_mission(duration=2.0, output_step=0.1).model_copy(update={"current": gm(step=0.05)})
    r1, r2 = simulate.run(m), simulate.run(m)
    assert r1.trajectory.tobytes() == r2.trajectory.tobytes()
    assert np.ptp(r1.trajectory[:, COL["current_x"]]) > 0.0


def test_current_series_from_speed_and_directions():
    """V0 = V (cos a cos b, cos a sin b, -sin a): azimuth from north toward east, elevation
    upward; the depth profile scales it, linearly between its depths."""
    spec = gm(elevation=dict(mean=0.3, time_constant=20.0, noise=0.02, limits=[-1.0, 1.0]),
              depth_profile=[[10.0, 1.0], [30.0, 0.5]])  # fmt: skip
    cur = pack_current(spec, 0.0, 50.0)
    v, b, a = gauss_markov_series(spec, cur.vc.shape[0])
    k = 17
    expect = v[k] * np.array([math.cos(a[k]) * math.cos(b[k]), math.cos(a[k]) * math.sin(b[k]), -math.sin(a[k])])
    for z, f in ((0.0, 1.0), (10.0, 1.0), (20.0, 0.75), (30.0, 0.5), (60.0, 0.5)):
        np.testing.assert_allclose(at(cur, k * spec.step, z)[0:3], f * expect, rtol=1e-13, atol=1e-15)
    assert at(cur, k * spec.step, 20.0)[6:9] == pytest.approx(-0.025 * expect, rel=1e-12)  # f' = -0.5/20 1/m


def test_a_run_without_a_current_has_zero_current_columns():
    r = simulate.run(helix_mission(duration=1.0, output_step=0.1))
    assert np.all(r.trajectory[:, COL["current_x"] : COL["current_z"] + 1] == 0.0)
    assert TRAJECTORY_COLUMNS[COL["dist_path"] + 1 : COL["dist_path"] + 4] == ("current_x", "current_y", "current_z")


# --------------------------------------------------------------------------- input
CURRENT_ERRORS = [
    ("model: constant\n  velocity: [0.3, -0.2]", "velocity:", "current.velocity: must have exactly 3 entries (got 2)"),
    ("model: swirl", "model:", "current.model: unknown current model 'swirl' (expected 'constant' or 'gauss_markov')"),
    (
        "velocity: [1, 2, 3]",
        "current:",
        "current.model: missing required field 'model' (expected 'constant' or 'gauss_markov')",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 0, noise: 0.01, limits: [0.0, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, 1]}",
        "speed:",
        "current.speed.time_constant: must be > 0 (got 0)",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 10, noise: 0.01, limits: [0.4, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, 1]}",
        "speed:",
        "current.speed.limits: the lower limit 0.4 is above the mean 0.3 (expected min <= mean <= max)",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 10, noise: 0.01, limits: [0.0, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, -0.5]}",
        "azimuth:",
        "current.azimuth.limits: the upper limit -0.5 is below the mean 0 (expected min <= mean <= max)",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 10, noise: 0.01, limits: [-0.1, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, 1]}",
        "speed:",
        "current.speed.limits: the lower limit -0.1 m/s is negative (expected a speed limit >= 0 m/s)",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 10, noise: -0.01, limits: [0.0, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, 1]}",
        "speed:",
        "current.speed.noise: must be >= 0 (got -0.01)",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 10, noise: 0.01, limits: [0.0, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, 1]}\n"
        "  elevation: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-2, 0.5]}",
        "elevation:",
        "current.elevation.limits: [-2, 0.5] rad reach beyond the vertical (expected limits within [-pi/2, pi/2] "
        "= [-1.5708, 1.5708] rad)",
    ),
    (
        "model: gauss_markov\n  speed: {mean: 0.3, time_constant: 10, noise: 0.01, limits: [0.0, 1.0]}\n"
        "  azimuth: {mean: 0.0, time_constant: 50, noise: 0.01, limits: [-1, 1]}\n  step: 0.00001",
        "step:",
        "current.step: 1e-05 s over a duration of 400 s needs 40000002 samples (expected at most 5000000: raise "
        "current.step)",
    ),
    (
        "model: constant\n  velocity: [1, 0, 0]\n  depth_profile: [[0, 1], [0, 0.5]]",
        "depth_profile:",
        "current.depth_profile: row 1: depth 0 m does not follow 0 m (expected strictly increasing depths)",
    ),
    (
        "model: constant\n  velocity: [1, 0, 0]\n  depth_profile: [[0, 1], [5, -0.5]]",
        "depth_profile:",
        "current.depth_profile: row 1: the speed factor -0.5 is negative (expected a factor >= 0)",
    ),
]


@pytest.mark.parametrize("block, where, message", CURRENT_ERRORS)
def test_bad_current_exits_2_with_one_line(tmp_path, block, where, message):
    """``auvpf run`` in a subprocess (cwd tmp_path): exit status 2, one line on stderr
    naming the file, the field and the line, nothing written, no traceback."""
    base = helix_text()
    text = base + f"current:\n  {block}\n"
    lines = text.splitlines()
    line = next(i for i in range(len(base.splitlines()), len(lines)) if where in lines[i]) + 1
    path = write_mission(tmp_path, text)
    res = subprocess.run([sys.executable, "-m", "auvpf", "run", str(path), "-o", "out"], cwd=tmp_path,
                         capture_output=True, text=True)  # fmt: skip
    assert res.returncode == 2, res.stderr
    assert res.stderr == f"{path}: {message} (line {line})\n"
    assert res.stdout == "" and not (tmp_path / "out").exists()


def test_resolved_mission_keeps_the_current_and_omits_still_water():
    m = helix_mission(duration=1.0)
    assert "current" not in resolved_mission_dict(m)
    with_current = m.model_copy(update={"current": gm()})
    d = resolved_mission_dict(with_current)
    assert d["current"]["seed"] == 7 and d["current"]["speed"]["mean"] == 0.5
    assert Mission.model_validate(d).current == with_current.current


# --------------------------------------------------------------------------- batch dispersion
def test_dispersion_of_a_constant_current_scales_and_turns_it():
    from auvpf import batch as B

    m = helix_mission(duration=2.0).model_copy(
        update={"current": ConstantCurrent(model="constant", velocity=[0.3, 0.4, 0.1])}
    )
    d = B.Dispersion(parameter_spread=0.1, current_speed_spread=0.2, current_direction_spread=0.5)
    base = np.array([0.3, 0.4, 0.1])
    factors, turns = [], []
    for run in range(40):
        v = np.array(B.draw_mission(m, d, 3, run).current.velocity)
        f = v[2] / base[2]
        factors.append(f)
        assert math.hypot(v[0], v[1]) == pytest.approx(f * 0.5, rel=1e-12)  # the horizontal part turned, scaled
        turns.append(math.atan2(v[1], v[0]) - math.atan2(0.4, 0.3))
    assert 0.8 <= min(factors) < 0.9 and 1.1 < max(factors) <= 1.2
    assert -0.5 <= min(turns) < -0.3 and 0.3 < max(turns) <= 0.5
    # the current's own stream: the plant draws are those of the same dispersion without it
    same = B.draw_mission(m, B.Dispersion(parameter_spread=0.1), 3, 7)
    assert B.draw_mission(m, d, 3, 7).vehicle == same.vehicle and same.current == m.current


def test_dispersion_of_a_gauss_markov_current_moves_its_means_limits_and_seed():
    from auvpf import batch as B

    m = helix_mission(duration=2.0).model_copy(update={"current": gm()})
    d = B.Dispersion(current_speed_spread=0.3, current_direction_spread=0.2, current_seed=True)
    seeds = set()
    for run in range(20):
        c = B.draw_mission(m, d, 1, run).current
        f, delta = c.speed.mean / 0.5, c.azimuth.mean - 1.0
        assert 0.7 <= f <= 1.3 and -0.2 <= delta <= 0.2
        assert c.speed.limits == pytest.approx([0.0, 2.0 * f]) and c.azimuth.limits == pytest.approx(
            [-2 + delta, 4 + delta]
        )
        seeds.add(c.seed)
    assert len(seeds) == 20
    assert B.draw_mission(m, B.Dispersion(current_speed_spread=0.3), 1, 0).current.seed == 7, "seed kept unless asked"


def test_a_current_dispersion_without_a_current_is_an_error(tmp_path):
    from auvpf import batch as B
    from auvpf.config import ConfigError
    from helpers import HELIX

    suite = tmp_path / "s.yaml"
    suite.write_text(f"scenarios:\n  - name: a\n    mission: {HELIX.as_posix()}\n    runs: 2\n"
                     "    dispersion: {current_speed_spread: 0.1}\n")  # fmt: skip
    with pytest.raises(ConfigError) as exc:
        B.load_suite(suite)
    assert exc.value.messages == [
        f"{suite}: scenarios.0.dispersion.current_speed_spread: the mission has no current to disperse (expected "
        "a mission with a 'current' key, or no current dispersion) (line 5)"
    ]


def test_batch_with_a_dispersed_current_reports_it_in_results(tmp_path):
    """auvpf batch (subprocess, cwd tmp_path) over a helix in a dispersed constant current:
    results.csv has the drawn current at current.velocity.* and the current metrics."""
    import csv

    mission = tmp_path / "m.yaml"
    mission.write_text(helix_text(duration=2.0) + "current:\n  model: constant\n  velocity: [0.2, 0.1, 0.0]\n")
    suite = tmp_path / "s.yaml"
    suite.write_text(f"scenarios:\n  - name: cur\n    mission: {mission.as_posix()}\n    runs: 3\n    seed: 4\n"
                     "    dispersion: {current_speed_spread: 0.2, current_direction_spread: 0.3}\n"
                     "    expectations: [status == ok, current.speed_max <= 0.3]\n")  # fmt: skip
    res = subprocess.run([sys.executable, "-m", "auvpf", "batch", str(suite), "-o", "out", "-q", "--no-plots",
                          "--workers", "1"], cwd=tmp_path, capture_output=True, text=True)  # fmt: skip
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader((tmp_path / "out" / "results.csv").open()))
    assert len(rows) == 3 and len({r["current.velocity.0"] for r in rows}) == 3
    for r in rows:
        v = np.array([float(r[f"current.velocity.{j}"]) for j in range(3)])
        assert float(r["current.speed_max"]) == pytest.approx(np.linalg.norm(v), rel=1e-12)
        assert 0.8 * math.hypot(0.2, 0.1) <= np.linalg.norm(v) <= 1.2 * math.hypot(0.2, 0.1)
