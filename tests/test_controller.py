"""The controller (13.41)-(13.61): exact derivatives against central finite
differences, the certainty-equivalence identities, and the projection (13.52)."""

import math

import numpy as np
import pytest
from helpers import ce_problem, evaluate, helix_mission, random_feasible_state

from auvpf import controller as C
from auvpf import simulate as S
from auvpf.vehicle import j2

SEEDS = range(8)


@pytest.fixture(scope="module")
def prob():
    return S.build_problem(helix_mission())


@pytest.fixture(scope="module")
def ce():
    return ce_problem()


def _kinematic_direction(dx):
    """Direction of the 'known' derivative: eta1' = J1 v1, eta2' = J2 v2, s', with
    v1, v2 and the estimates held fixed."""
    d = np.zeros_like(dx)
    d[0:6] = dx[0:6]
    d[C.X_S] = dx[C.X_S]
    return d


def _fd(p, t, x, d, h, pick, dt=1.0):
    """Central difference of pick(closed loop) along (t, x) + h (dt, d)."""
    plus = pick(evaluate(p, t + dt * h, x + h * d))
    minus = pick(evaluate(p, t - dt * h, x - h * d))
    return (np.asarray(plus) - np.asarray(minus)) / (2.0 * h)


@pytest.mark.parametrize("seed", SEEDS)
def test_du_d_dv_dw_match_finite_differences(prob, seed):
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 1.3
    _, aux, *_ = evaluate(prob, t, x)
    for i, idx in ((7, C.ADUDV), (8, C.ADUDW)):
        d = np.zeros_like(x)
        d[i] = 1.0
        fd = _fd(prob, t, x, d, 1e-6, lambda r: r[1][C.AUD], dt=0.0)
        assert aux[idx] == pytest.approx(fd, rel=1e-6, abs=1e-7), f"du_d/d{'vw'[i - 7]}"


@pytest.mark.parametrize("seed", SEEDS)
def test_known_part_of_u_d_dot_matches_finite_difference(prob, seed):
    """u_d' minus (du_d/dv) v' + (du_d/dw) w' (13.47): the f1_6 regressor of (13.50)."""
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 0.7
    dx, aux, *_ = evaluate(prob, t, x)
    fd = _fd(prob, t, x, _kinematic_direction(dx), 1e-6, lambda r: r[1][C.AUD])
    assert aux[C.AUDK] == pytest.approx(fd, rel=1e-6, abs=1e-6), "known part of u_d'"


@pytest.mark.parametrize("seed", SEEDS)
def test_known_part_of_v2d_dot_matches_finite_difference(prob, seed):
    """v2d' with v1' = 0 (13.58), the -M2(...) part of F theta3."""
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 2.1
    dx, aux, *_ = evaluate(prob, t, x)
    fd = _fd(prob, t, x, _kinematic_direction(dx), 1e-6, lambda r: r[1][C.APD : C.ARD + 1])
    np.testing.assert_allclose(aux[C.AV2DK : C.AV2DK + 3], fd, rtol=1e-5, atol=1e-7, err_msg="known part of v2d'")


@pytest.mark.parametrize("seed", SEEDS)
def test_dv2d_dv1_matches_finite_difference(prob, seed):
    x = random_feasible_state(prob, np.random.default_rng(seed))
    t = 0.4
    _, aux, *_ = evaluate(prob, t, x)
    B = aux[C.AB : C.AB + 9].reshape(3, 3)
    for k in range(3):
        d = np.zeros_like(x)
        d[6 + k] = 1.0
        fd = _fd(prob, t, x, d, 1e-6, lambda r: r[1][C.APD : C.ARD + 1], dt=0.0)
        np.testing.assert_allclose(B[:, k], fd, rtol=1e-6, atol=1e-8, err_msg=f"dv2d/dv1 column {k}")


@pytest.mark.parametrize("seed", SEEDS)
def test_u0_partials_13_44(seed):
    rng = np.random.default_rng(seed)
    cp = np.zeros(C.NCP)
    cp[C.CU0], cp[C.CCHI1], cp[C.CCHI2], cp[C.CCHI3] = 5.0, 0.8, 2.0, 0.5
    t, de, h = rng.uniform(0, 3), rng.uniform(0, 10), 1e-6
    u0, dt, dde, ddep = C.u0_law(t, de, 0.0, cp)
    assert u0 == pytest.approx(5.0 * (1 - 0.8 * math.exp(-2 * t)) * math.exp(-0.5 * de), rel=1e-14)
    assert dt == pytest.approx((C.u0_law(t + h, de, 0.0, cp)[0] - C.u0_law(t - h, de, 0.0, cp)[0]) / (2 * h), rel=1e-7)
    assert dde == pytest.approx((C.u0_law(t, de + h, 0.0, cp)[0] - C.u0_law(t, de - h, 0.0, cp)[0]) / (2 * h), rel=1e-7)
    assert ddep == 0.0


@pytest.mark.parametrize("seed", SEEDS)
def test_u0_partials_13_96(seed):
    rng = np.random.default_rng(seed)
    cp = np.zeros(C.NCP)
    cp[C.CU0KIND] = C.U0_PARK
    cp[C.CU0], cp[C.CCHI1], cp[C.CCHI2] = 2.0, 0.3, 0.5
    t, de, dep, h = rng.uniform(0, 3), rng.uniform(0, 10), rng.uniform(0.1, 50), 1e-6
    u0, dt, dde, ddep = C.u0_law(t, de, dep, cp)
    assert u0 == pytest.approx(2.0 * (1 - math.exp(-0.3 * dep)) * math.exp(-0.5 * de), rel=1e-14)
    assert dt == 0.0
    assert dde == pytest.approx((C.u0_law(t, de + h, dep, cp)[0] - C.u0_law(t, de - h, dep, cp)[0]) / (2 * h), rel=1e-6, abs=1e-10)
    assert ddep == pytest.approx((C.u0_law(t, de, dep + h, cp)[0] - C.u0_law(t, de, dep - h, cp)[0]) / (2 * h), rel=1e-6, abs=1e-10)


# ---------------------------------------------------------------- certainty equivalence
def _closed_loop_fd(p, t, x, dx, pick, h=1e-6):
    return _fd(p, t, x, dx, h, pick)


@pytest.mark.parametrize("seed", SEEDS)
def test_ce_surge_error_dynamics(ce, seed):
    """m11 u~' = -(c1 + d11 + d_u2|u| + d_u3 u^2) u~ (13.53 with theta~ = 0, tau_E = 0)."""
    x = random_feasible_state(ce, np.random.default_rng(seed), estimates="true")
    t = 1.0
    dx, aux, *_ = evaluate(ce, t, x)
    dut = _closed_loop_fd(ce, t, x, dx, lambda r: r[1][C.AUT])
    vp, u, ut = ce.vp, x[6], aux[C.AUT]
    expected = -(ce.cp[C.CC1] + vp[6] + vp[12] * abs(u) + vp[13] * u * u) * ut / vp[0]
    assert dut == pytest.approx(expected, rel=1e-5, abs=1e-6), "u~'"


@pytest.mark.parametrize("seed", SEEDS)
def test_ce_distance_dynamics(ce, seed):
    """d_e' = -k1 (a1/d_e)(d_e - delta_e) - (a1/d_e) u~ (13.46)."""
    x = random_feasible_state(ce, np.random.default_rng(seed), estimates="true")
    t = 3.0
    dx, aux, *_ = evaluate(ce, t, x)
    dde = _closed_loop_fd(ce, t, x, dx, lambda r: r[1][C.ADE])
    cg = aux[C.ACG]
    expected = -ce.cp[C.CK1] * cg * (aux[C.ADE] - ce.cp[C.CDELTA]) - cg * aux[C.AUT]
    assert dde == pytest.approx(expected, rel=1e-6, abs=1e-7), "d_e'"


@pytest.mark.parametrize("seed", SEEDS)
def test_ce_orientation_error_dynamics(ce, seed):
    """eta_2gamma' = -K2 eta_2gamma + J2 v2~ (13.56)."""
    x = random_feasible_state(ce, np.random.default_rng(seed), estimates="true")
    t = 0.2
    dx, aux, *_ = evaluate(ce, t, x)
    eta = lambda r: np.array([0.0, r[1][C.AG1], r[1][C.AG2]])  # noqa: E731
    deta = _closed_loop_fd(ce, t, x, dx, eta)
    deta[0] = dx[3]
    T = np.array(j2(x[3], x[4])).reshape(3, 3)
    vt = aux[C.AVT1 : C.AVT3 + 1]
    K2 = ce.cp[C.CK2 : C.CK2 + 3]
    expected = -K2 * np.array([x[3], aux[C.AG1], aux[C.AG2]]) + T @ vt
    np.testing.assert_allclose(deta, expected, rtol=1e-6, atol=1e-8, err_msg="eta_2gamma'")


def _c2(m44, m55, m66, p, q, r):
    return np.array([[0, m66 * r, -m55 * q], [-m66 * r, 0, m44 * p], [m55 * q, -m44 * p, 0]])


@pytest.mark.parametrize("seed", SEEDS)
def test_ce_attitude_error_dynamics(ce, seed):
    """M2 v2~' = -C2(v2) v2~ - (K3 + D2(v2)) v2~ - J2^T eta_2gamma (13.62, theta~ = 0)."""
    x = random_feasible_state(ce, np.random.default_rng(seed), estimates="true")
    t = 0.9
    dx, aux, *_ = evaluate(ce, t, x)
    dvt = _closed_loop_fd(ce, t, x, dx, lambda r: r[1][C.AVT1 : C.AVT3 + 1])
    vp = ce.vp
    p, q, r = x[9:12]
    vt = aux[C.AVT1 : C.AVT3 + 1]
    D2 = np.diag([vp[9] + vp[18] * abs(p) + vp[19] * p * p,
                  vp[10] + vp[20] * abs(q) + vp[21] * q * q,
                  vp[11] + vp[22] * abs(r) + vp[23] * r * r])  # fmt: skip
    K3 = np.diag(ce.cp[C.CK3 : C.CK3 + 3])
    T = np.array(j2(x[3], x[4])).reshape(3, 3)
    eta = np.array([x[3], aux[C.AG1], aux[C.AG2]])
    rhs = -_c2(vp[3], vp[4], vp[5], p, q, r) @ vt - (K3 + D2) @ vt - T.T @ eta
    np.testing.assert_allclose(np.diag(vp[3:6]) @ dvt, rhs, rtol=1e-5, atol=1e-5, err_msg="M2 v2~'")


@pytest.mark.parametrize("seed", SEEDS)
def test_regressors_reproduce_13_57_with_disturbance(seed):
    """M2 v2~' = -C2 v2~ - D2 v2~ + F theta3 + G theta4(t) + tau_2 (13.57), where theta4(t)
    holds the instantaneous disturbances: checks every column of F and G."""
    m = helix_mission()
    p = S.build_problem(m)
    p.cp[C.CG1 : C.CG4 + 1] = 0.0
    x = random_feasible_state(p, np.random.default_rng(100 + seed))
    t = 5.0
    dx, aux, e, ed, F, G, tau_e = evaluate(p, t, x)
    dvt = _fd(p, t, x, dx, 1e-6, lambda r: r[1][C.AVT1 : C.AVT3 + 1])
    vp = p.vp
    th3 = p.nominal[C.N1 + C.N2 : C.N1 + C.N2 + C.N3]
    m11, m22, m33, m44, m55, m66 = vp[:6]
    th4 = np.array([[tau_e[3 + j], (mj / m11) * tau_e[0], (mj / m22) * tau_e[1], (mj / m33) * tau_e[2]]
                    for j, mj in enumerate((m44, m55, m66))]).ravel()  # fmt: skip
    pq, qq, rq = x[9:12]
    vt = aux[C.AVT1 : C.AVT3 + 1]
    D2 = np.diag([vp[9] + vp[18] * abs(pq) + vp[19] * pq * pq,
                  vp[10] + vp[20] * abs(qq) + vp[21] * qq * qq,
                  vp[11] + vp[22] * abs(rq) + vp[23] * rq * rq])  # fmt: skip
    tau2 = aux[C.ATP : C.ATR + 1]
    rhs = -_c2(m44, m55, m66, pq, qq, rq) @ vt - D2 @ vt + F @ th3 + G @ th4 + tau2
    np.testing.assert_allclose(np.diag(vp[3:6]) @ dvt, rhs, rtol=1e-5, atol=1e-5, err_msg="(13.57)")


# ---------------------------------------------------------------- projection (13.52)
@pytest.mark.parametrize("omega_m,mu", [(10.0, 0.5), (1.0, 0.05), (250.0, 12.5)])
def test_projection_properties(omega_m, mu):
    rng = np.random.default_rng(7)
    for _ in range(2000):
        est = rng.uniform(-(omega_m + mu), omega_m + mu)
        varpi = rng.normal(0, 10)
        pr = C.proj(varpi, est, omega_m, mu)
        assert abs(pr) <= abs(varpi) + 1e-15  # property 3
        omega = rng.uniform(-omega_m, omega_m)
        assert (omega - est) * pr >= (omega - est) * varpi - 1e-12  # property 4


def test_projection_keeps_estimate_within_bound():
    """Integrating est' = gamma proj(varpi, est) with a persistent outward push stays
    within omega_M + mu (property 1)."""
    omega_m, mu, est, h = 10.0, 0.5, 7.0, 1e-4
    for _ in range(200000):
        est += h * 10.0 * C.proj(50.0, est, omega_m, mu)
    assert omega_m < est <= omega_m + mu


def test_projection_is_continuous_across_the_boundary():
    omega_m, mu = 10.0, 0.5
    a = C.proj(3.0, omega_m - 1e-9, omega_m, mu)
    b = C.proj(3.0, omega_m + 1e-9, omega_m, mu)
    assert a == pytest.approx(b, abs=1e-8)


def test_theta_tables_are_consistent():
    m = helix_mission()
    nom = C.theta_nominal(m.vehicle, m.disturbance_bound())
    v = m.vehicle
    assert len(C.THETA_NAMES) == len(C.THETA_EXPR) == C.NTH == 96
    assert nom[6] == pytest.approx(v.m11 * v.m33 / v.m22)  # theta1_7 (13.51)
    assert nom[16] == pytest.approx(0.2 * v.m11 * 1.1)  # theta2_1 = tau_Eu^max
    assert nom[C.N1 + C.N2 + 17] == pytest.approx(v.m44 / v.m11)  # theta3_18
