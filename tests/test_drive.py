"""``auvpf drive`` (open loop on the full plant) and ``auvpf nominal`` (issue 21): the
published step test through the CLI against the figures recorded from
PythonVehicleSimulator's equations (tests/data/remus100_fossen_reference.json), a
second schedule and a current of our own, the outputs, and every bad input with its
exact message and exit code."""

from __future__ import annotations

import inspect
import json
import math

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from auvpf.cli.app import main
from auvpf.config import Vehicle, load_schedule, load_vehicle
from auvpf.config.torpedo import mass_matrices
from auvpf.layout import DRIVE_COLUMNS
from auvpf.run.drive import drive
from helpers import ROOT

REMUS = ROOT / "configs" / "vehicles" / "remus100-fossen.yaml"
SECOND = ROOT / "tests" / "data" / "torpedo-second.yaml"
REFERENCE = json.loads((ROOT / "tests" / "data" / "remus100_fossen_reference.json").read_text())
HEADER = "t,rudder_deg,stern_deg,rpm\n"


def runner() -> CliRunner:
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


def _schedule_file(path, rows):
    path.write_text(HEADER + "".join(",".join(f"{v:g}" for v in r) + "\n" for r in rows))
    return path


def _ned(current):
    if not current:
        return (0.0, 0.0, 0.0)
    beta = math.radians(current["direction_deg"])
    return (current["speed"] * math.cos(beta), current["speed"] * math.sin(beta), 0.0)


@pytest.fixture(scope="module")
def step_test(tmp_path_factory):
    """PVS's step test through the CLI: rudder 5 deg until 100 s, stern planes -5 deg
    until 50 s, 1525 rpm, 150 s."""
    d = tmp_path_factory.mktemp("drive")
    sched = _schedule_file(d / "step.csv", REFERENCE["schedules"]["A"]["rows"])
    res = runner().invoke(main, ["drive", "remus100-fossen", "--inputs", str(sched), "--duration", "150",
                                 "-o", str(d / "out")])  # fmt: skip
    return res, d / "out"


def _check_states(traj, columns, states, label):
    t = traj[:, columns.index("t")]
    for ts, want in states.items():
        (i,) = np.flatnonzero(np.abs(t - float(ts)) < 1e-9)
        for c in ("x", "y", "z"):
            assert abs(traj[i, columns.index(c)] - want[c]) < 0.02, f"{label}: {c} at t = {ts} s"
        for c in ("phi", "theta", "psi", "u", "v", "w", "p", "q", "r"):
            assert abs(traj[i, columns.index(c)] - want[c]) < 1e-3, f"{label}: {c} at t = {ts} s"
        assert abs(traj[i, columns.index("rpm")] - want["rpm"]) < 1e-3, f"{label}: rpm at t = {ts} s"
        for c in ("rudder", "stern"):
            assert abs(traj[i, columns.index(c)] - want[c]) < 1e-5, f"{label}: {c} at t = {ts} s"


def test_step_test_matches_the_published_equations(step_test):
    """Acceptance: the positions within 2 cm of DOP853 (rtol 1e-10) on PVS's own
    right-hand side, commit c717e07, at 10, 25, ..., 150 s (measured: 3.7e-8 m)."""
    res, out = step_test
    assert res.exit_code == 0, res.output + res.stderr
    assert REFERENCE["pvs_commit"] == "c717e073d7a839dcb5956cf20c595132f1fa249a"
    with open(out / "trajectory.csv") as fh:
        header = fh.readline().strip().split(",")
    assert tuple(header) == DRIVE_COLUMNS
    traj = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    assert traj.shape == (1501, len(DRIVE_COLUMNS))
    _check_states(traj, list(DRIVE_COLUMNS), REFERENCE["schedules"]["A"]["states"], "step test")
    # the commands in force: stern -5 deg until 50 s, then 0; 1525 rpm from t = 0
    t = traj[:, 0]
    stern_cmd, rpm_cmd = traj[:, DRIVE_COLUMNS.index("stern_cmd")], traj[:, DRIVE_COLUMNS.index("rpm_cmd")]
    np.testing.assert_allclose(stern_cmd[t < 50.0], math.radians(-5.0), rtol=1e-9)  # %.10g in the CSV
    np.testing.assert_array_equal(stern_cmd[t >= 50.0], 0.0)
    np.testing.assert_array_equal(rpm_cmd, 1525.0)
    # from rest at the origin, actuators at zero
    np.testing.assert_array_equal(traj[0, 1:16], 0.0)


def test_step_test_outputs_and_summary(step_test):
    res, out = step_test
    assert sorted(p.name for p in out.iterdir()) == ["actuators.png", "depth.png", "plan_view.png", "speed.png",
                                                     "summary.json", "trajectory.csv"]  # fmt: skip
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "ok" and s["duration_s"] == 150.0 and s["current_ned"] == [0.0, 0.0, 0.0]
    assert s["integration"] == {"method": "rk4", "max_step_s": 0.01, "steps": 15000, "output_step_s": 0.1}
    end = REFERENCE["schedules"]["A"]["states"]["150"]
    assert abs(s["final"]["x"] - end["x"]) < 0.02 and abs(s["final"]["z"] - end["z"]) < 0.02
    prop, rudder = s["actuators"]["propeller"], s["actuators"]["rudder"]
    assert prop["unit"] == "rpm" and prop["limit"] == 1525.0
    assert prop["saturation_fraction"] == 1.0 and prop["longest_at_limit_s"] == 150.0 and prop["at_end"] is True
    assert rudder["unit"] == "deg" and rudder["limit"] == 15.0 and rudder["saturation_fraction"] == 0.0
    assert rudder["max_abs_cmd"] == pytest.approx(5.0, rel=1e-12)
    assert s["notes"] == []
    f = s["final"]
    assert res.stdout == (f"drive remus100-fossen: ok, 150 s; final x, y, z = {f['x']:.4g}, {f['y']:.4g}, "
                          f"{f['z']:.4g} m, speed {f['speed']:.4g} m/s, heading {f['psi']:.4g} rad; at a limit: "
                          f"propeller 100 % -> {out}\n")  # fmt: skip
    assert res.stderr == ""


@pytest.mark.parametrize("name", ["B", "C"])
def test_own_schedules_match_the_published_equations(tmp_path, name):
    """Schedule B (our own: 1200 rpm, rudder 15 deg from 10 s, stern planes 10 deg from 40
    to 70 s) and C (the step test in a current of 0.3 m/s towards 30 deg), against the
    recorded figures."""
    ref = REFERENCE["schedules"][name]
    sched = load_schedule(_schedule_file(tmp_path / "s.csv", ref["rows"]))
    r = drive(load_vehicle(REMUS), sched, ref["duration"], _ned(ref["current"]))
    assert r.status == "ok" and r.notes == []
    _check_states(r.trajectory, list(r.columns), ref["states"], f"schedule {name}")


def test_second_vehicle_drives(tmp_path):
    """Another torpedo AUV (tests/data/torpedo-second.yaml, every number different and
    every departure taken) through the same command: a turn, with the clipped command
    said on stderr and in summary.json."""
    sched = _schedule_file(tmp_path / "s.csv", [[0, 30, 0, 1500], [20, 0, 0, 1500]])
    res = runner().invoke(main, ["drive", str(SECOND), "--inputs", str(sched), "--duration", "40", "-o",
                                 str(tmp_path / "o"), "--no-plots"])  # fmt: skip
    assert res.exit_code == 0, res.output + res.stderr
    note = f"{sched}: line 2: rudder_deg 30 is beyond the rudder's limit of 25 deg: clipped to 25"
    assert res.stderr == f"auvpf: {note}\n"
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["notes"] == [note]
    assert s["actuators"]["rudder"]["saturation_fraction"] == 0.5
    assert s["actuators"]["rudder"]["longest_at_limit_s"] == 20.0 and s["actuators"]["rudder"]["at_end"] is False
    assert abs(s["turn"]["heading_change_rad"]) > 1.0
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["summary.json", "trajectory.csv"]


def test_breakpoints_off_the_output_grid(tmp_path):
    """A row at t = 0.05 s (between saved rows): the command starts there exactly; the
    same drive with the row at t = 0 shifted by 0.05 s agrees after the shift."""
    v = load_vehicle(REMUS)
    a = drive(v, load_schedule(_schedule_file(tmp_path / "a.csv", [[0.05, 10, 0, 1000]])), 5.05)
    b = drive(v, load_schedule(_schedule_file(tmp_path / "b.csv", [[0.0, 10, 0, 1000]])), 5.0)
    np.testing.assert_array_equal(a.trajectory[0, 1:], 0.0)
    # a at 0.1 + k*0.1 against b at 0.05 + k*0.1: b's grid lacks those, compare b's end with a's end
    np.testing.assert_allclose(a.trajectory[-1, 1:16], b.trajectory[-1, 1:16], rtol=0, atol=1e-9)


# ------------------------------------------------------------------------------ bad input
def _bad(tmp_path, args, text=None):
    sched = tmp_path / "bad.csv"
    if text is not None:
        sched.write_text(text)
    res = runner().invoke(main, ["drive", *args(sched), "-o", str(tmp_path / "o")])
    return res, sched


@pytest.mark.parametrize(
    "text, message",
    [
        ("0,5,0,1000\n", "line 1: no header: got '0,5,0,1000' (expected the header t,rudder_deg,stern_deg,rpm, "
                         "then rows of four numbers)"),
        (HEADER + "0,0,0,1000\n20,5,0,1000\n10,0,0,1000\n",
         "line 4: t = 10 s is not after the previous row's t = 20 s (expected the rows in increasing time order)"),
        (HEADER + "0,0,0\n", "line 2: 3 values (expected 4: t,rudder_deg,stern_deg,rpm)"),
        (HEADER + "0,0,x,1000\n", "line 2: 'x' is not a number (expected 4 numbers: t,rudder_deg,stern_deg,rpm)"),
        (HEADER + "-1,0,0,1000\n", "line 2: t = -1 s is negative (expected t >= 0)"),
        (HEADER + "0,nan,0,1000\n", "line 2: a value that is not finite (expected finite numbers)"),
        (HEADER, "no rows after the header (expected at least one row t,rudder_deg,stern_deg,rpm)"),
    ],
)  # fmt: skip
def test_bad_schedule(tmp_path, text, message):
    res, sched = _bad(tmp_path, lambda s: ["remus100-fossen", "--inputs", str(s), "--duration", "1"], text)
    assert res.exit_code == 2
    assert res.stderr == f"{sched}: {message}\n"
    assert res.stdout == "" and not (tmp_path / "o").exists()


def test_fin_beyond_limit_clipped_and_said(tmp_path):
    res, sched = _bad(tmp_path, lambda s: ["remus100-fossen", "--inputs", str(s), "--duration", "2", "--no-plots",
                                           "--quiet"], HEADER + "0,-20,16,2000\n")  # fmt: skip
    assert res.exit_code == 0, res.stderr
    assert res.stderr == (
        f"auvpf: {sched}: line 2: rudder_deg -20 is beyond the rudder's limit of 15 deg: clipped to -15\n"
        f"auvpf: {sched}: line 2: stern_deg 16 is beyond the stern's limit of 15 deg: clipped to 15\n"
        f"auvpf: {sched}: line 2: rpm 2000 is beyond the propeller's limit of 1525 rpm: clipped to 1525\n"
    )
    assert res.stdout == ""
    traj = np.loadtxt(tmp_path / "o" / "trajectory.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(traj[:, DRIVE_COLUMNS.index("rudder_cmd")], math.radians(-15.0), rtol=1e-9)
    assert np.all(np.abs(traj[:, DRIVE_COLUMNS.index("rudder")]) <= math.radians(15.0))


def test_non_positive_definite_mass_matrix(tmp_path):
    text = SECOND.read_text()
    bad = tmp_path / "bad-vehicle.yaml"
    bad.write_text(text.replace("[0.0, 0.0, -2.1, 0.0, 12.5, 0.0]", "[0.0, 0.0, -2.1, 0.0, -40.0, 0.0]"))
    res, _ = _bad(tmp_path, lambda s: [str(bad), "--inputs", str(s), "--duration", "1"], HEADER + "0,0,0,0\n")
    assert res.exit_code == 2
    (line,) = res.stderr.splitlines()
    assert line.startswith(f"{bad}: (top level): mass matrix M = M_RB + M_A is not positive definite: its "
                           "smallest eigenvalue is -")  # fmt: skip
    assert not (tmp_path / "o").exists()


def test_vehicle_not_found_or_not_a_full_plant(tmp_path):
    res, _ = _bad(tmp_path, lambda s: ["remus1000", "--inputs", str(s), "--duration", "1"], HEADER + "0,0,0,0\n")
    assert res.exit_code == 2
    assert res.stderr.startswith("remus1000: no such file, nor a shipped vehicle of that name (expected a path, "
                                 "or one of: ")  # fmt: skip
    assert "remus100-fossen" in res.stderr
    diag = ROOT / "configs" / "vehicles" / "remus100.yaml"
    res, _ = _bad(tmp_path, lambda s: [str(diag), "--inputs", str(s), "--duration", "1"], HEADER + "0,0,0,0\n")
    assert res.exit_code == 2
    assert res.stderr == (f"{diag}: (top level): auvpf drive takes a full-plant vehicle file (expected "
                          "'plant: torpedo', as configs/vehicles/remus100-fossen.yaml)\n")  # fmt: skip


def test_bad_options(tmp_path):
    res, sched = _bad(tmp_path, lambda s: ["remus100-fossen", "--inputs", str(s), "--duration", "1", "--current",
                                           "0", "nan", "0"], HEADER + "0,0,0,0\n")  # fmt: skip
    assert res.exit_code == 2 and res.stderr == "--current: expected three finite numbers VN VE VD, m/s\n"
    res, _ = _bad(tmp_path, lambda s: ["remus100-fossen", "--inputs", str(s), "--duration", "0"], HEADER + "0,0,0,0\n")
    assert res.exit_code == 2 and "--duration" in res.stderr and "Traceback" not in res.stderr
    res, _ = _bad(tmp_path, lambda s: ["remus100-fossen", "--inputs", str(tmp_path / "none.csv"), "--duration", "1"])
    assert res.exit_code == 2
    assert res.stderr == f"{tmp_path / 'none.csv'}: file not found (expected an existing schedule file)\n"


def test_rows_after_the_duration_are_said(tmp_path):
    res, sched = _bad(tmp_path, lambda s: ["remus100-fossen", "--inputs", str(s), "--duration", "1", "--no-plots",
                                           "-q"], HEADER + "0,0,0,500\n1,5,0,500\n3,0,0,0\n")  # fmt: skip
    assert res.exit_code == 0
    assert res.stderr == f"auvpf: {sched}: line 3 and 1 more: at or after --duration 1 s, not used\n"


def test_a_mission_refuses_a_full_plant_vehicle(tmp_path):
    """Until the closed loop runs on the full plant, a mission naming such a file gets
    one line saying so."""
    text = (ROOT / "missions" / "helix.yaml").read_text()
    import re

    new, n = re.subn(r"(?m)^vehicle: .*$", f"vehicle: {REMUS}", text)
    assert n == 1
    new = new.replace("../configs/", f"{ROOT}/configs/")
    p = tmp_path / "m.yaml"
    p.write_text(new)
    res = runner().invoke(main, ["check", str(p)])
    assert res.exit_code == 2
    assert (
        f"vehicle: {REMUS} is a full-plant vehicle file (plant: torpedo), which auvpf drive and auvpf nominal "
        "take; a mission takes the chapter's diagonal model" in res.stderr
    )
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.stderr


# ------------------------------------------------------------------------------ nominal
def test_nominal_prints_a_diagonal_vehicle_file(tmp_path):
    """``auvpf nominal remus100-fossen --speed 1.5``: a vehicle file of the chapter's
    model class, by the rule of auvpf.config.nominal (masses diag(M); the figures of
    /work/notes/21-full-model.md section 7)."""
    res = runner().invoke(main, ["nominal", "remus100-fossen", "--speed", "1.5"])
    assert res.exit_code == 0, res.stderr
    p = tmp_path / "nominal.yaml"
    p.write_text(res.stdout)
    nom = load_vehicle(p)
    assert isinstance(nom, Vehicle)
    m_rb, m_a = mass_matrices(load_vehicle(REMUS))
    np.testing.assert_allclose([nom.m11, nom.m22, nom.m33, nom.m44, nom.m55, nom.m66], np.diag(m_rb + m_a),
                               rtol=1e-15)  # fmt: skip
    rho, s_hull, d = 1026.0, 0.7 * 1.6 * 0.19, 0.19
    cd0 = 0.42 * math.pi * (d / 2) ** 2 / s_hull
    assert nom.d_u2 == pytest.approx(0.5 * rho * s_hull * cd0, rel=1e-12)
    assert nom.d11 == pytest.approx((m_rb + m_a)[0, 0] / 20 * math.exp(-3.0 * 1.5), rel=1e-12)
    assert nom.restoring_roll == nom.restoring_pitch == pytest.approx(0.02 * m_rb[0, 0] * 9.81, rel=1e-12)
    assert nom.d33 == pytest.approx(55.74, abs=0.01) and nom.d_v2 == pytest.approx(196.13, abs=0.01)
    assert nom.d_r2 == pytest.approx(28.93, abs=0.01)
    munk = runner().invoke(main, ["nominal", "remus100-fossen", "--speed", "1.5", "--masses", "munk_free"])
    got = yaml.safe_load(munk.stdout)
    assert got["m22"] == got["m33"] == got["m11"] == nom.m11


def test_nominal_bad_speed():
    res = runner().invoke(main, ["nominal", "remus100-fossen", "--speed", "0"])
    assert res.exit_code == 2 and res.stderr == "--speed: 0 (expected a finite, non-zero cruise speed in m/s)\n"
