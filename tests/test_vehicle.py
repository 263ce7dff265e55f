"""The plant (13.1)-(13.9) against hand-computed cases and rotation identities."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from auvpf.config import load_vehicle
from auvpf.vehicle import disturbance, j1, j2, j2_inv, pack_vehicle, plant_rhs
from helpers import ROOT

VP = pack_vehicle(load_vehicle(ROOT / "configs" / "vehicles" / "stand-in.yaml"))
ZERO6 = np.zeros(6)


def _rhs(x, tau=(0.0, 0.0, 0.0, 0.0), tau_e=ZERO6):
    dx = np.zeros(13)
    plant_rhs(VP, np.asarray(x, float), *tau, np.asarray(tau_e, float), dx)
    return dx


@pytest.mark.parametrize("eta2", [(0.1, -0.3, 2.0), (-0.7, 0.4, -2.5), (0.0, 0.0, 0.0)])
def test_j1_is_the_zyx_rotation(eta2):
    phi, theta, psi = eta2
    R = np.array(j1(phi, theta, psi)).reshape(3, 3)
    ref = Rotation.from_euler("ZYX", [psi, theta, phi]).as_matrix()
    np.testing.assert_allclose(R, ref, atol=1e-14, err_msg="J1 (13.2)")
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)


def test_j2_inverse_and_consistency_with_j1():
    """J2 J2^-1 = I, and J1' = J1 S(v2) along eta2' = J2 v2 (13.1)."""
    phi, theta, psi = 0.3, -0.5, 1.2
    v2 = np.array([0.2, -0.1, 0.4])
    T = np.array(j2(phi, theta)).reshape(3, 3)
    Ti = np.array(j2_inv(phi, theta)).reshape(3, 3)
    np.testing.assert_allclose(T @ Ti, np.eye(3), atol=1e-14)
    d = T @ v2
    h = 1e-6
    Rp = np.array(j1(*(np.array([phi, theta, psi]) + h * d))).reshape(3, 3)
    Rm = np.array(j1(*(np.array([phi, theta, psi]) - h * d))).reshape(3, 3)
    S = np.array([[0, -v2[2], v2[1]], [v2[2], 0, -v2[0]], [-v2[1], v2[0], 0]])
    R = np.array(j1(phi, theta, psi)).reshape(3, 3)
    np.testing.assert_allclose((Rp - Rm) / (2 * h), R @ S, atol=1e-8)


def test_surge_thrust_at_rest():
    dx = _rhs(np.zeros(12), tau=(215.0, 0, 0, 0))
    assert dx[6] == pytest.approx(1.0)  # tau_u / m11
    assert np.all(dx[[0, 1, 2, 3, 4, 5, 7, 8, 9, 10, 11]] == 0.0)


def test_surge_damping_linear_quadratic_cubic():
    x = np.zeros(12)
    x[6] = 2.0
    dx = _rhs(x)
    assert dx[6] == pytest.approx(-(70 * 2 + 100 * 4 + 10 * 8) / 215.0)
    assert dx[0] == pytest.approx(2.0)  # x' = u at zero attitude


def test_coriolis_sway_from_surge_and_yaw():
    x = np.zeros(12)
    x[6], x[11] = 1.0, 0.5
    dx = _rhs(x)
    assert dx[7] == pytest.approx(-215.0 * 1.0 * 0.5 / 265.0)  # -m11 u r / m22
    # yaw: (m11 - m22) u v = 0 (v = 0); yaw damping on r
    assert dx[11] == pytest.approx(-(50 * 0.5 + 100 * 0.25 + 10 * 0.125) / 80.0)


def test_munk_moment_and_restoring():
    x = np.zeros(12)
    x[3], x[4] = 0.1, 0.2  # phi, theta
    x[6], x[8] = 2.0, 0.5  # u, w
    dx = _rhs(x)
    assert dx[9] == pytest.approx(-36.3 * math.sin(0.1) * math.cos(0.2) / 40.0)  # roll restoring (13.6)
    assert dx[10] == pytest.approx(((265.0 - 215.0) * 2.0 * 0.5 - 36.3 * math.sin(0.2)) / 80.0)


def test_disturbance_sum_of_sinusoids():
    db = np.array([1.0, 0, 0, 0, 0, 2.0])
    da = np.zeros((6, 2))
    dw = np.zeros((6, 2))
    dph = np.zeros((6, 2))
    da[0] = [0.5, 0.25]
    dw[0] = [0.2, 1.0]
    dph[0] = [0.0, 0.3]
    out = np.zeros(6)
    disturbance(3.0, db, da, dw, dph, out)
    assert out[0] == pytest.approx(1.0 + 0.5 * math.sin(0.6) + 0.25 * math.sin(3.3))
    assert out[5] == 2.0 and out[1] == 0.0
