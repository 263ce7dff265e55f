"""The full torpedo plant (auvpf/plants/torpedo.py, issue 21).

* Against PythonVehicleSimulator's published model: states recorded from its own
  right-hand side integrated accurately (tests/data/remus100_fossen_reference.json; how,
  its fields "rhs" and "integrator" say), on its own step schedule (A), a turning circle
  of ours (B) and A in a current (C).
* Against the plant's equations written independently here in matrix form (Fossen 2021:
  M_RB from its block formula, C from Kirchhoff's equations as a matrix with the published
  entries zeroed, g from the weight and buoyancy vectors, fin moments as r x F), at random
  states for two vehicles and every option, and along a simulated trajectory (finite
  differences of the simulated velocities).
* The mass matrix: symmetric positive definite, its numbers, and a non-positive-definite
  one refused; a second vehicle with other numbers (no hidden REMUS constant).
"""

from __future__ import annotations

import io
import itertools
import json
import math
import tokenize

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from auvpf.actuators.fins import fins_model
from auvpf.config import ConfigError, load_vehicle
from auvpf.config.torpedo import lamb_k_factors, mass_matrices
from auvpf.core.open_loop import open_loop_rhs
from auvpf.plants import torpedo as T
from helpers import ROOT

REMUS = ROOT / "configs" / "vehicles" / "remus100-fossen.yaml"
SECOND = ROOT / "tests" / "data" / "torpedo-second.yaml"
REFERENCE = ROOT / "tests" / "data" / "remus100_fossen_reference.json"
COLUMNS = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "rudder", "stern", "rpm"]
# per coordinate: m, rad, m/s, rad/s, rad, rpm
TOL = [0.02] * 3 + [1e-3] * 3 + [1e-3] * 3 + [1e-3] * 3 + [1e-5, 1e-5, 1e-3]


@pytest.fixture(scope="module")
def remus():
    desc = load_vehicle(REMUS)
    return desc, T.build_torpedo(desc)


@pytest.fixture(scope="module")
def second():
    desc = load_vehicle(SECOND)
    return desc, T.build_torpedo(desc)


def _cur(current):
    cur = np.zeros(9)
    if current:
        beta = math.radians(current["direction_deg"])
        cur[0], cur[1] = current["speed"] * math.cos(beta), current["speed"] * math.sin(beta)
    return cur


def _rhs(tp, cmd, cur):
    dx, tau = np.zeros(15), np.zeros(7)
    zero = np.zeros(6)
    fm = fins_model(tp, 1.0, 12)

    def f(t, s):
        open_loop_rhs(tp, fm, s, cmd, cur, zero, dx, tau)
        return dx.copy()

    return f


def simulate(tp, rows, duration, cur, times, rtol=1e-10, dense=False):
    """Piece by piece between the schedule's breakpoints (rows: t_from, rudder_deg,
    stern_deg, rpm), from rest at the origin; the states at ``times`` (15 x len), and the
    pieces' dense solutions."""
    rows = [r for r in rows if r[0] < duration]
    edges = [r[0] for r in rows] + [duration]
    s = np.zeros(15)
    out, sols = {}, []
    for k, r in enumerate(rows):
        t0, t1 = edges[k], edges[k + 1]
        cmd = np.array([math.radians(r[1]), math.radians(r[2]), r[3]])
        tev = sorted({t for t in times if t0 < t <= t1} | {t1})
        sol = solve_ivp(
            _rhs(tp, cmd, cur), (t0, t1), s, method="DOP853", rtol=rtol, atol=rtol, t_eval=tev, dense_output=dense
        )
        assert sol.success, sol.message
        for j, t in enumerate(tev):
            out[t] = sol.y[:, j]
        s = sol.y[:, -1].copy()
        sols.append((t0, t1, cmd, sol))
    return np.array([out[t] for t in times]).T, sols


# ------------------------------------------------------------------- published model
def test_reference_file_says_where_it_comes_from():
    ref = json.loads(REFERENCE.read_text())
    assert ref["pvs_commit"] == "c717e073d7a839dcb5956cf20c595132f1fa249a"
    assert ref["integrator"].startswith("scipy.integrate.solve_ivp, method DOP853")
    assert ref["rtol"] == ref["atol"] == 1e-10
    assert set(ref["schedules"]) == {"A", "B", "C"}


@pytest.mark.parametrize("name", ["A", "B", "C"])
def test_matches_published_model(remus, name):
    """auvpf's plant integrated with DOP853 (rtol = atol = 1e-10) against the states
    recorded from PVS's own right-hand side, every recorded time and coordinate; positions
    within 2 cm (measured: below 1e-6 m)."""
    _, tp = remus
    sched = json.loads(REFERENCE.read_text())["schedules"][name]
    times = [float(t) for t in sched["states"]]
    got, _ = simulate(tp, sched["rows"], sched["duration"], _cur(sched["current"]), times)
    for j, t in enumerate(times):
        want = sched["states"][f"{t:g}"]
        for i, c in enumerate(COLUMNS):
            np.testing.assert_allclose(
                got[i, j],
                want[c],
                rtol=0,
                atol=TOL[i],
                err_msg=f"schedule {name}: {c} at t = {t:g} s",
            )


def test_published_step_test_end(remus):
    """peers.md: PVS's step test ends near x = 130.7, y = 3.7, z = -39.5 m."""
    _, tp = remus
    sched = json.loads(REFERENCE.read_text())["schedules"]["A"]
    got, _ = simulate(tp, sched["rows"], 150.0, np.zeros(9), [150.0])
    np.testing.assert_allclose(got[0:3, 0], [130.7, 3.7, -39.5], atol=0.05, err_msg="x, y, z at 150 s")


# ---------------------------------------------------- the equations, in matrix form
def skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def kirchhoff(M, nu):
    """C(nu) of Fossen 2021, Theorem 3.2, as a matrix."""
    M = 0.5 * (M + M.T)
    a1 = M[:3, :3] @ nu[:3] + M[:3, 3:] @ nu[3:]
    a2 = M[3:, :3] @ nu[:3] + M[3:, 3:] @ nu[3:]
    C = np.zeros((6, 6))
    C[:3, 3:] = -skew(a1)
    C[3:, :3] = -skew(a1)
    C[3:, 3:] = -skew(a2)
    return C


def rzyx(phi, theta, psi):
    cx, sx, cy, sy, cz, sz = (
        math.cos(phi),
        math.sin(phi),
        math.cos(theta),
        math.sin(theta),
        math.cos(psi),
        math.sin(psi),
    )
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1.0]])
    ry = np.array([[cy, 0, sy], [0, 1.0, 0], [-sy, 0, cy]])
    rx = np.array([[1.0, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ ry @ rx


def matrices(desc):
    """M_RB by the block formula [[m I, -m S(r_g)], [m S(r_g), I_g - m S(r_g)^2]] (not the
    H^T M H of the plant's builder), M_A from the file (Lamb's: the builder's, checked
    against PVS below)."""
    L, D, rho = desc.hull.length, desc.hull.diameter, desc.water.density
    a, b = L / 2, D / 2
    if desc.mass.rigid_body.kind == "spheroid":
        m = 4 / 3 * math.pi * rho * a * b * b
        inertia = [2 / 5 * m * b * b, 1 / 5 * m * (a * a + b * b), 1 / 5 * m * (a * a + b * b)]
    else:
        m, inertia = desc.mass.rigid_body.mass, desc.mass.rigid_body.inertia
    S = skew(np.array(desc.mass.cg))
    m_rb = np.block([[m * np.eye(3), -m * S], [m * S, np.diag(inertia) - m * S @ S]])
    if desc.added_mass.kind == "matrix":
        m_a = np.array(desc.added_mass.matrix, float)
    else:
        m_a = mass_matrices(desc)[1]
    return m, m_rb, m_a


def reference_rhs(desc, x, cmd, cur, tau_e=None):
    """The torpedo model of the plant's docstring in matrix form, from the file's numbers."""
    tau_e = np.zeros(6) if tau_e is None else tau_e
    ch = desc.choices
    rho, grav = desc.water.density, desc.water.gravity
    L, D = desc.hull.length, desc.hull.diameter
    m, m_rb, m_a = matrices(desc)
    M = m_rb + m_a
    eta, nu = x[:6], x[6:12]
    phi, theta, psi = eta[3:]
    R = rzyx(phi, theta, psi)
    Tth = np.array(
        [
            [1, math.sin(phi) * math.tan(theta), math.cos(phi) * math.tan(theta)],
            [0, math.cos(phi), -math.sin(phi)],
            [0, math.sin(phi) / math.cos(theta), math.cos(phi) / math.cos(theta)],
        ]
    )
    deta = np.concatenate([R @ nu[:3], Tth @ nu[3:]])
    # current
    z_dot = deta[2]
    acc_c = cur[3:6] + cur[6:9] * z_dot
    if ch.current_frame == "rotation":
        nuc = R.T @ cur[0:3]
        dnuc = R.T @ acc_c - np.cross(nu[3:], nuc)
    else:
        Rz = rzyx(0.0, 0.0, psi)
        nuc = Rz.T @ np.array([cur[0], cur[1], 0.0])
        dnuc = np.array([nu[5] * nuc[1], -nu[5] * nuc[0], 0.0]) + Rz.T @ np.array([acc_c[0], acc_c[1], 0.0])
    nur = nu - np.concatenate([nuc, np.zeros(3)])
    ur, vr, wr = nur[:3]
    U_r = np.linalg.norm(nur[:3])
    # actuators
    fr, fs, pp = desc.fins.rudder, desc.fins.stern, desc.propeller
    lim = [math.radians(fr.limit_deg), math.radians(fs.limit_deg), pp.limit_rpm]
    act = np.clip(x[12:15], -np.array(lim), lim)
    dact = (np.clip(cmd, -np.array(lim), lim) - act) / [fr.time_constant, fs.time_constant, pp.time_constant]
    # propeller: T = rho D^4 KT(J) n^2, KT linear in J = Va/(n D)
    U = U_r if ch.advance_speed == "water" else np.linalg.norm(nu[:3])
    Va = (1 - pp.wake_fraction) * U
    n = act[2] / 60
    if n > 0:
        J = Va / (n * pp.diameter)
        KT = pp.kt_0 + (pp.kt_j_max - pp.kt_0) / pp.j_max * J
        KQ = pp.kq_0 + (pp.kq_j_max - pp.kq_0) / pp.j_max * J
        thrust, torque = rho * pp.diameter**4 * KT * n * n, rho * pp.diameter**5 * KQ * n * n
    else:
        thrust, torque = rho * pp.diameter**4 * pp.kt_0 * n * abs(n), rho * pp.diameter**5 * pp.kq_0 * n * abs(n)
    tau = np.array([(1 - pp.thrust_deduction) * thrust, 0, 0, ch.roll_torque_factor * torque, 0, 0])
    # fins: force at the fin, moment r x F
    for fin, d, u2, axis in ((fr, act[0], ur**2 + vr**2, 1), (fs, act[1], ur**2 + wr**2, 2)):
        q = 0.5 * rho * u2 * fin.area_each * fin.count * fin.cl_delta
        F = np.zeros(3)
        F[0], F[axis] = -q * d * d, -q * d
        tau += np.concatenate([F, np.cross(fin.position, F)])
    # hull lift and drag
    S = desc.hull.planform_area_factor * L * D
    AR = D * D / S
    alpha = math.atan2(wr, ur)
    CL = math.pi * AR / (1 + math.sqrt(1 + (AR / 2) ** 2)) * alpha
    CD = desc.hull.drag_coefficient * math.pi * (D / 2) ** 2 / S
    CD += CL * CL / (math.pi * desc.hull.oswald_efficiency * AR)
    qS = 0.5 * rho * U_r**2 * S
    tau[0] += -math.cos(alpha) * qS * CD + math.sin(alpha) * qS * CL
    tau[2] += -math.sin(alpha) * qS * CD - math.cos(alpha) * qS * CL
    # cross-flow strips
    nst = ch.crossflow_strips
    if ch.crossflow_rule == "pvs_endpoints":
        xs = np.linspace(-L / 2, L / 2, nst + 1)
    else:
        xs = -L / 2 + (np.arange(nst) + 0.5) * L / nst
    c = 0.5 * rho * D * desc.crossflow.cd_2d * L / nst
    vl = vr + xs * nu[5]
    tau[1] += np.sum(-c * np.abs(vl) * vl)
    tau[5] += np.sum(-c * xs * np.abs(vl) * vl)
    if ch.crossflow_vertical:
        wl = wr - xs * nu[4]
        tau[2] += np.sum(-c * np.abs(wl) * wl)
        tau[4] += np.sum(c * xs * np.abs(wl) * wl)
    # Coriolis
    C_A = kirchhoff(m_a, nur)
    if ch.munk_terms == "zeroed":
        for i, j in ((5, 1), (1, 5), (5, 3), (3, 5), (6, 1), (1, 6), (6, 2), (2, 6)):
            C_A[i - 1, j - 1] = 0.0
    C = kirchhoff(m_rb, nur) + C_A
    # damping
    W = m * grav
    B = W if desc.mass.buoyancy == "neutral" else desc.mass.buoyancy
    rg, rb = np.array(desc.mass.cg), np.array(desc.mass.cb)
    k = rg[2] * W - rb[2] * B
    dm = desc.damping
    fade = math.exp(-ch.damping_fade_rate * U_r)
    Dm = np.diag(
        [
            M[0, 0] / dm.surge_time_constant * fade,
            M[1, 1] / dm.sway_time_constant * fade,
            M[2, 2] / dm.heave_time_constant,
            2 * dm.roll_damping_ratio * math.sqrt(k / M[3, 3]) * M[3, 3],
            2 * dm.pitch_damping_ratio * math.sqrt(k / M[4, 4]) * M[4, 4],
            M[5, 5] / dm.yaw_time_constant,
        ]
    )
    # restoring: g = -[f_g + f_b; r_g x f_g + r_b x f_b], f_g = R^T (0, 0, W), f_b = -R^T (0, 0, B)
    fg, fb = R.T @ [0, 0, W], -R.T @ [0, 0, B]
    g = -np.concatenate([fg + fb, np.cross(rg, fg) + np.cross(rb, fb)])
    dnur = np.linalg.solve(M, tau + tau_e - C @ nur - Dm @ nur - g)
    return np.concatenate([deta, dnur + np.concatenate([dnuc, np.zeros(3)]), dact]), tau


def _random_state(rng, desc):
    x = np.zeros(15)
    x[:12] = rng.normal(size=12) * [5, 5, 5, 0.3, 0.3, 3, 0.8, 0.3, 0.3, 0.3, 0.3, 0.3]
    x[6] += 1.5
    fr, fs, pp = desc.fins.rudder, desc.fins.stern, desc.propeller
    x[12] = rng.uniform(-1.2, 1.2) * math.radians(fr.limit_deg)  # sometimes beyond the limit
    x[13] = rng.uniform(-1.2, 1.2) * math.radians(fs.limit_deg)
    x[14] = rng.uniform(-0.3, 1.2) * pp.limit_rpm
    cmd = np.array(
        [
            rng.uniform(-1.3, 1.3) * math.radians(fr.limit_deg),
            rng.uniform(-1.3, 1.3) * math.radians(fs.limit_deg),
            rng.uniform(-0.2, 1.3) * pp.limit_rpm,
        ]
    )
    cur = rng.normal(size=9) * [0.3, 0.3, 0.05, 0.01, 0.01, 0.001, 0.02, 0.02, 0.002]
    return x, cmd, cur


CHOICE_VARIANTS = [
    {},
    {"munk_terms": "full"},
    {"advance_speed": "water"},
    {"current_frame": "rotation"},
    {"crossflow_vertical": True},
    {"crossflow_rule": "midpoint", "crossflow_strips": 7},
    {"damping_fade_rate": 0.0, "roll_torque_factor": 1.0},
]


@pytest.mark.parametrize("vehicle", ["remus", "second"])
@pytest.mark.parametrize("variant", range(len(CHOICE_VARIANTS)))
def test_kernel_matches_matrix_form(vehicle, variant, request):
    """torpedo_rhs against :func:`reference_rhs` at 50 random states (fins and rpm
    sometimes beyond their limits, a current with a rate and a depth gradient, tau_E),
    each option alone; relative error 1e-10 per entry."""
    desc, _ = request.getfixturevalue(vehicle)
    desc = desc.model_copy(update={"choices": desc.choices.model_copy(update=CHOICE_VARIANTS[variant])})
    tp = T.build_torpedo(desc)
    rng = np.random.default_rng(100 + variant)
    dx, tau = np.zeros(15), np.zeros(7)
    fm = fins_model(tp, 1.0, 12)
    for k in range(50):
        x, cmd, cur = _random_state(rng, desc)
        tau_e = rng.normal(size=6)
        open_loop_rhs(tp, fm, x, cmd, cur, tau_e, dx, tau)
        want, _ = reference_rhs(desc, x, cmd, cur, tau_e)
        for i, c in enumerate(COLUMNS):
            np.testing.assert_allclose(
                dx[i],
                want[i],
                rtol=1e-10,
                atol=1e-10 * (1 + np.abs(want).max()),
                err_msg=f"{vehicle}, choices {CHOICE_VARIANTS[variant]}: d{c}/dt, state {k}",
            )


def test_actuator_force_output(remus):
    """tau_act holds the fins' and the propeller's generalized force (without hull terms)."""
    _, tp = remus
    x = np.zeros(15)
    x[6], x[12], x[13], x[14] = 1.5, 0.1, -0.05, 1200.0
    dx, tau = np.zeros(15), np.zeros(7)
    T.torpedo_rhs(tp, x, (0.1, -0.05, 1200.0), np.zeros(6), np.zeros(9), dx, tau)
    q_r = 0.5 * 1026 * 1.5**2 * 2 * 0.00665 * 0.5
    q_s = 0.5 * 1026 * 1.5**2 * 2 * 0.00665 * 0.7
    np.testing.assert_allclose(tau[1], -q_r * 0.1, rtol=1e-12, err_msg="rudder side force Y_r")
    np.testing.assert_allclose(tau[2], q_s * 0.05, rtol=1e-12, err_msg="stern-plane heave force Z_s")
    np.testing.assert_allclose(tau[5], -0.8 * -q_r * 0.1, rtol=1e-12, err_msg="rudder yaw moment x_r Y_r")
    np.testing.assert_allclose(tau[4], 0.8 * q_s * 0.05, rtol=1e-12, err_msg="stern pitch moment -x_s Z_s")


def test_plant_equation_along_trajectory(remus):
    """On schedule B in a current, the simulated velocities' central differences (dense
    output, h = 1e-3 s) against the matrix-form equations at the simulated states: the
    plant equation M nu_r' + C nu_r + D nu_r + g = tau holds along the trajectory."""
    desc, tp = remus
    sched = json.loads(REFERENCE.read_text())["schedules"]["B"]
    cur = _cur({"speed": 0.25, "direction_deg": -60.0})
    _, sols = simulate(tp, sched["rows"], 60.0, cur, [60.0], dense=True)
    h = 1e-3
    checked = 0
    for t0, t1, cmd, sol in sols:
        for t in np.linspace(t0 + 0.5, t1 - 0.5, 7):
            fd = (sol.sol(t + h) - sol.sol(t - h)) / (2 * h)
            want, _ = reference_rhs(desc, sol.sol(t), cmd, cur)
            for i, c in enumerate(COLUMNS):
                np.testing.assert_allclose(
                    fd[i], want[i], rtol=0, atol=2e-6 * (1 + abs(want[i])), err_msg=f"d{c}/dt at t = {t:.2f} s"
                )
            checked += 1
    assert checked == 7 * len(sols)


# -------------------------------------------------------------------- mass matrix
def test_mass_matrix_symmetric_positive_definite(remus, second):
    for desc, _ in (remus, second):
        m_rb, m_a = mass_matrices(desc)
        M = m_rb + m_a
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-14, err_msg=f"{desc.name}: M symmetric")
        assert np.linalg.eigvalsh(M)[0] > 0, f"{desc.name}: M positive definite"
        np.testing.assert_allclose(
            m_rb,
            matrices(desc)[1],
            rtol=1e-13,
            atol=1e-13,
            err_msg=f"{desc.name}: M_RB = H^T M_CG H against the block formula",
        )


def test_remus_numbers(remus):
    """The derived values quoted in remus100-fossen.yaml's header."""
    desc, tp = remus
    m_rb, m_a = mass_matrices(desc)
    M = m_rb + m_a
    np.testing.assert_allclose(m_rb[0, 0], 31.029, atol=5e-4, err_msg="m")
    np.testing.assert_allclose(
        np.diag(M), [31.868, 60.467, 60.467, 0.15803, 7.4664, 7.4540], rtol=1e-4, err_msg="diag M"
    )
    np.testing.assert_allclose(
        [M[0, 4], M[4, 0], M[1, 3], M[3, 1]],
        [0.62059, 0.62059, -0.62059, -0.62059],
        rtol=1e-4,
        err_msg="CG coupling m z_g",
    )
    np.testing.assert_allclose(
        lamb_k_factors(0.8, 0.095), [0.027036, 0.94870, 0.85065], rtol=1e-4, err_msg="Lamb's k1, k2, k'"
    )
    np.testing.assert_allclose(tp.hydro.cd_0, 0.055960, rtol=1e-4, err_msg="CD_0")
    np.testing.assert_allclose(tp.rest.zw, 0.02 * 304.40, rtol=1e-4, err_msg="z_g W")
    assert tp.hydro.cf_n == 21 and tp.hydro.cf_w == pytest.approx(0.08), "21 stations of L/20"


def test_non_positive_definite_mass_matrix_refused(tmp_path):
    """A vehicle file whose M = M_RB + M_A has a negative eigenvalue: one line, the file
    and the field named."""
    text = SECOND.read_text()
    assert text.count("[0.0, 0.0, -2.1, 0.0, 12.5, 0.0]") == 1
    p = tmp_path / "bad-mass.yaml"
    p.write_text(text.replace("[0.0, 0.0, -2.1, 0.0, 12.5, 0.0]", "[0.0, 0.0, -2.1, 0.0, -40.0, 0.0]"))
    with pytest.raises(ConfigError) as exc:
        load_vehicle(p)
    (msg,) = exc.value.messages
    assert (
        msg.startswith(f"{p}: ")
        and "mass matrix M = M_RB + M_A is not positive definite: its smallest eigenvalue is -" in msg
    ), msg


def test_bad_files_report_every_problem(tmp_path):
    text = REMUS.read_text()
    text = text.replace("  length: 1.6 ", "  length: -1.6 ").replace("kind: lamb", "kind: lamb\n  colour: red")
    text = text.replace("munk_terms: zeroed", "munk_terms: half")
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_vehicle(p)
    lines = exc.value.messages
    assert len(lines) == 3, lines
    assert any("hull.length: must be > 0 (got -1.6)" in s for s in lines), lines
    assert any("added_mass" in s and "colour" in s for s in lines), lines
    assert any("choices.munk_terms: must be one of 'zeroed', 'full' (got 'half')" in s for s in lines), lines
    assert all(s.startswith(f"{p}: ") for s in lines)


def test_asymmetric_added_mass_refused(tmp_path):
    text = SECOND.read_text().replace("[0.0, 55.0, 0.0, 0.0, 0.0, 2.0]", "[0.0, 55.0, 0.0, 0.0, 0.0, 2.5]")
    p = tmp_path / "asym.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_vehicle(p)
    (msg,) = exc.value.messages
    assert (
        msg == f"{p}: added_mass.matrix: must be symmetric: entry (2,6) is 2.5, entry (6,2) is 2 (expected equal "
        "entries) (line 30)"
    )


# ----------------------------------------------------------- another torpedo vehicle
def test_second_vehicle_runs_to_its_own_steady_speed(second):
    """The second vehicle straight ahead at 1500 rpm, fins at 0: after 60 s its surge
    speed is where the thrust balances the drag of its own numbers, (1 - t) rho D^4 KT(J)
    n^2 = 1/2 rho S CD_0 u^2 + d11 exp(-k u) u (the small pitch and roll change it by
    less than 1 %)."""
    desc, tp = second
    got, _ = simulate(tp, [[0.0, 0.0, 0.0, 1500.0]], 60.0, np.zeros(9), [60.0], rtol=1e-8)
    assert np.all(np.isfinite(got))
    u = got[6, 0]
    m_rb, m_a = mass_matrices(desc)
    pp, L, D, rho = desc.propeller, desc.hull.length, desc.hull.diameter, desc.water.density
    n = 25.0

    def balance(u):
        J = (1 - pp.wake_fraction) * u / (n * pp.diameter)
        KT = pp.kt_0 + (pp.kt_j_max - pp.kt_0) / pp.j_max * J
        S = desc.hull.planform_area_factor * L * D
        drag = 0.5 * rho * S * desc.hull.drag_coefficient * math.pi * D * D / 4 / S * u * u
        d11 = (m_rb + m_a)[0, 0] / desc.damping.surge_time_constant * math.exp(-2.0 * u)
        return (1 - pp.thrust_deduction) * rho * pp.diameter**4 * KT * n * n - drag - d11 * u

    from scipy.optimize import brentq

    u_eq = brentq(balance, 0.1, 10.0)
    assert 2.0 < u_eq < 5.0
    np.testing.assert_allclose(u, u_eq, rtol=0.01, err_msg="steady surge speed, m/s")


def test_no_remus_constant_in_the_code():
    """No number of REMUS 100 (or of PVS's model) among the numeric literals of the
    plant's module: they all come from the vehicle file."""
    src = (ROOT / "auvpf" / "plants" / "torpedo.py").read_text()
    toks = list(tokenize.generate_tokens(io.StringIO(src).readline))
    numbers = {
        float(tok.string)
        for prev, tok in itertools.pairwise(toks)
        if tok.type == tokenize.NUMBER and prev.string != "["
    }  # not the tuple indices
    remus = {
        1026,
        1.6,
        0.19,
        0.02,
        1525,
        0.944,
        0.056,
        0.14,
        0.4566,
        0.07,
        0.1798,
        0.0312,
        0.6632,
        0.00665,
        0.7,
        0.42,
        0.3,
        0.8,
        20,
        15,
        9.81,
        0.1,
    }
    assert not numbers & remus, sorted(numbers & remus)
