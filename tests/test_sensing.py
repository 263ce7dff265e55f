"""Sampled-data control on measured states (issue 22; docs/controller.md section 11): the
navigation outputs' noise, bias, update rates and dropouts against what they were given,
the counter-based noise repeating bit for bit, the zero-order hold and the delay of the
commands, the sampled loop against the continuous one, its convergence at a rate the
research notes measured, the presets, summary.json and trajectory.csv, and the messages
for bad input."""

from __future__ import annotations

import hashlib
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from numba import njit

from auvpf.config import ConfigError, Sensing, load_mission, with_controller
from auvpf.layout import MEASURED_COLUMNS, TRAJECTORY_COLUMNS
from auvpf.report.summary import summarise
from auvpf.run import simulate
from auvpf.sensing.measure import sense
from auvpf.sensing.model import G_LOST, G_UPDATES, new_sense_work, sensor_model
from auvpf.sensing.noise import gauss, uniform
from helpers import ROOT
from mission_files import write_mission

LAUV = ROOT / "missions" / "lauv-helix-current.yaml"
COLUMNS = TRAJECTORY_COLUMNS + MEASURED_COLUMNS
COL = {c: i for i, c in enumerate(COLUMNS)}
STATES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")


@njit(cache=False)
def _sense_many(n, x, sm, sw, meas, bias):
    """Ticks 0 .. n-1 of a constant true state x: the measurement and the biases at each."""
    for k in range(n):
        sense(k, x, sm, sw)
        for i in range(12):
            meas[k, i] = sw.meas[i]
            bias[k, i] = sw.bias[i]


def _ticks(sensing: Sensing, n: int, x=None):
    sm = sensor_model(sensing)
    sw = new_sense_work(sm, 12)
    x = np.zeros(12) if x is None else x
    meas, bias = np.zeros((n, 12)), np.zeros((n, 12))
    _sense_many(n, x, sm, sw, meas, bias)
    return sm, sw, meas, bias


def lauv(duration=60.0, sensing=None, **sim):
    """missions/lauv-helix-current.yaml (RK4, 2 ms) for ``duration`` s, with ``sensing``."""
    m = load_mission(LAUV)
    spec = m.simulation.model_copy(update={"duration": duration, **sim})
    return m.model_copy(update={"simulation": spec, "sensing": sensing})


# ------------------------------------------------------------------ the noise


def test_deviates_are_pure_functions_of_seed_stream_and_index():
    u = [uniform(7, 3, j) for j in range(2000)]
    assert u == [uniform(7, 3, j) for j in range(2000)]
    assert all(0.0 < v < 1.0 for v in u)
    assert u != [uniform(8, 3, j) for j in range(2000)] and u != [uniform(7, 4, j) for j in range(2000)]
    g = np.array([gauss(1, 5, j) for j in range(20000)])
    assert abs(g.mean()) < 4 / math.sqrt(g.size) and abs(g.std() - 1.0) < 0.02


def test_white_noise_rate_and_dropout_as_given():
    """Velocity at 5 Hz under a 20 Hz controller, per-axis sigma, 10 % of updates lost:
    the update count is exact, values are held between updates, the sample sigma is the
    given one within 2 % and the lost fraction within 3 binomial sigmas."""
    n = 400_000
    sig = [0.03, 0.01, 0.2]
    s = Sensing(control_rate=20, velocity={"sigma": sig, "rate": 5, "dropout": 0.1})
    sm, sw, meas, _ = _ticks(s, n)
    v = meas[:, 6:9]
    due = np.floor(np.arange(n) * 5 / 20 + 1e-9)
    new = np.r_[True, due[1:] > due[:-1]]  # ticks where an update is due
    updates = int(sw.grp[2, G_UPDATES] + sw.grp[2, G_LOST])
    assert updates == int(new.sum()) == math.floor((n - 1) * 5 / 20) + 1
    changed = np.r_[True, np.any(v[1:] != v[:-1], axis=1)]
    assert not np.any(changed & ~new)  # the value changes only at an update
    lost = int(sw.grp[2, G_LOST])
    p_hat, sd = lost / (updates - 1), math.sqrt(0.1 * 0.9 / (updates - 1))  # the first update is never lost
    assert abs(p_hat - 0.1) < 3 * sd
    assert int((changed & new).sum()) == updates - lost  # a lost update holds the last value
    fresh = v[changed]
    assert np.allclose(fresh.std(axis=0) / sig, 1.0, atol=0.02)
    assert np.all(np.abs(fresh.mean(axis=0)) < 4 * np.array(sig) / math.sqrt(len(fresh)))
    assert np.all(meas[:, 0:6] == 0.0) and np.all(meas[:, 9:] == 0.0)  # groups not given are exact


def test_gauss_markov_bias_variance_and_time_constant():
    """A Gauss-Markov bias of sigma 0.01 rad and tau 0.5 s, updated at 20 Hz: its variance
    within 5 % of sigma^2, its lag-1 autocorrelation within 0.01 of exp(-dt/tau) and its
    autocorrelation at lag tau within 0.03 of 1/e."""
    n = 300_000
    s = Sensing(control_rate=20, attitude={"bias": 0.01, "bias_tau": 0.5})
    _, _, meas, bias = _ticks(s, n)
    b = bias[:, 3]
    assert np.array_equal(meas[:, 3], b)  # no white noise: the measurement is the bias
    assert abs(b.var() / 0.01**2 - 1.0) < 0.05
    d = b - b.mean()

    def rho(lag):
        return float(np.dot(d[:-lag], d[lag:]) / np.dot(d, d))

    assert abs(rho(1) - math.exp(-0.05 / 0.5)) < 0.01
    assert abs(rho(10) - math.exp(-1.0)) < 0.03


def test_constant_bias_is_drawn_once_per_run_and_per_seed():
    s = Sensing(control_rate=10, seed=3, position={"bias": [1.0, 2.0, 0.0], "rate": 1})
    _, _, meas, bias = _ticks(s, 500)
    assert np.all(bias[:, 0] == bias[0, 0]) and np.all(bias[:, 1] == bias[0, 1]) and np.all(bias[:, 2] == 0.0)
    draws = np.array([_ticks(s.model_copy(update={"seed": k}), 1)[3][0, :2] for k in range(400)])
    assert np.allclose(draws.std(axis=0), [1.0, 2.0], rtol=0.12)  # N(0, bias^2) over seeds


def test_a_seed_repeats_the_measurements_bit_for_bit():
    s = Sensing(preset="low_cost", control_rate=20, seed=11)
    x = np.linspace(-1.0, 1.0, 12)
    a = _ticks(s, 3000, x)[2]
    assert np.array_equal(a, _ticks(s, 3000, x)[2])
    assert not np.array_equal(a, _ticks(s.model_copy(update={"seed": 12}), 3000, x)[2])


# ------------------------------------------------------------------ the loop


def _sha(result) -> str:
    return hashlib.sha256(np.ascontiguousarray(result.trajectory).tobytes()).hexdigest()


def test_inputs_change_only_at_ticks_plus_the_delay():
    """10 Hz, delay 0.6 periods, samples every quarter period: the commands the actuators
    receive (tau_*_cmd) are constant over [t_k + delay, t_k+1 + delay) and change at
    those times; with delay 0 over [t_k, t_k+1)."""
    for delay in (0.0, 0.06):
        r = simulate.run(lauv(20.0, Sensing(control_rate=10, delay=delay), output_step=0.025))
        assert r.status == "ok" and r.columns == COLUMNS
        t = r.trajectory[:, COL["t"]]
        cmd = r.trajectory[:, [COL[f"tau_{a}_cmd"] for a in "upqr"]]
        interval = np.floor((t - delay) / 0.1 + 1e-6)
        same = interval[1:] == interval[:-1]
        equal = np.all(cmd[1:] == cmd[:-1], axis=1)
        assert np.all(equal[same])  # held within an interval
        assert np.mean(equal[~same]) < 0.05  # and new at its start (a few may repeat)


def test_the_measured_state_is_recorded_beside_the_true_one():
    """Without noise the measured state is the true one at the last tick: at 20 Hz with
    output every 0.1 s the samples fall on ticks, and the two are equal (but at t_end,
    which is no tick: there the measurement is that of t_end - 0.05 s); dist_path_m is the
    distance of the measured position to the path."""
    r = simulate.run(lauv(10.0, Sensing(control_rate=20)))
    tr = r.trajectory
    for a in STATES:
        assert np.array_equal(tr[:-1, COL[a]], tr[:-1, COL[f"{a}_m"]]), a
    assert np.array_equal(tr[:-1, COL["dist_path"]], tr[:-1, COL["dist_path_m"]])


def test_one_kilohertz_without_noise_is_the_continuous_run_within_a_centimetre():
    """LAUV, 60 s: 1 kHz sampled against continuous control (research notes: 1.1 mm)."""
    m = lauv(60.0)
    cont = simulate.run(m)
    samp = simulate.run(m.model_copy(update={"sensing": Sensing(control_rate=1000)}))
    assert cont.status == samp.status == "ok"
    pos = [COL[a] for a in "xyz"]
    diff = np.abs(cont.trajectory[:, pos] - samp.trajectory[:, pos]).max()
    assert 0.0 < diff < 0.01, diff


@pytest.mark.parametrize("controller, rate, within", [("do_pan", 10.0, 0.1), ("alos_pid", 2.0, 0.6)])
def test_sampled_loop_converges_at_the_lowest_rate_measured(controller, rate, within):
    """docs/controller.md 11.5 (no noise, delay 0, shipped gains): on the LAUV helix in a
    current do_pan converges at 10 Hz (steady distance 0.061 m; 5 Hz is marginal: it fails
    with the mission's 2 ms RK4 step and converges with 1, 2.5 and 5 ms) and alos_pid at
    2 Hz (0.462 m)."""
    m = lauv(200.0, Sensing(control_rate=rate))
    m = with_controller(m, controller)[0]
    r = simulate.run(m)
    s = summarise(r)
    assert r.status == "ok"
    assert s["steady"]["dist_path_max"] < within, s["steady"]["dist_path_max"]


def test_a_seed_repeats_the_run_and_both_controllers_see_the_same_noise():
    """survey_grade, 30 s: the same seed gives the same trajectory bit for bit, another
    seed another one; do_pan and alos_pid read the same position noise (x_m - x at the
    samples, where a position update falls: common random numbers)."""
    s = Sensing(preset="survey_grade", control_rate=20, delay=0.05, seed=4)
    m = lauv(30.0, s)
    a, b = simulate.run(m), simulate.run(m)
    assert _sha(a) == _sha(b)
    c = simulate.run(m.model_copy(update={"sensing": s.model_copy(update={"seed": 5})}))
    assert _sha(a) != _sha(c)
    alos = simulate.run(with_controller(m, "alos_pid")[0])
    pos = [COL[k] for k in "xyz"]
    mpos = [COL[f"{k}_m"] for k in "xyz"]
    noise_a = a.trajectory[:-1, mpos] - a.trajectory[:-1, pos]  # t_end is no tick
    noise_b = alos.trajectory[:-1, mpos] - alos.trajectory[:-1, pos]
    assert not np.allclose(a.trajectory[:, pos], alos.trajectory[:, pos], atol=0.1)  # different runs
    assert np.allclose(noise_a, noise_b, rtol=0, atol=1e-9)  # the same noise
    assert np.abs(noise_a).max() > 0.01


# ------------------------------------------------------------------ input and outputs


def test_presets_are_shipped_and_fields_beside_them_replace_theirs():
    from auvpf.config.sensing import preset_names, read_preset

    assert set(preset_names()) >= {"survey_grade", "low_cost"}
    s = Sensing(preset="survey_grade", control_rate=20, velocity={"sigma": 0.1})
    file = read_preset("survey_grade")
    assert s.velocity.sigma == 0.1 and s.velocity.rate == file["velocity"]["rate"]
    assert s.position.sigmas() == file["position"]["sigma"]
    low = Sensing(preset="low_cost", control_rate=2)
    assert low.velocity.rate == 2  # a preset's sensor is capped at the control rate


BAD = [
    ("{control_rate: 0}", "sensing.control_rate: must be > 0 (got 0)"),
    ("{delay: -0.1}", "sensing.delay: must be >= 0 (got -0.1)"),
    ("{control_rate: 20, delay: 0.8}",
     "sensing.delay: must be between 0 and 10 control periods (0.5 s at 20 Hz), got 0.8 s"),
    ("{velocity: {sigma: -0.1}}", "sensing.velocity.sigma: must be >= 0 (got -0.1)"),
    ("{attitude: {sigma: [0.1, -1, 0]}}", "sensing.attitude.sigma: must be >= 0 (got -1)"),
    ("{velocity: {dropout: 1}}", "sensing.velocity.dropout: must be < 1 (got 1)"),
    ("{velocity: {dropout: -0.5}}", "sensing.velocity.dropout: must be >= 0 (got -0.5)"),
    ("{control_rate: 20, position: {rate: 50}}",
     "sensing.position.rate: 50 Hz is above the control rate 20 Hz: the controller reads one update a tick "
     "(expected at most 20 Hz)"),
    ("{preset: fine}", "sensing.preset: unknown preset 'fine' (expected one of low_cost, survey_grade)"),
    ("{angular_rate: {bias: 0.1, bias_tau: 0}}", "sensing.angular_rate.bias_tau: must be > 0 (got 0)"),
    ("{velocity: {sigma: [1, 2]}}", "sensing.velocity.sigma: must have exactly 3 entries (got 2)"),
]  # fmt: skip


def _lauv_text(tmp_path, sensing: str) -> str:
    text = LAUV.read_text().replace("../configs/", f"{ROOT}/configs/")
    return text + f"sensing: {sensing}\n"


@pytest.mark.parametrize("body, message", BAD)
def test_bad_sensing_is_one_line_message(tmp_path, body, message):
    path = write_mission(tmp_path, _lauv_text(tmp_path, body))
    with pytest.raises(ConfigError) as exc:
        load_mission(path)
    assert len(exc.value.messages) == 1
    n = len(path.read_text().splitlines())
    assert exc.value.messages[0] == f"{path}: {message} (line {n})", exc.value.messages[0]


def test_cli_bad_sensing_exits_2_without_traceback(tmp_path):
    path = write_mission(tmp_path, _lauv_text(tmp_path, "{control_rate: -5}"))
    p = subprocess.run([sys.executable, "-m", "auvpf", "run", str(path), "-q"], cwd=tmp_path, capture_output=True,
                       text=True)  # fmt: skip
    n = len(path.read_text().splitlines())
    assert (p.returncode, p.stdout) == (2, "")
    assert p.stderr == f"{path}: sensing.control_rate: must be > 0 (got -5) (line {n})\n"


def test_cli_sampled_outputs(tmp_path):
    """trajectory.csv has the measured columns, summary.json the sensing figures and the
    believed steady distance; resolved.yaml the expanded preset."""
    text = _lauv_text(tmp_path, "{preset: survey_grade, control_rate: 20, delay: 0.05, seed: 2}")
    text = text.replace("duration: 200.0", "duration: 20.0")
    path = write_mission(tmp_path, text)
    p = subprocess.run([sys.executable, "-m", "auvpf", "run", str(path), "-o", "out", "--no-plots", "-q"],
                       cwd=tmp_path, capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 0, p.stderr
    out = tmp_path / "out"
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header == list(COLUMNS)
    summary = json.loads((out / "summary.json").read_text())
    sens = summary["sensing"]
    assert (sens["preset"], sens["control_rate"], sens["delay"], sens["seed"]) == ("survey_grade", 20.0, 0.05, 2)
    vel = sens["groups"]["velocity"]
    assert vel["rate"] == 5.0 and vel["updates"] + vel["lost"] == 5 * 20
    assert sens["groups"]["position"]["updates"] == 20 * 20 and sens["groups"]["position"]["lost"] == 0
    steady = summary["steady"]
    assert steady["dist_path_believed_max"] > 0 and steady["dist_path_believed_mean"] > 0
    assert "bias_tau" in (out / "resolved.yaml").read_text()


def test_validate_reads_the_shipped_presets_and_names_a_bad_field(tmp_path):
    """`auvpf init` writes configs/sensing/*.yaml; `auvpf validate` takes them (as .ci/run does)."""
    from click.testing import CliRunner

    from auvpf.cli import main

    presets = sorted((ROOT / "configs" / "sensing").glob("*.yaml"))
    assert [p.stem for p in presets] == ["low_cost", "survey_grade"]
    res = CliRunner().invoke(main, ["validate", *map(str, presets)])
    assert res.exit_code == 0, res.output
    assert res.output.splitlines() == [f"{p}: OK (sensing preset)" for p in presets]
    bad = tmp_path / "bad.yaml"
    bad.write_text("position: {sigma: -1}\n", encoding="utf-8")
    res = CliRunner().invoke(main, ["validate", str(bad)])
    assert res.exit_code == 2
    assert f"{bad}: position.sigma: must be >= 0 (got -1) (line 1)" in res.output
