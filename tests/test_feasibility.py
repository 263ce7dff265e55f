"""Projection bounds over the plant box (13.52), the premise rows of `auvpf check`, and
rho1, rho2 (13.66, 13.72) over the set that the projection keeps."""

import math

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from auvpf.batch import Dispersion, draw_mission
from auvpf.cli.app import main
from auvpf.config import AXES, load_mission
from auvpf.controllers.do_pan.parameters import (
    BOX_KEYS,
    N1,
    N2,
    N3,
    N4,
    NTH,
    THETA_MONOMIALS,
    theta_bounds,
    theta_nominal,
)
from auvpf.core.guards import DE_STAR
from auvpf.layout import THETA_NAMES
from auvpf.run import feasibility, simulate
from auvpf.run.problem import build_problem
from helpers import HELIX, helix_mission
from mission_files import GAINS, helix_text, write_mission

SPREAD = 0.15


def _box(m):
    """(nominal constants of controller.BOX_KEYS as an array, tau_max) of a mission."""
    tau = m.disturbance_bound()
    return np.array([float(getattr(m.nominal, k)) for k in BOX_KEYS[:-6]] + list(tau)), tau


def _theta_at(values):
    """Every theta at the constants ``values`` (controller.BOX_KEYS order)."""
    env = dict(zip(BOX_KEYS, values, strict=True))
    return theta_nominal(env, values[-6:])


def test_bounds_are_the_closed_form_over_the_box():
    """omega_M,i = |nominal_i| (1 + s)^P / (1 - s)^N, P and N the sums of the positive and
    negative exponents of the monomial theta_i."""
    m = helix_mission()
    nom = theta_nominal(m.nominal, m.disturbance_bound())
    bound = theta_bounds(m.nominal, m.disturbance_bound(), SPREAD)
    for i, mono in enumerate(THETA_MONOMIALS):
        P = sum(e for _, e in mono if e > 0)
        N = -sum(e for _, e in mono if e < 0)
        assert bound[i] == pytest.approx(abs(nom[i]) * (1 + SPREAD) ** P / (1 - SPREAD) ** N, rel=1e-14), THETA_NAMES[i]
    # the monomials are the table: m11*m33/m22 is m11 m33 m22^-1, m11^2/m22 is m11^2 m22^-1
    assert THETA_MONOMIALS[6] == (("m11", 1), ("m33", 1), ("m22", -1))
    assert THETA_MONOMIALS[7] == (("m11", 2), ("m22", -1))
    assert THETA_MONOMIALS[N1 + 1] == (("m11", 1), ("m22", -1), ("tau_Ev_max", 1))


def test_bounds_against_brute_force_sampling_of_the_box():
    """An independent check of the corner enumeration: 20 000 random points of the whole
    30-dimensional box (uniform and its corners) never exceed the bound, and the random
    corners reach it exactly for every entry."""
    m = helix_mission()
    c0, tau = _box(m)
    bound = theta_bounds(m.nominal, tau, SPREAD)
    rng = np.random.default_rng(5)
    inside = np.max(
        [np.abs(_theta_at(c0 * rng.uniform(1 - SPREAD, 1 + SPREAD, c0.size))) for _ in range(10000)], axis=0
    )
    corners = np.max([np.abs(_theta_at(c0 * rng.choice([1 - SPREAD, 1 + SPREAD], c0.size))) for _ in range(10000)],
                     axis=0)  # fmt: skip
    assert np.all(inside <= bound * (1 + 1e-13)) and np.all(corners <= bound * (1 + 1e-13))
    np.testing.assert_allclose(corners, bound, rtol=1e-13, err_msg="the largest corner is the bound")
    assert np.all(inside >= 0.9 * bound)  # uniform samples come close, from below


def test_the_old_bound_missed_most_of_the_box():
    """The issue's figures: with omega_M = 1.15 |nominal|, 58 of the 81 theta1 and theta3
    entries could lie outside their bound, the worst by 1.15^2/0.85 = 1.556."""
    m = helix_mission()
    nom = np.abs(theta_nominal(m.nominal, m.disturbance_bound()))
    ratio = theta_bounds(m.nominal, m.disturbance_bound(), SPREAD) / nom
    parametric = np.r_[0:N1, N1 + N2 : N1 + N2 + N3]
    assert int(np.sum(ratio[parametric] > 1.15 + 1e-12)) == 58
    assert ratio.max() == pytest.approx(1.15**2 / 0.85, rel=1e-14)
    assert ratio.min() == pytest.approx(1.15, rel=1e-14)  # theta1_1 = m22, theta2_1 = tau_Eu_max, ...


def _true_theta(m):
    axes = m.disturbance_axes()
    return np.abs(theta_nominal(m.vehicle, [axes[a].bound() for a in AXES]))


def test_random_plants_inside_the_box_keep_every_theta_within_its_bound():
    """Plants and disturbances drawn as suites/robustness.yaml does (every parameter and
    disturbance amplitude within +-15 %): every true theta within omega_M, and both
    premise rows hold."""
    m = helix_mission()
    disp = Dispersion(parameter_spread=SPREAD, disturbance_amplitude_spread=SPREAD, disturbance_phase=True)
    worst = 0.0
    for run in range(60):
        d = draw_mission(m, disp, 11, run)
        prob = build_problem(d)
        np.testing.assert_array_equal(prob.bound, build_problem(m).bound)  # bounds from nominal only
        ratio = _true_theta(d) / prob.bound
        assert np.all(ratio <= 1.0), f"run {run}: {THETA_NAMES[int(np.argmax(ratio))]}"
        worst = max(worst, float(ratio.max()))
        rows = feasibility.premise_conditions(prob, d)
        assert [r["holds"] for r in rows] == [True, True], rows
        assert all(r["role"] == "warning" and r["unit"] == "1" for r in rows)
    assert worst > 0.8  # the draws do reach into the box


def _outside(tmp_path, factor=1.3):
    """helix.yaml with the stand-in as nominal_vehicle and a plant whose m22 is ``factor``
    times nominal."""
    data = yaml.safe_load(HELIX.read_text())
    vehicle = yaml.safe_load((HELIX.parent / data["vehicle"]).read_text())
    data["vehicle"] = {**vehicle, "m22": vehicle["m22"] * factor}
    data["nominal_vehicle"] = vehicle
    data["gains"] = str(HELIX.parent / data["gains"])
    data["gains_for"] = {k: str(HELIX.parent / v) for k, v in data["gains_for"].items()}
    path = tmp_path / "outside.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_plant_outside_the_box_is_a_warning_row_not_a_refusal(tmp_path):
    res = CliRunner().invoke(main, ["check", str(_outside(tmp_path))])
    assert res.exit_code == 0, res.output
    rows = [ln for ln in res.output.splitlines() if ln.startswith("13.52, premise")]
    # columns: value, limit, unit, margin, holds, role
    assert rows[0].split()[-6:] == ["0.3", "0.15", "1", "-0.15", "no", "warning"] and "(worst: m22)" in rows[0]
    # theta1_1 = m22 has the smallest bound relative to m22: 1.15 m22_nominal; 1.3/1.15 = 1.13043
    assert rows[1].split()[-6:] == ["1.13043", "1", "1", "-0.130435", "no", "warning"]
    assert "(worst: theta1_1 = m22)" in rows[1] and len(rows) == 2
    assert res.output.splitlines()[-1].endswith(
        "; warning, not met: plant and disturbance bounds within nominal +-0.15 (worst: m22) (13.52, premise), "
        "|theta_i| <= omega_M,i for every true theta_i (worst: theta1_1 = m22) (13.52, premise); a run does not "
        "need it")  # fmt: skip
    res = CliRunner().invoke(main, ["check", str(_outside(tmp_path, 1.1))])
    rows = [ln for ln in res.output.splitlines() if ln.startswith("13.52, premise")]
    assert len(rows) == 2 and all(ln.split()[-2:] == ["yes", "warning"] for ln in rows), res.output
    assert "warning, not met" not in res.output


def test_rho_is_the_worst_case_over_the_projection_set():
    """rho1, rho2 (13.66, 13.72) = 1/2 sum (2 omega_M + mu)^2/gamma + 0.2785 sum eps, and no
    estimate of the invariant set |est| <= omega_M + mu, with any true theta within its
    bound, gives a larger 1/2 theta~^T Gamma^-1 theta~ + 0.2785 sum eps."""
    m = helix_mission()
    prob = build_problem(m)
    rho1, rho2 = feasibility.rho_bounds(prob, m)
    g = m.gains
    n12 = N1 + N2
    gam = np.array([g.gamma_theta1] * N1 + [g.gamma_theta2] * N2 + [g.gamma_theta3] * N3 + [g.gamma_theta4] * N4)
    w = (2 * prob.bound + prob.mu) ** 2 / gam
    assert rho2 == pytest.approx(0.5 * w[:n12].sum() + 0.2785 * sum(g.epsilon_2), rel=1e-14)
    assert rho1 == pytest.approx(0.5 * w[n12:].sum() + 0.2785 * sum(g.epsilon_4), rel=1e-14)
    rng = np.random.default_rng(3)
    lim = prob.bound + prob.mu
    for _ in range(2000):
        est = rng.uniform(-1, 1, NTH) * lim
        theta = rng.uniform(-1, 1, NTH) * prob.bound
        v = 0.5 * (theta - est) ** 2 / gam
        assert v[:n12].sum() + 0.2785 * sum(g.epsilon_2) <= rho2
        assert v[n12:].sum() + 0.2785 * sum(g.epsilon_4) <= rho1
    # the corner est = -(omega_M + mu), theta = omega_M attains it
    v = 0.5 * (prob.bound + lim) ** 2 / gam
    assert v[:n12].sum() + 0.2785 * sum(g.epsilon_2) == pytest.approx(rho2, rel=1e-14)


def test_rho_bounds_the_estimate_errors_along_a_run():
    """Along 30 s of the helix run, 1/2 theta~^T Gamma^-1 theta~ of each loop stays below the
    parameter part of rho2 and rho1."""
    m = helix_mission(duration=30.0)
    res = simulate.run(m)
    prob = build_problem(m)
    rho1, rho2 = feasibility.rho_bounds(prob, m)
    g = m.gains
    err = theta_nominal(m.vehicle, m.disturbance_bound()) - res.estimates[:, 1:]
    n12 = N1 + N2
    gam = np.array([g.gamma_theta1] * N1 + [g.gamma_theta2] * N2 + [g.gamma_theta3] * N3 + [g.gamma_theta4] * N4)
    v = 0.5 * err**2 / gam
    assert np.max(v[:, :n12].sum(axis=1)) <= rho2 - 0.2785 * sum(g.epsilon_2)
    assert np.max(v[:, n12:].sum(axis=1)) <= rho1 - 0.2785 * sum(g.epsilon_4)


def test_check_says_where_rho_comes_from():
    rows = {
        c["equation"] + " " + c["name"]: c
        for c in feasibility.prepare(build_problem(helix_mission()), helix_mission())[1]
    }
    assert "13.77 delta_e >= d_e* + rho_u/k1 (rho2 over the projection set)" in rows
    assert "13.93 bound on |eta_2gamma(t)| < arccos(0.5) (rho1 over the projection set)" in rows


def _check_rows(path):
    """The conditions `auvpf check` prints for the mission file ``path`` (feasibility.prepare), by equation and name."""
    m = load_mission(path)
    return {c["equation"] + " " + c["name"]: c for c in feasibility.prepare(build_problem(m), m)[1]}


def test_check_takes_kappa_k1_with_the_bounded_approach_term(tmp_path):
    """With gains.u_approach_max = U the second condition of (13.77) is delta_e >= d_e* +
    rho_u/(kappa k1), kappa = tanh(k1 delta_e/U)/(k1 delta_e/U) (docs/controller.md 4.16);
    the other conditions and rho_u are those of the printed term. U = 0.05 m/s on the helix
    (k1 = 0.5/s, delta_e = 0.2 m): k1 delta_e/U = 2, kappa = tanh(2)/2 = 0.482."""
    (tmp_path / "gains.yaml").write_text(GAINS.read_text() + "u_approach_max: 0.05\n")
    bounded_path = write_mission(tmp_path, helix_text().replace(GAINS.as_posix(), "gains.yaml"))
    plain, bounded = _check_rows(HELIX), _check_rows(bounded_path)
    kappa = math.tanh(2.0) / 2.0
    assert feasibility.approach_slope(0.5, 0.2, 0.05) == pytest.approx(kappa, rel=1e-15)
    assert feasibility.approach_slope(0.5, 0.2, 0.0) == 1.0, "unset: the printed slope"
    old = "13.77 delta_e >= d_e* + rho_u/k1 (rho2 over the projection set)"
    new = "13.77 delta_e >= d_e* + rho_u/(kappa k1) (u_approach_max; rho2 over the projection set)"
    assert old in plain and new not in plain
    assert new in bounded and old not in bounded
    a, b = plain[old], bounded[new]
    assert a["value"] == b["value"] == 0.2
    assert b["limit"] - DE_STAR == pytest.approx((a["limit"] - DE_STAR) / kappa, rel=1e-12)
    assert b["margin"] == pytest.approx(0.2 - b["limit"], rel=1e-12) and not b["holds"]
    same = [k for k in plain if k != old]
    assert [k for k in bounded if k != new] == same
    for k in ("13.77 sigma2 > 2 k1",):
        assert bounded[k] == plain[k]
    res = CliRunner().invoke(main, ["check", str(bounded_path)])
    assert res.exit_code == 0, res.output
    assert any(ln.startswith("13.77") and "rho_u/(kappa k1) (u_approach_max" in ln for ln in res.stdout.splitlines())


def test_sigma1_uses_the_smallest_damping_of_the_box_plus_k3():
    """sigma1 (13.66) = min(1, 2 min K2, 2 min_j((1 - s) d_jj + k3j) / ((1 + s) max m_jj))."""
    m = helix_mission()
    base = m.gains.model_copy(update={"K2": [1.0, 1.0, 1.0]})  # so that the D20 + K3 term decides
    mm = m.model_copy(update={"gains": base})
    expected = 2 * (0.85 * 30.0 + 2.0) / (1.15 * 80.0)
    assert feasibility._sigma1(mm) == pytest.approx(min(1.0, expected), rel=1e-14)
    assert math.isclose(feasibility._sigma1(m), 0.1)  # 2 lambda_min(K2) for section 13.7


def test_a_closed_relation_holds_at_its_limit():
    """a_e(t0) = a_e^0 meets (13.95) (>=), as the start rule counts it; a strict one does not."""
    at = feasibility._cond("a_e(t0) >= a_e^0", "13.95", 1.0, 1.0, 0.0, "m", "start")
    assert at["holds"] and at["margin"] == 0.0
    assert feasibility._cond("|(phi, gamma1, gamma2)| <= delta_0", "13.93", 1.0, 1.0, 0.0, "rad")["holds"]
    assert not feasibility._cond("|gamma1| < pi/2", "13.40", 1.0, 1.0, 0.0, "rad")["holds"]
    assert not feasibility._cond("sigma2 > 2 k1", "13.77", 0.2, 0.2, 0.0, "1/s")["holds"]
    assert not feasibility._cond("a_e(t0) >= a_e^0", "13.95", 0.5, 1.0, -0.5, "m")["holds"]


def test_check_of_a_built_waypoints_mission_says_a_e_at_a_e0_holds(tmp_path):
    """The default start of a waypoints mission built from options is at a_e = a_e^0 = 1 m."""
    points = tmp_path / "route.csv"
    points.write_text("x,y,z\n0,0,10\n50,0,10\n50,50,12\n")
    res = CliRunner().invoke(main, ["check", str(points)])
    assert res.exit_code == 0, res.output
    (row,) = [line for line in res.stdout.splitlines() if line.startswith("13.95")]
    assert row.split()[-6:] == ["1", "1", "m", "0", "yes", "start"]
