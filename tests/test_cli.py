"""The output files (auvpf.report) and the command line (auvpf.cli).

Most tests drive ``auvpf run`` with a synthetic SimResult put in place of the core, so
that they check the files, metrics and exit codes on known numbers; the last ones run
the real compiled core on a 5 s copy of the helix mission.
"""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from auvpf.actuators.limited import NACT
from auvpf.cli import common as cli_common
from auvpf.cli.app import main
from auvpf.cli.common import summary_line
from auvpf.config import ConfigError, Mission, load_mission, resolved_mission_dict
from auvpf.controllers.interface import ADE, NAUX
from auvpf.core.output import P_DE_INT, P_STEADY, P_STEADY_T, _peaks
from auvpf.layout import THETA_NAMES, TRAJECTORY_COLUMNS
from auvpf.report.figures import draw
from auvpf.report.figures.draw import _draw_plots
from auvpf.report.files import DATA_FILES, PLOT_FILES, write_outputs
from auvpf.report.summary import STEADY_FRACTION, summarise
from auvpf.run import simulate as simulate_mod
from auvpf.run.problem import build_problem
from auvpf.run.simulate import COLD_COMPILE_S, SimResult, _buffers
from helpers import HELIX, ROOT
from mission_files import VEHICLE, helix_text, line_of, write_mission

COLUMNS = tuple(
    "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,s,x_d,y_d,z_d,d_e,gamma1,gamma2,u_d,p_d,q_d,r_d,"
    "tau_u,tau_p,tau_q,tau_r,tau_Eu,tau_Ev,tau_Ew,tau_Ep,tau_Eq,tau_Er".split(",")
)
FAKE_COLUMNS = COLUMNS + ("dist_path",)
SUMMARY_KEYS = {"mission", "controller", "status", "reason", "t_end", "steps", "wall_time_s", "integration", "steady",
                "converged", "converged_within_m", "max_abs_tau", "tau_u_peak", "peak_times_s", "switch_time_s",
                "feasibility", "guard", "effort"}  # fmt: skip
STEADY_KEYS = {"from_t", "d_e_max", "d_e_mean", "dist_path_max", "dist_path_mean", "gamma1_abs_max",
               "gamma2_abs_max", "phi_abs_max", "depth_error_abs_max", "depth_error_mean", "depth_error_rms",
               "heading_error_abs_max", "heading_error_mean", "heading_error_rms"}  # fmt: skip


def runner() -> CliRunner:
    """A CliRunner keeping stderr apart from stdout (click 8.1 needs mix_stderr=False)."""
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


NOTICE = (f"auvpf: compiling the simulation core, about {COLD_COMPILE_S} s, once (later runs load it "
          "from numba's cache)\n")  # fmt: skip


@pytest.fixture(autouse=True)
def _warm_core(monkeypatch):
    """The fake core compiles nothing: the compile notice is left out here (its own
    tests, in test_notice_*, switch it back on)."""
    monkeypatch.setattr(simulate_mod, "compiled", lambda method: True)


# --------------------------------------------------------------------------- a fake core
ESTIMATE_NAMES = ("theta1_a", "theta1_b", "theta2_c", "theta3_d", "theta4_e", "theta4_zero")


def fake_result(mission: Mission, t_stop: float | None = None) -> SimResult:
    """A helix-like run with known signals, sampled at the mission's output step up to
    its duration (or ``t_stop``): d_e = 60 e^(-t/20) + 0.2 + 0.01 sin t, m;
    tau_u = 50 - 300 e^(-t) N (peak -250 N at t = 0); gamma1 = 0.3 e^(-t/10) cos t rad;
    dist_path = 0.02 + 30 e^(-t/20) + 0.001 cos t, m."""
    sim = mission.simulation
    t_last = sim.duration if t_stop is None else t_stop
    n = int(round(t_last / sim.output_step)) + 1
    t = np.linspace(0.0, t_last, n)
    col = {c: i for i, c in enumerate(FAKE_COLUMNS)}
    tr = np.zeros((n, len(FAKE_COLUMNS)))
    s = 5.0 * t / 90.0
    tr[:, col["t"]] = t
    tr[:, col["s"]] = s
    tr[:, col["x_d"]], tr[:, col["y_d"]], tr[:, col["z_d"]] = -90 * np.cos(s), 90 * np.sin(s), 3 * s
    d_e = 60.0 * np.exp(-t / 20.0) + 0.2 + 0.01 * np.sin(t)
    tr[:, col["d_e"]] = d_e
    tr[:, col["dist_path"]] = 0.02 + 30.0 * np.exp(-t / 20.0) + 0.001 * np.cos(t)
    tr[:, col["x"]] = tr[:, col["x_d"]] - d_e
    tr[:, col["y"]], tr[:, col["z"]] = tr[:, col["y_d"]], tr[:, col["z_d"]]
    tr[:, col["gamma1"]] = 0.3 * np.exp(-t / 10.0) * np.cos(t)
    tr[:, col["gamma2"]] = -0.2 * np.exp(-t / 10.0)
    tr[:, col["phi"]] = 0.01 * np.sin(0.5 * t)
    tr[:, col["u"]], tr[:, col["u_d"]] = 5.0 - np.exp(-t), 5.0
    tr[:, col["tau_u"]] = 50.0 - 300.0 * np.exp(-t)
    tr[:, col["tau_p"]], tr[:, col["tau_q"]], tr[:, col["tau_r"]] = 1.5, -2.5, 3.5 * np.sin(t)
    nominal = np.array([215.0, 1.0, 47.3, 0.5, 8.8, 0.0])
    est = np.column_stack([t] + [v * (1 - 0.3 * np.exp(-t / 50.0)) for v in nominal])
    steps = fake_steps(sim, t[-1])
    step = getattr(sim, "step", None)  # rk4: the step; adaptive: none given
    integration = {"method": sim.method, "steps": steps, "rejected_steps": 0, "step_min_s": step, "step_max_s": step}
    return SimResult(mission, FAKE_COLUMNS, tr, ESTIMATE_NAMES, nominal, est, status="ok", reason="",
                              t_end=float(t[-1]), steps=steps, wall_time_s=0.5, integration=integration,
                              peaks=sample_peaks(tr, sim.duration), estimate_bound=1.3 * np.abs(nominal))  # fmt: skip


def sample_peaks(tr: np.ndarray, duration: float) -> dict:
    """The running extremes the compiled loop keeps (peak_figures), taken here from
    the fake's samples (its "steps"): maxima by argmax, d_e_mean as the samples' mean (they
    are equally spaced: the trapezoidal average up to the end points)."""
    col = {c: i for i, c in enumerate(COLUMNS)}
    t = tr[:, 0]
    from_t = (1.0 - STEADY_FRACTION) * duration
    win = t >= from_t - 1e-9 * max(1.0, from_t)

    def peak(values, window=None):
        v = values if window is None else values[window]
        tt = t if window is None else t[window]
        if not v.size:
            return None, None
        k = int(np.argmax(v))
        return float(v[k]), float(tt[k])

    taus = {n: peak(np.abs(tr[:, col[n]])) for n in ("tau_u", "tau_p", "tau_q", "tau_r")}
    steady = {n: peak(np.abs(tr[:, col[n]]), win) for n in ("d_e", "gamma1", "gamma2", "phi")}
    k = int(np.argmax(np.abs(tr[:, col["tau_u"]]))) if len(t) else None
    return {
        "max_abs_tau": {n: v for n, (v, _) in taus.items()},
        "tau_u_peak": {"value": None if k is None else float(tr[k, col["tau_u"]]), "t": taus["tau_u"][1]},
        "steady": {
            "from_t": from_t,
            "d_e_max": steady["d_e"][0],
            "d_e_mean": float(np.mean(tr[win, col["d_e"]])) if win.any() else None,
            "gamma1_abs_max": steady["gamma1"][0],
            "gamma2_abs_max": steady["gamma2"][0],
            "phi_abs_max": steady["phi"][0],
        },  # fmt: skip
        "peak_times_s": {**{n: v for n, (_, v) in taus.items()}, **{n: v for n, (_, v) in steady.items()}},
        "waypoints": [],
    }


def fake_steps(sim, t_end: float) -> int:
    """Steps the fake core reports: t_end/step for rk4, 3 per output interval for adaptive steps."""
    if sim.method == "rk4":
        return int(round(t_end / sim.step))
    return 3 * int(round(t_end / sim.output_step))


@pytest.fixture
def short_mission(tmp_path) -> Path:
    """missions/helix.yaml, 5 s long, saved every 0.1 s, with absolute config paths."""
    return write_mission(tmp_path, helix_text(duration=5.0), "short.yaml")


@pytest.fixture
def fake_core(monkeypatch):
    """Replace auvpf.run.simulate.run by the fake; ``calls`` records each (mission, progress)."""
    calls = []

    def run(mission, progress=None):
        calls.append((mission, progress))
        return fake_result(mission)

    monkeypatch.setattr(simulate_mod, "run", run)
    return calls


def header(path: Path) -> list[str]:
    with open(path, encoding="utf-8") as fh:
        return fh.readline().rstrip("\n").split(",")


# --------------------------------------------------------------------------- report.py
def test_csv_files_have_the_exact_header_and_ten_digit_values(tmp_path, short_mission):
    result = fake_result(load_mission(short_mission))
    write_outputs(result, tmp_path / "out", plots=False)
    assert header(tmp_path / "out" / "trajectory.csv") == list(FAKE_COLUMNS)
    assert header(tmp_path / "out" / "estimates.csv") == ["t", *ESTIMATE_NAMES]
    traj = np.loadtxt(tmp_path / "out" / "trajectory.csv", delimiter=",", skiprows=1)
    est = np.loadtxt(tmp_path / "out" / "estimates.csv", delimiter=",", skiprows=1)
    # %.10g keeps 10 significant digits: relative error <= 5e-10
    np.testing.assert_allclose(traj, result.trajectory, rtol=1e-9, atol=1e-300,
                               err_msg="trajectory.csv values")  # fmt: skip
    np.testing.assert_allclose(est, result.estimates, rtol=1e-9, atol=1e-300, err_msg="estimates.csv values")


def test_summary_metrics_on_known_signals(tmp_path):
    mission = load_mission(HELIX)  # 400 s: the steady window is t >= 240 s
    result = fake_result(mission)
    summary = write_outputs(result, tmp_path, plots=False)
    assert json.loads((tmp_path / "summary.json").read_text()) == summary
    assert set(summary) == SUMMARY_KEYS and set(summary["steady"]) == STEADY_KEYS
    assert summary["mission"] == "helix" and summary["status"] == "ok" and summary["reason"] == ""
    assert summary["t_end"] == 400.0 and summary["wall_time_s"] == 0.5
    assert summary["steps"] == fake_steps(mission.simulation, 400.0)
    t = result.trajectory[:, 0]
    window = t >= 240.0
    assert window.sum() == 1601, "samples 240.0, 240.1, ..., 400.0"
    c = {name: result.trajectory[window, i] for i, name in enumerate(FAKE_COLUMNS)}
    st = summary["steady"]
    assert st["from_t"] == 240.0
    assert st["d_e_max"] == np.max(c["d_e"]) and st["d_e_mean"] == pytest.approx(np.mean(c["d_e"]), rel=1e-15)
    assert 0.2 < st["d_e_mean"] < st["d_e_max"] <= 0.2 + 0.01 + 60 * np.exp(-12)
    assert st["gamma1_abs_max"] == np.max(np.abs(c["gamma1"]))
    assert st["gamma2_abs_max"] == pytest.approx(0.2 * np.exp(-24.0), rel=1e-12)
    assert st["phi_abs_max"] == np.max(np.abs(c["phi"]))
    assert st["dist_path_max"] == np.max(c["dist_path"]) and st["dist_path_mean"] == pytest.approx(
        np.mean(c["dist_path"]), rel=1e-15
    )
    assert 0.019 < st["dist_path_mean"] < st["dist_path_max"] < 0.022
    # both within delta_e + 0.3 m = 0.5 m over the window: converged
    assert summary["converged"] is True and summary["converged_within_m"] == pytest.approx(0.5)
    tau_r = result.trajectory[:, COLUMNS.index("tau_r")]
    assert summary["max_abs_tau"] == {"tau_u": 250.0, "tau_p": 1.5, "tau_q": 2.5, "tau_r": np.max(np.abs(tau_r))}
    assert summary["tau_u_peak"] == {"value": -250.0, "t": 0.0}, "signed value at max |tau_u|"


def test_steady_window_includes_the_state_at_from_t_despite_round_off():
    """The compiled extremes count a state at t0 + n dt = from_t - 1e-12 (round-off) in the
    steady window, and not one a microsecond earlier."""
    mission = load_mission(HELIX)  # 400 s: from_t = 240 s
    prob = build_problem(mission)
    _, out, _ = _buffers(prob, 1, 4)
    pk, wpk = out.pk, out.wpk
    aux, x = np.zeros(NAUX), prob.x0.copy()
    for t, d_e in ((240.0 - 1e-6, 9.0), (240.0 - 1e-12, 7.0), (240.1, 5.0)):
        aux[ADE] = d_e
        _peaks(t, x, aux, np.zeros(NACT), False, pk, wpk)
    assert pk[P_STEADY] == 7.0 and pk[P_STEADY_T] == 240.0 - 1e-12
    assert pk[P_DE_INT] == pytest.approx(0.5 * (7.0 + 5.0) * (0.1 + 1e-12), rel=1e-12)


def test_run_that_stops_before_the_steady_window_gives_null_metrics(tmp_path):
    result = replace(fake_result(load_mission(HELIX), t_stop=10.0), status="failed",
                     reason="d_e fell below d_e* = 0.01 m (13.40) at t = 10 s")  # fmt: skip
    summary = write_outputs(result, tmp_path, plots=True)
    assert summary["status"] == "failed" and summary["reason"].startswith("d_e fell below")
    assert summary["steady"] == {"from_t": 240.0, "d_e_max": None, "d_e_mean": None, "dist_path_max": None,
                                 "dist_path_mean": None, "gamma1_abs_max": None, "gamma2_abs_max": None,
                                 "phi_abs_max": None, "depth_error_abs_max": None, "depth_error_mean": None,
                                 "depth_error_rms": None, "heading_error_abs_max": None,
                                 "heading_error_mean": None, "heading_error_rms": None}  # fmt: skip
    assert summary["converged"] is False
    assert summary["max_abs_tau"]["tau_u"] == 250.0
    assert json.loads((tmp_path / "summary.json").read_text())["steady"]["d_e_max"] is None


def test_plots_are_png_and_no_plots_removes_old_ones(tmp_path, short_mission):
    result = fake_result(load_mission(short_mission))
    out = tmp_path / "out"
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. a division by the zero nominal value
        write_outputs(result, out, plots=True)
    for name in PLOT_FILES:
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    write_outputs(result, out, plots=False)
    assert sorted(p.name for p in out.iterdir()) == sorted(DATA_FILES)


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, short_mission, monkeypatch):
    result = fake_result(load_mission(short_mission))
    out = tmp_path / "out"
    write_outputs(result, out, plots=False)
    before = (out / "trajectory.csv").read_bytes()

    def broken_savetxt(fh, *args, **kwargs):
        fh.write(b"t,x\n1,")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savetxt", broken_savetxt)
    with pytest.raises(OSError):
        write_outputs(replace(result, trajectory=result.trajectory * 2), out, plots=False)
    assert (out / "trajectory.csv").read_bytes() == before
    assert sorted(p.name for p in out.iterdir()) == sorted(DATA_FILES)


def test_resolved_yaml_reloads_to_the_same_mission(tmp_path, short_mission):
    mission = load_mission(short_mission)
    write_outputs(fake_result(mission), tmp_path, plots=False)
    again = load_mission(tmp_path / "resolved.yaml")
    assert resolved_mission_dict(again) == resolved_mission_dict(mission)
    text = (tmp_path / "resolved.yaml").read_text()
    assert "../" not in text and "preset: null" in text, "files inlined, preset expanded"


# --------------------------------------------------------------------------- common.py
def test_run_writes_every_file_and_prints_one_summary_line(tmp_path, short_mission, fake_core):
    out = tmp_path / "out"
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == sorted(DATA_FILES + PLOT_FILES)
    assert res.stdout.count("\n") == 1
    assert res.stdout.startswith("helix: ok, t_end 5 s,") and res.stdout.rstrip().endswith(f"-> {out}")
    assert res.stderr == ""
    ((mission, progress),) = fake_core
    assert progress is None, "no progress bar when stderr is not a terminal"


def test_progress_bar_follows_the_core_callbacks_on_a_terminal(tmp_path, short_mission, monkeypatch):

    seen = []

    def run(mission, progress=None):
        n = mission.simulation.progress_total
        seen.append(progress)
        for done in (n // 2, n):  # as the core calls it between chunks
            if progress is not None:
                progress(done, n)
        return fake_result(mission)

    monkeypatch.setattr(simulate_mod, "run", run)
    monkeypatch.setattr(cli_common, "_interactive", lambda: True)
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(tmp_path / "out"), "--no-plots"])
    assert res.exit_code == 0, res.output
    assert callable(seen[0]) and "simulating" in res.stderr
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(tmp_path / "out"), "--no-plots", "-q",
                                 "--force"])  # fmt: skip
    assert res.exit_code == 0 and res.stderr == "" and res.stdout == ""
    assert seen[1] is None, "--quiet: no progress bar"


def test_notice_on_a_cold_cache_comes_first_on_stderr_without_a_terminal(tmp_path, short_mission, fake_core,
                                                                         monkeypatch):  # fmt: skip
    """CliRunner's stderr is not a terminal: the notice is printed all the same, before
    the core runs; --quiet leaves it out."""
    asked = []
    monkeypatch.setattr(simulate_mod, "compiled", lambda method: asked.append(method) or False)
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(tmp_path / "out"), "--no-plots"])
    assert res.exit_code == 0, res.output
    assert res.stderr == NOTICE and asked == ["bs3"] and len(fake_core) == 1
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(tmp_path / "out"), "--no-plots", "-q", "--force"])
    assert (res.exit_code, res.stderr) == (0, "")
    monkeypatch.setattr(simulate_mod, "compiled", lambda method: method is None)  # check needs no integrator
    res = runner().invoke(main, ["check", str(short_mission)])
    assert (res.exit_code, res.stderr) == (0, "")


def test_compiled_reads_the_numba_cache_of_the_core(tmp_path):
    """On an empty NUMBA_CACHE_DIR nothing is compiled; after auvpf check there, what check
    calls is, and the integrators are still not (the notice of a run is still due)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    code = "from auvpf.run import simulate as S; print(S.compiled(None), S.compiled('rk4'), S.compiled('bs3'))"
    ask = [sys.executable, "-c", code]
    assert subprocess.run(ask, env=env, cwd=tmp_path, capture_output=True, text=True).stdout == "False False False\n"
    res = subprocess.run([sys.executable, "-m", "auvpf", "check", str(HELIX)], env=env, cwd=tmp_path,
                         capture_output=True, text=True)  # fmt: skip
    assert res.returncode == 0 and res.stderr == NOTICE, res.stderr
    assert subprocess.run(ask, env=env, cwd=tmp_path, capture_output=True, text=True).stdout == "True False False\n"


def test_run_defaults_to_runs_name_under_the_current_directory(tmp_path, short_mission, fake_core, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = runner().invoke(main, ["run", str(short_mission), "--no-plots", "--quiet"])
    assert res.exit_code == 0, res.output
    assert res.stdout == "" and res.stderr == ""
    assert sorted(p.name for p in (tmp_path / "runs" / "helix").iterdir()) == sorted(DATA_FILES)


def test_failed_run_exits_1_and_still_writes_outputs(tmp_path, short_mission, monkeypatch):
    reason = "|gamma2| came within 0.01 rad of pi/2 (13.40) at t = 2 s"
    monkeypatch.setattr(simulate_mod, "run", lambda mission, progress=None: replace(
        fake_result(mission, t_stop=2.0), status="failed", reason=reason))  # fmt: skip
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(tmp_path), "--no-plots"])
    assert res.exit_code == 1
    assert res.stderr == f"auvpf: helix: run failed: {reason}\n"
    assert res.stdout.startswith("helix: failed, t_end 2 s,")
    assert json.loads((tmp_path / "summary.json").read_text())["status"] == "failed"


def test_bad_mission_exits_2_with_one_line_per_problem(tmp_path, fake_core):
    text = helix_text().replace("radius: 90.0", "radius: 0").replace("duration: 400.0", "duration: -1")
    path = write_mission(tmp_path, text)
    res = runner().invoke(main, ["run", str(path)])
    assert res.exit_code == 2
    assert res.stderr.splitlines() == [
        f"{path}: path.radius: must be > 0 (got 0) (R > 0 keeps the helix regular, Assumption 13.1, 13.14) "
        f"(line {line_of(text, 'radius:')})",
        f"{path}: simulation.duration: must be > 0 (got -1) (line {line_of(text, 'duration:')})",
    ]
    assert res.stdout == "" and "Traceback" not in res.output and fake_core == []


def test_missing_mission_file_exits_2(tmp_path):
    res = runner().invoke(main, ["run", str(tmp_path / "nope.yaml")])
    assert res.exit_code == 2
    assert res.stderr == f"{tmp_path / 'nope.yaml'}: file not found (expected an existing mission file)\n"


def test_config_error_raised_by_the_core_exits_2(short_mission, monkeypatch):
    def refuse(mission, progress=None):
        raise ConfigError([f"{short_mission}: initial: d_e(t0) is below d_e* (expected a feasible start)"])

    monkeypatch.setattr(simulate_mod, "run", refuse)
    res = runner().invoke(main, ["run", str(short_mission)])
    assert res.exit_code == 2 and res.stderr.startswith(f"{short_mission}: initial: ")
    assert "Traceback" not in res.output


def test_validate_reports_ok_and_every_error(tmp_path, short_mission):
    bad = write_mission(tmp_path, helix_text().replace("  radius: 90.0", "  radius: 90.0\n  colour: red"), "bad.yaml")
    res = runner().invoke(main, ["validate", str(short_mission)])
    assert (res.exit_code, res.stdout, res.stderr) == (0, f"{short_mission}: OK (mission)\n", "")
    res = runner().invoke(main, ["validate", str(short_mission), str(bad)])
    assert res.exit_code == 2
    assert res.stdout == f"{short_mission}: OK (mission)\n"
    n = line_of(bad.read_text(), "colour")
    assert res.stderr == f"{bad}: path.colour: unknown key (not part of the schema) (line {n})\n"


def test_validate_takes_vehicle_gains_and_suite_files_and_says_which_kind():
    """In the files that auvpf init writes into the (empty) current folder."""
    assert runner().invoke(main, ["init", "."]).exit_code == 0
    files = ["missions/helix.yaml", "configs/vehicles/stand-in.yaml", "configs/gains/section-13.7.yaml",
             "suites/ci.yaml"]  # fmt: skip
    res = runner().invoke(main, ["validate", *files])
    assert (res.exit_code, res.stderr) == (0, "")
    assert res.stdout.splitlines() == [
        "missions/helix.yaml: OK (mission)",
        "configs/vehicles/stand-in.yaml: OK (vehicle)",
        "configs/gains/section-13.7.yaml: OK (gains)",
        "suites/ci.yaml: OK (suite)",
    ]


def test_validate_reports_the_problems_of_a_suite(tmp_path):
    suite = tmp_path / "s.yaml"
    suite.write_text(f"scenarios:\n  - name: a\n    mision: {HELIX}\n")
    res = runner().invoke(main, ["validate", str(suite)])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr.splitlines() == [
        f"{suite}: scenarios.0.mission: missing required field (line 2)",
        f"{suite}: scenarios.0.mision: unknown key (did you mean 'mission'?) (line 3)",
    ]


def test_validate_prints_every_problem_of_every_file(tmp_path):
    vehicle = tmp_path / "v.yaml"
    vehicle.write_text(VEHICLE.read_text().replace("m11: 215.0", "m11: 0"))
    gains = tmp_path / "g.yaml"
    gains.write_text("k1: -1\n")
    other = tmp_path / "o.yaml"
    other.write_text("")
    res = runner().invoke(main, ["validate", str(vehicle), str(gains), str(other)])
    assert res.exit_code == 2 and res.stdout == ""
    errs = res.stderr.splitlines()
    n = line_of(vehicle.read_text(), "m11:")
    assert errs[0] == f"{vehicle}: m11: must be > 0 (got 0) (masses and inertias are positive, 13.3) (line {n})"
    assert errs[1] == f"{gains}: k1: must be > 0 (got -1) (line 1)"
    assert errs[2] == f"{gains}: delta_e: missing required field"
    assert errs[-1] == f"{other}: (top level): empty file (expected a mapping of keys)"
    assert "Traceback" not in res.output and "NoneType" not in res.output


def test_output_folder_holding_a_run_is_refused_before_simulating(tmp_path, short_mission, fake_core):
    out = tmp_path / "out"
    assert runner().invoke(main, ["run", str(short_mission), "-o", str(out), "--no-plots"]).exit_code == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out)])
    assert res.exit_code == 2
    assert res.stderr == f"auvpf: output folder {out} already holds a run (use --force to replace it, or -o DIR)\n"
    assert len(fake_core) == 1, "refused before simulating"
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_force_replaces_the_run_in_the_folder(tmp_path, short_mission, fake_core):
    out = tmp_path / "out"
    assert runner().invoke(main, ["run", str(short_mission), "-o", str(out)]).exit_code == 0
    (out / "notes.txt").write_text("mine")
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out), "--no-plots", "--force"])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == sorted((*DATA_FILES, "notes.txt"))


@pytest.mark.parametrize("ours", ["summary.json", "errors.png", "resolved.yaml"])
def test_any_one_of_our_files_counts_as_a_run(tmp_path, short_mission, fake_core, ours):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("not ours")
    assert runner().invoke(main, ["run", str(short_mission), "-o", str(out), "-q"]).exit_code == 0
    out2 = tmp_path / "out2"
    out2.mkdir()
    (out2 / ours).write_text("x")
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out2), "-q"])
    assert res.exit_code == 2 and "already holds a run" in res.stderr


def test_output_path_that_is_a_file_is_refused(tmp_path, short_mission, fake_core):
    target = tmp_path / "runs"
    target.mkdir()
    (target / "helix").write_text("a file")
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(target / "helix")])
    assert res.exit_code == 2 and fake_core == []
    assert "is not a folder" in res.stderr or "is a file" in res.stderr


def test_interrupted_run_writes_what_was_computed_and_exits_130(tmp_path, short_mission, monkeypatch):
    reason = "interrupted by the user at t = 2 s"
    monkeypatch.setattr(simulate_mod, "run", lambda mission, progress=None: replace(
        fake_result(mission, t_stop=2.0), status="interrupted", reason=reason))  # fmt: skip
    out = tmp_path / "out"
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out), "--no-plots"])
    assert res.exit_code == 130
    assert res.stderr == f"auvpf: helix: {reason}; the outputs so far are in {out}\n"
    assert res.stdout.startswith("helix: interrupted, t_end 2 s,")
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["status"], summary["reason"], summary["t_end"]) == ("interrupted", reason, 2.0)
    assert np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1).shape[0] == 21


def test_interrupt_before_a_result_exits_130_and_writes_nothing(tmp_path, short_mission, monkeypatch):
    def stop(mission, progress=None):
        raise KeyboardInterrupt

    monkeypatch.setattr(simulate_mod, "run", stop)
    out = tmp_path / "out"
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out)])
    assert res.exit_code == 130
    assert res.stderr == "auvpf: helix: interrupted before the simulation had a result: nothing written\n"
    assert not out.exists()


def test_interrupt_while_writing_leaves_the_old_run_whole(tmp_path, short_mission, fake_core, monkeypatch):
    out = tmp_path / "out"
    assert runner().invoke(main, ["run", str(short_mission), "-o", str(out), "--no-plots"]).exit_code == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    real_savetxt = np.savetxt

    def interrupted_savetxt(fh, *args, **kwargs):
        real_savetxt(fh, *args, **kwargs)
        if kwargs.get("header", "").startswith("t,theta"):  # estimates.csv, after trajectory.csv
            raise KeyboardInterrupt

    monkeypatch.setattr(np, "savetxt", interrupted_savetxt)
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(out), "--force"])
    assert res.exit_code == 130
    assert res.stderr == f"auvpf: helix: interrupted while writing the outputs: no file in {out} is half-written\n"
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before, "old run intact, no temporary file"


def test_an_interrupt_during_the_renames_waits_until_the_run_is_whole(tmp_path, short_mission, monkeypatch):
    import os
    import signal

    result = fake_result(load_mission(short_mission))
    real_replace, sent = os.replace, []

    def replace_and_interrupt(src, dst):
        if not sent:
            sent.append(dst)
            os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C between two renames
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace_and_interrupt)
    with pytest.raises(KeyboardInterrupt):
        write_outputs(result, tmp_path / "out", plots=False)
    assert sent, "the renames ran"
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted(DATA_FILES)
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["status"] == "ok"


def test_sigterm_raises_keyboardinterrupt_during_the_run_only(tmp_path, short_mission, monkeypatch):
    import signal

    from auvpf.cli import common

    seen = []

    def run(mission, progress=None):
        seen.append(signal.getsignal(signal.SIGTERM))
        return fake_result(mission)

    monkeypatch.setattr(simulate_mod, "run", run)
    before = signal.getsignal(signal.SIGTERM)
    res = runner().invoke(main, ["run", str(short_mission), "-o", str(tmp_path / "out"), "--no-plots"])
    assert res.exit_code == 0, res.output
    assert seen == [common._raise_interrupt]
    assert signal.getsignal(signal.SIGTERM) == before


def with_phase(result: SimResult, switch: float = 1.0) -> SimResult:
    """The fake result with the phase (0 turn, 1 follow) and segment columns at the end."""
    t = result.trajectory[:, 0]
    phase = (t >= switch).astype(float)
    segment = np.where(t >= 3.0, 2.0, 0.0)
    return replace(result, columns=(*result.columns, "phase", "segment"),
                   trajectory=np.column_stack([result.trajectory, phase, segment]))  # fmt: skip


def test_phase_is_written_as_text_and_segment_as_an_integer(tmp_path, short_mission):
    result = with_phase(fake_result(load_mission(short_mission)))
    write_outputs(result, tmp_path, plots=False)
    lines = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert lines[0].split(",")[-2:] == ["phase", "segment"]
    rows = [line.split(",") for line in lines[1:]]
    assert [r[-2:] for r in rows[:1]] == [["turn", "0"]]
    assert rows[10][-2:] == ["follow", "0"] and rows[-1][-2:] == ["follow", "2"]
    values = np.array([[float(v) for v in r[:-2]] for r in rows])
    np.testing.assert_allclose(values, result.trajectory[:, :-2], rtol=1e-9, atol=1e-300,
                               err_msg="the numeric columns as before")  # fmt: skip


def test_summary_has_feasibility_switch_time_and_guard(tmp_path, short_mission):
    mission = load_mission(short_mission)
    conditions = [{"name": "d_e >= d_e*", "equation": "13.40", "value": np.float64(60.2), "limit": 1e-3,
                   "margin": np.float64(60.199), "holds": np.bool_(True)}]  # fmt: skip
    result = with_phase(fake_result(mission))
    result.switch_time = 1.25
    result.feasibility = conditions
    ok = summarise(result)
    assert ok["switch_time_s"] == 1.25 and ok["guard"] is None
    assert ok["feasibility"] == [{"name": "d_e >= d_e*", "equation": "13.40", "value": 60.2, "limit": 1e-3,
                                  "margin": 60.199, "holds": True}]  # fmt: skip
    failed = replace(result, status="failed", reason="x")
    failed.guard = {"code": 2, "d_e": np.float64(9e-4), "t": float("nan")}
    assert summarise(failed)["guard"] == {"code": 2, "d_e": 9e-4, "t": None}
    json.dumps(summarise(failed), allow_nan=False)
    bare = summarise(fake_result(mission))  # a result without the new attributes
    assert (bare["switch_time_s"], bare["feasibility"], bare["guard"]) == (None, [], None)


def test_estimate_panels_draw_the_projection_bounds(short_mission, monkeypatch):
    figures = {}
    monkeypatch.setattr(draw, "_save", lambda fig, opener, name: figures.setdefault(name, fig))
    mission = load_mission(short_mission)  # bound_spread 0.15, mu 0.05
    _draw_plots(fake_result(mission), opener=None)
    result = fake_result(mission)  # omega_M = 1.3 |nominal| (the theta4_zero estimate: 0)
    estimate_panels = [ax for ax in figures["errors.png"].axes if "estimates" in ax.get_title()]
    panel = estimate_panels[0]
    flat = sorted({round(float(line.get_ydata()[0]), 6) for line in panel.lines if len(line.get_ydata()) == 2})
    assert flat == [-1.05, -1.0, 0.0, 1.0, 1.05], "omega_M and omega_M + mu_i, mu = 0.05, for every estimate"
    (legend,) = figures["errors.png"].legends  # one legend for the four estimate panels, below them
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == ["0", r"$\pm\omega_M$, the bound (13.52)",
                      r"$\pm(\omega_M + \mu_i) = \pm$1.05 $\omega_M$: projection limit",
                      "at the right: estimates that end beyond their bound"]  # fmt: skip
    # each curve is the estimate divided by its own bound; the zero bound by the final value
    (theta1,) = panel.collections
    est, bound = result.estimates, result.estimate_bound
    for c, seg in enumerate(theta1.get_segments()):
        np.testing.assert_allclose(seg[:, 1], np.interp(seg[:, 0], est[:, 0], est[:, 1 + c]) / bound[c], rtol=1e-9)
    (theta4,) = estimate_panels[3].collections
    assert bound[-1] == 0.0 and est[-1, -1] == 0.0  # no bound, final value 0: divided by 1
    np.testing.assert_array_equal(theta4.get_segments()[1][:, 1], 0.0)


def test_schema_mission_is_json_with_the_mission_sections():
    res = runner().invoke(main, ["schema", "mission"])
    assert res.exit_code == 0
    schema = json.loads(res.stdout)
    assert set(schema["properties"]) == {
        "name",
        "kind",
        "controller",
        "vehicle",
        "nominal_vehicle",
        "gains",
        "gains_for",
        "path",
        "parking",
        "waypoints",
        "initial",
        "speed",
        "disturbance",
        "current",
        "actuators",
        "sensing",
        "simulation",
    }
    assert "Surge mass" in schema["$defs"]["Vehicle"]["properties"]["m11"]["description"]


def test_schema_vehicle_and_gains_give_each_key_its_unit():
    res = runner().invoke(main, ["schema", "vehicle"])
    assert res.exit_code == 0
    vehicle = json.loads(res.stdout)
    assert vehicle["properties"]["m11"]["unit"] == "kg" and vehicle["properties"]["m11"]["exclusiveMinimum"] == 0
    assert vehicle["required"][:1] == ["m11"]
    res = runner().invoke(main, ["schema", "gains"])
    assert res.exit_code == 0
    gains = json.loads(res.stdout)
    assert gains["oneOf"] == [{"$ref": "#/$defs/Gains"}, {"$ref": "#/$defs/AlosPidGains"}]
    assert gains["$defs"]["Gains"]["properties"]["k1"]["unit"] == "1/s"
    assert gains["$defs"]["AlosPidGains"]["properties"]["delta_h"] == {
        "default": 20.0, "description": "Horizontal look-ahead distance Delta_h (MSS: 20).", "exclusiveMinimum": 0,
        "title": "Delta H", "type": "number", "unit": "m",
    }  # fmt: skip
    res = runner().invoke(main, ["schema", "plant"])
    assert res.exit_code == 2
    assert "Invalid value for 'KIND': 'plant' is not one of 'mission', 'vehicle', 'gains', 'suite'." in res.output


def test_version_and_python_m():
    from importlib.metadata import version

    res = runner().invoke(main, ["--version"])
    assert (res.exit_code, res.stdout) == (0, f"auvpf, version {version('auvpf')}\n")
    proc = subprocess.run([sys.executable, "-m", "auvpf", "--version"], capture_output=True, text=True)
    assert (proc.returncode, proc.stdout) == (0, f"auvpf, version {version('auvpf')}\n")


# --------------------------------------------------------------------------- with the real core
@pytest.fixture(scope="module")
def real_runs(tmp_path_factory):
    """The 5 s helix run, its rerun from resolved.yaml, and a --no-plots run."""
    tmp = tmp_path_factory.mktemp("real")
    mission = tmp / "short.yaml"
    mission.write_text(helix_text(duration=5.0))
    out = {}
    for key, source, extra in (
        ("first", mission, []),
        ("rerun", tmp / "first" / "resolved.yaml", []),
        ("no_plots", mission, ["--no-plots"]),
    ):
        res = runner().invoke(main, ["run", str(source), "-o", str(tmp / key), *extra])
        out[key] = (res, tmp / key)
    return out


def test_real_run_exits_0_and_writes_the_documented_files(real_runs):
    res, out = real_runs["first"]
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == sorted(DATA_FILES + PLOT_FILES)
    assert TRAJECTORY_COLUMNS[: len(COLUMNS)] == COLUMNS, "documented columns first"
    assert header(out / "trajectory.csv") == list(TRAJECTORY_COLUMNS)
    assert header(out / "estimates.csv") == ["t", *THETA_NAMES]
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == SUMMARY_KEYS and set(summary["steady"]) == STEADY_KEYS
    assert summary["status"] == "ok"
    integ = summary["integration"]
    assert load_mission(out / "resolved.yaml").simulation.method == integ["method"] == "bs3"
    assert summary["steps"] == integ["steps"] > 0 and integ["rejected_steps"] >= 0
    assert 0.0 < integ["step_min_s"] <= integ["step_max_s"] <= 0.1 + 1e-12, "steps land on the 0.1 s samples"
    assert summary["t_end"] == pytest.approx(5.0, abs=1e-9) and summary["steady"]["from_t"] == 3.0
    numeric = [i for i, name in enumerate(header(out / "trajectory.csv")) if name != "phase"]  # phase is text
    rows = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1, usecols=numeric)
    assert rows.shape[0] == 51 and np.all(np.isfinite(rows)), "samples t = 0, 0.1, ..., 5 s"


def test_rerun_of_resolved_yaml_is_bit_for_bit_identical(real_runs):
    (first, a), (rerun, b) = real_runs["first"], real_runs["rerun"]
    assert first.exit_code == 0 and rerun.exit_code == 0, rerun.output
    for name in ("trajectory.csv", "estimates.csv", "resolved.yaml"):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_rerun_of_resolved_mission_gives_identical_arrays(tmp_path):
    """Stronger than the 10-digit CSV: the float64 arrays themselves."""
    path = tmp_path / "short.yaml"
    path.write_text(helix_text(duration=2.0))
    first = simulate_mod.run(load_mission(path))
    resolved = tmp_path / "resolved.yaml"
    resolved.write_text(yaml.safe_dump(resolved_mission_dict(first.mission), sort_keys=False))
    second = simulate_mod.run(load_mission(resolved))
    assert np.array_equal(first.trajectory, second.trajectory)
    assert np.array_equal(first.estimates, second.estimates)


def test_real_run_with_no_plots_writes_no_png(real_runs):
    res, out = real_runs["no_plots"]
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == sorted(DATA_FILES)


# --------------------------------------------------------------------------- check, park, waypoints
def test_check_prints_every_condition_and_the_turn(tmp_path):
    res = runner().invoke(main, ["check", str(ROOT / "missions" / "helix-turn-first.yaml")])
    assert res.exit_code == 0, res.output
    lines = res.stdout.splitlines()
    assert lines[0].split() == ["equation", "condition", "value", "limit", "unit", "margin", "holds", "role"]
    assert any(ln.startswith("13.45") and ln.split()[-2:] == ["no", "start"] for ln in lines)
    assert any(ln.startswith("13.77") for ln in lines) and any(ln.startswith("13.95") for ln in lines)
    assert lines[-2].startswith("s(t0) = ") and lines[-2].endswith(
        "first phase: turn (section 13.5: turn first, surge off)"
    )
    assert lines[-1].startswith("verdict: the run can start, turning first (section 13.5; start rule, not met: ")


def test_check_rows_have_a_unit_a_role_and_no_verdict_without_a_limit():
    from auvpf.run.feasibility import ROLES

    res = runner().invoke(main, ["check", str(ROOT / "missions" / "helix-turn-first.yaml")])
    lines = res.stdout.splitlines()
    rows = [ln.split() for ln in lines[1:] if ln[:2] in ("13", "se")]
    assert len(rows) >= 12
    for r in rows:
        limit, unit, margin, holds, role = r[-5:]
        assert role in ROLES and unit in ("m", "rad", "1/s", "1"), r
        closed = next((op for op in r if op in ("<", ">", "<=", ">=")), "<") in ("<=", ">=")  # holds at its limit
        met = limit != "-" and (float(margin) >= 0 if closed else float(margin) > 0)
        assert holds == ("-" if limit == "-" else ("yes" if met else "no")), r
    assert any(r[-5] == "-" for r in rows), "the case has a row that cannot be evaluated"
    assert [ln.split(":")[0] for ln in lines if ln.split(":")[0] in ROLES] == list(ROLES)


def test_check_of_a_feasible_start_follows_at_once():
    res = runner().invoke(main, ["check", str(ROOT / "missions" / "helix.yaml")])
    assert res.exit_code == 0
    assert res.stdout.splitlines()[-2] == "s(t0) = 0 (given); first phase: follow (path following from t0)"
    assert res.stdout.splitlines()[-1].startswith("verdict: the run can start, following the path from t0; proof: ")


def test_park_from_options_saves_a_mission_that_reruns(tmp_path):
    save = tmp_path / "p.yaml"
    args = [
        "park",
        "--start",
        "-40",
        "-8",
        "5",
        "--attitude",
        "0",
        "0",
        "0.2",
        "--target",
        "0",
        "0",
        "10",
        "--heading",
        "0",
        "--save-mission",
        str(save),
        "-o",
        str(tmp_path / "a"),
        "--no-plots",
        "--quiet",
    ]
    res = runner().invoke(main, args)
    assert res.exit_code == 0, res.output
    summary = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert summary["parking"]["final_position_error"] <= 0.7
    res = runner().invoke(main, ["run", str(save), "-o", str(tmp_path / "b"), "--no-plots", "--quiet"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "a" / "trajectory.csv").read_bytes() == (tmp_path / "b" / "trajectory.csv").read_bytes()


def test_park_needs_target_or_a_file(tmp_path):
    res = runner().invoke(main, ["park", "--heading", "0"])
    assert res.exit_code == 2
    assert "without a MISSION file, --target is required" in res.stderr
    res = runner().invoke(main, ["park", str(ROOT / "missions" / "parking.yaml"), "--heading", "0"])
    assert res.exit_code == 2
    assert "give a parking MISSION file or the options that build one, not both (--heading)" in res.stderr
    res = runner().invoke(main, ["park", str(ROOT / "missions" / "helix.yaml")])
    assert res.exit_code == 2
    assert res.stderr == (f"{ROOT / 'missions' / 'helix.yaml'}: kind: is 'path_following' "
                          "(expected 'parking' for auvpf park)\n")  # fmt: skip


def test_park_refuses_a_parking_roll_and_vertical_pitch(tmp_path):
    res = runner().invoke(main, ["park", "--target", "0", "0", "10", "--heading", "0", "--pitch", "1.6"])
    assert res.exit_code == 2
    assert res.stderr == ("--pitch: parking pitch |theta_p| must be < pi/2 - 0.05 (got 1.6): a vertical approach "
                          "line breaks Assumption 13.1\n")  # fmt: skip


def test_waypoints_from_csv(tmp_path):
    pts = tmp_path / "pts.csv"
    pts.write_text("x,y,z\n0,0,0\n40,0,5\n40,40,10\n")
    res = runner().invoke(main, ["waypoints", "--points", str(pts), "-o", str(tmp_path / "w"), "--no-plots",
                                 "--quiet"])  # the start defaults to the first point  # fmt: skip
    assert res.exit_code == 0, res.output
    summary = json.loads((tmp_path / "w" / "summary.json").read_text())
    assert summary["waypoints"]["in_order"]
    assert all(w["closest_approach"] < 0.5 for w in summary["waypoints"]["waypoints"])  # delta_e + 0.3 m
    header = (tmp_path / "w" / "trajectory.csv").read_text().splitlines()[0].split(",")
    i = header.index("phase")
    assert header[i : i + 6] == ["phase", "segment", "dist_path", "current_x", "current_y", "current_z"]


@pytest.mark.parametrize(
    "text,message",
    [
        (
            "x,y\n0,0\n",
            "line 1: not a points file: expected the CSV header 'x,y,z' or a YAML list of [x, y, z] (got 'x,y')",
        ),
        ("x,y,z\n0,0,0\n1,a,2\n", "line 3: expected three finite numbers x,y,z (got '1,a,2')"),
        ("x,y,z\n0,0,0\n0,0,40\n", "line 2: the leg from waypoint 0 to waypoint 1 is vertical"),
    ],
)
def test_waypoints_bad_points_exit_2(tmp_path, text, message):
    pts = tmp_path / "pts.csv"
    pts.write_text(text)
    res = runner().invoke(main, ["waypoints", "--points", str(pts), "-o", str(tmp_path / "w")])
    assert res.exit_code == 2, res.output
    assert res.stderr.startswith(f"{pts}: {message}") and res.stderr.count("\n") == 1
    assert not (tmp_path / "w").exists()


def test_forced_guard_trip_exits_1_with_a_complete_partial_trajectory(tmp_path):
    """An absurd sway disturbance (1e6 N) throws the vehicle out of the feasible region:
    exit 1, status failed with the guard's values, and every row written is complete and
    finite (issue 3, run-time guards). Fixed-step RK4, which this disturbance makes
    diverge within the first seconds."""
    text = helix_text(20.0, step=0.0005).replace(
        "  preset: chapter       # tau_E,i = 0.2 m_ii (1 + 0.1 sin(0.2 t)) on every axis",
        "  axes: {v: {bias: 1.0e6}}",
    )
    assert "axes: {v: {bias: 1.0e6}}" in text
    path = write_mission(tmp_path, text)
    res = CliRunner().invoke(main, ["run", str(path), "-o", str(tmp_path / "out"), "--no-plots", "--quiet"])
    assert res.exit_code == 1, res.output
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"] == "failed"
    assert " at t = " in summary["reason"] or " after t = " in summary["reason"]
    assert summary["guard"]["t"] == summary["t_end"] and summary["t_end"] < 20.0
    lines = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()
    width = len(lines[0].split(","))
    rows = [ln.split(",") for ln in lines[1:]]
    assert len(rows) >= 2 and all(len(r) == width for r in rows)
    head = lines[0].split(",")
    text_cols = {head.index("phase"), head.index("segment")}
    numbers = np.array([[float(v) for i, v in enumerate(r) if i not in text_cols] for r in rows])  # all but those
    assert np.all(np.isfinite(numbers))
    assert float(rows[-1][0]) == pytest.approx(summary["t_end"])
    est = np.loadtxt(tmp_path / "out" / "estimates.csv", delimiter=",", skiprows=1)
    assert est.shape[0] == len(rows) and np.all(np.isfinite(est))


def test_summary_line_of_a_path_following_run_is_exact():
    summary = summarise(fake_result(load_mission(HELIX)))
    assert summary_line(summary, Path("OUT")) == (
        "helix: ok, t_end 400 s, 12000 steps in 0.5 s; converged (distance to the path and d_e within 0.5 m); "
        "steady (t >= 240 s): distance to the path max 0.02114 m, mean 0.02001 m; d_e max 0.2104 m, "
        "mean 0.2001 m; |gamma1| max 9.410e-12 rad, |gamma2| max 7.550e-12 rad; max |tau_u| 250 N -> OUT"
    )


def _summary(**extra) -> dict:
    steady = {"from_t": 180.0, "d_e_max": 0.2000021, "d_e_mean": 0.2, "dist_path_max": 3.3e-5,
              "dist_path_mean": 2.5e-5, "gamma1_abs_max": 1e-8, "gamma2_abs_max": 2e-9, "phi_abs_max": 0.0}  # fmt: skip
    return {"mission": "m", "status": "ok", "t_end": 300.0, "steps": 10, "wall_time_s": 1.0, "converged": True,
            "converged_within_m": 0.5, "steady": steady, "max_abs_tau": {"tau_u": 2292.4}, **extra}  # fmt: skip


def test_summary_line_fits_the_mission_kind_and_tells_close_numbers_apart():
    parking = _summary(parking={"final_position_error": 0.2, "final_heading_error": -1.163e-4})
    assert summary_line(parking, Path("OUT")) == (
        "m: ok, t_end 300 s, 10 steps in 1 s; converged (distance to the path and d_e within 0.5 m); "
        "steady (t >= 180 s): distance to the path max 3.300e-05 m, mean 2.500e-05 m; "
        "d_e max 0.200002 m, mean 0.200000 m; |gamma1| max 1.000e-08 rad, |gamma2| max 2.000e-09 rad; "
        "final position error 0.2000 m, heading error -0.0001163 rad; max |tau_u| 2292 N -> OUT"
    )
    wps = [{"index": 0, "closest_approach": 0.49, "t": 5.8}, {"index": 1, "closest_approach": 0.07, "t": 90.0},
           {"index": 2, "closest_approach": None, "t": None}]  # fmt: skip
    wps.append({"index": 3, "closest_approach": 18.23, "t": 60.0})
    waypoints = _summary(waypoints={"waypoints": wps, "in_order": False, "final_distance_to_last": 18.23,
                                    "reached_within_m": [0.5, 0.5, 0.5, 0.5], "not_reached": [2, 3]},
                         converged=False)  # fmt: skip
    line = summary_line(waypoints, Path("OUT"))
    assert "; NOT converged (distance to the path and d_e within 0.5 m); " in line
    assert line.endswith("; waypoints NOT in order, worst closest approach 18.23 m (waypoint 3); not reached: "
                         "waypoints 2 (never near), 3 (18.23 m > 0.5 m); max |tau_u| 2292 N -> OUT")  # fmt: skip
