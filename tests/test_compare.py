"""``auvpf compare`` (issue 14, item 3): the rows are the runs' own summaries, the Monte
Carlo runs are the batch's draws, bad input is one line and exit code 2, a failed run is
a row and exit code 1, the table says which controller is better."""

from __future__ import annotations

import csv
import inspect
import json
import re

import pytest
from click.testing import CliRunner

from auvpf.batch import Dispersion, draw_mission
from auvpf.batch.suite import _at
from auvpf.cli.app import main
from auvpf.compare import comparison
from auvpf.config import load_mission
from auvpf.report import summary as report
from auvpf.run import simulate
from helpers import ROOT

CONFIGS = ROOT / "configs"
DISPERSION_KEYS = ", ".join(Dispersion.model_fields)
FIRST = comparison.controller_names()[0]


def _runner() -> CliRunner:
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


def _parking(tmp_path, duration=12.0, extra="", gains_for=True):
    text = (ROOT / "missions" / "parking.yaml").read_text(encoding="utf-8").replace("../configs/", f"{CONFIGS}/")
    if not gains_for:  # without the mission's alos_pid gains: the shipped ones, and a note
        text = re.sub(r"(?m)^gains_for:.*\n  alos_pid:.*\n", "", text)
    text = re.sub(r"(?m)^(\s+duration:\s*)[^\s#]+", rf"\g<1>{duration!r}", text) + extra
    path = tmp_path / "p.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _rows(folder):
    with open(folder / comparison.CSV_FILE, encoding="utf-8", newline="") as fh:
        return list(csv.DictReader(fh))


def test_compare_nominal_rows_are_the_runs_summaries(tmp_path):
    """One controller, no --runs: one row, whose metrics are those of summary.json of the
    same mission run by auvpf run (the same run, bit for bit: repr of the floats); the
    files and the figures are there; the table has a line per metric."""
    path = _parking(tmp_path)
    res = _runner().invoke(main, ["compare", str(path), "-o", str(tmp_path / "c"), "--workers", "1",
                                  "--controllers", FIRST])  # fmt: skip
    assert res.exit_code == 0, res.output + res.stderr
    out = tmp_path / "c"
    assert sorted(p.name for p in out.iterdir()) == sorted(["comparison.csv", "comparison.json", "trajectories.png",
                                                             "errors.png", "inputs.png"])  # fmt: skip
    rows = _rows(out)
    assert len(rows) == 1 and rows[0]["controller"] == FIRST and rows[0]["run"] == "nominal"
    summary = comparison._derived(report.summarise(simulate.run(load_mission(path))))
    for m in comparison.METRICS:
        if m.applies(load_mission(path)):
            assert rows[0][m.key] == repr(_at(summary, m.key)), m.key
    doc = json.loads((out / comparison.JSON_FILE).read_text())
    assert doc["controllers"] == [FIRST] and doc["runs"] == 0 and len(doc["rows"]) == 1 and doc["dispersion"] is None
    lines = res.output.splitlines()
    assert lines[0] == f"parking: {FIRST}, nominal run"
    assert re.match(r"^runs ok\s+1/1$", lines[2])
    labels = [m.label for m in comparison.METRICS if m.applies(load_mission(path))]
    assert [ln[: len(lab)] for ln, lab in zip(lines[3 : 3 + len(labels)], labels, strict=True)] == labels
    energy = next(ln for ln in lines if ln.startswith("energy, int |tau_u u| dt"))
    assert energy.split()[-2] == f"{summary['effort']['energy_J']:.4g}" and energy.split()[-1] == "-"
    assert lines[-1].startswith("parking: 1 run(s) in ") and lines[-1].endswith(f"-> {out}")
    # a second time into the same folder: refused, nothing changed
    before = (out / comparison.CSV_FILE).read_bytes()
    res = _runner().invoke(main, ["compare", str(path), "-o", str(out)])
    assert res.exit_code == 2
    assert (
        res.stderr == f"auvpf: output folder {out} already holds a comparison (use --force to replace it, or -o DIR)\n"
    )
    assert (out / comparison.CSV_FILE).read_bytes() == before


def test_compare_monte_carlo_uses_the_batch_draws(tmp_path):
    """--runs 2 --seed 5: rows nominal, 0, 1; run i is the mission drawn as auvpf batch
    draws run i of a scenario with seed 5 and the default dispersion; the table gives
    median / p95 over the two runs; distributions.png is drawn."""
    path = _parking(tmp_path, 8.0)
    out = tmp_path / "mc"
    res = _runner().invoke(main, ["compare", str(path), "-o", str(out), "--runs", "2", "--seed", "5", "--workers", "2",
                                  "--controllers", FIRST])  # fmt: skip
    assert res.exit_code == 0, res.output + res.stderr
    rows = _rows(out)
    assert [r["run"] for r in rows] == ["nominal", "0", "1"] and {r["seed"] for r in rows} == {"5"}
    m = load_mission(path)
    energies = []
    for i in (0, 1):
        s = report.summarise(simulate.run(draw_mission(m, Dispersion(), 5, i)))
        assert rows[1 + i]["effort.energy_J"] == repr(s["effort"]["energy_J"])
        assert rows[1 + i]["steady.dist_path_max"] == repr(s["steady"]["dist_path_max"])
        energies.append(s["effort"]["energy_J"])
    assert (out / "distributions.png").stat().st_size > 0
    assert json.loads((out / comparison.JSON_FILE).read_text())["dispersion"] == Dispersion().model_dump()
    line = next(ln for ln in res.output.splitlines() if ln.startswith("energy, int |tau_u u| dt"))
    median, p95 = sum(energies) / 2, energies[0] + 0.95 * (energies[1] - energies[0])
    assert line.split()[-4:-1] == [f"{median:.4g}", "/", f"{p95:.4g}"]
    assert (
        res.output.splitlines()[0]
        == f"parking: {FIRST}, median / p95 over the 2 of 2 runs (seed 5) that ended ok for it"
    )


def test_compare_runs_with_the_dispersion_given(tmp_path):
    """--dispersion KEY=VALUE (repeated): run i is drawn as a batch scenario with that
    dispersion draws it (the keys not given at their defaults); comparison.json echoes
    every key; the first line names the keys that differ from their defaults."""
    path = _parking(tmp_path, 8.0)
    out = tmp_path / "mc"
    res = _runner().invoke(
        main,
        [
            "compare",
            str(path),
            "-o",
            str(out),
            "--runs",
            "2",
            "--seed",
            "5",
            "--workers",
            "2",
            "--controllers",
            FIRST,
            "--no-plots",
            "--dispersion",
            "parameter_spread=0.05",
            "--dispersion",
            " position_sigma = 0.5",
            "--dispersion",
            "disturbance_phase=true",
        ],
    )
    assert res.exit_code == 0, res.output + res.stderr
    dispersion = Dispersion(parameter_spread=0.05, position_sigma=0.5, disturbance_phase=True)
    m = load_mission(path)
    rows = _rows(out)
    for i in (0, 1):
        s = report.summarise(simulate.run(draw_mission(m, dispersion, 5, i)))
        assert rows[1 + i]["effort.energy_J"] == repr(s["effort"]["energy_J"]), i
    default = report.summarise(simulate.run(draw_mission(m, Dispersion(), 5, 0)))
    assert rows[1]["effort.energy_J"] != repr(default["effort"]["energy_J"]), "the dispersion given is used"
    doc = json.loads((out / comparison.JSON_FILE).read_text())
    assert doc["dispersion"] == {**Dispersion().model_dump(), "parameter_spread": 0.05, "position_sigma": 0.5,
                                 "disturbance_phase": True}  # fmt: skip
    assert res.output.splitlines()[0] == (f"parking: {FIRST}, median / p95 over the 2 of 2 runs (seed 5; dispersion "
                                          "parameter_spread=0.05 disturbance_phase=true position_sigma=0.5) that "
                                          "ended ok for it")  # fmt: skip


def test_compare_a_failed_run_is_a_row_and_exit_code_1(tmp_path):
    """The helix on fixed-step RK4 at 0.01 s diverges (README): the run is a row with status
    failed and its reason, the table says failed, the line names it, exit code 1."""
    from mission_files import helix_text

    path = tmp_path / "h.yaml"
    path.write_text(helix_text(duration=30.0, step=0.01), encoding="utf-8")
    out = tmp_path / "f"
    res = _runner().invoke(main, ["compare", str(path), "-o", str(out), "--workers", "1", "--no-plots",
                                  "--controllers", FIRST])  # fmt: skip
    assert res.exit_code == 1, res.output + res.stderr
    rows = _rows(out)
    assert rows[0]["status"] == "failed" and "run failed" not in rows[0]["reason"] and rows[0]["reason"]
    lines = res.output.splitlines()
    assert re.match(r"^runs ok\s+0/1$", lines[2])
    assert next(ln for ln in lines if ln.startswith("energy")).split()[-2:] == ["failed", "-"]
    assert f"helix: {FIRST}: nominal run failed: {rows[0]['reason']}" in lines
    assert not any(p.suffix == ".png" for p in out.iterdir())


@pytest.mark.parametrize(
    "args, message",
    [
        (
            ["--controllers", "pid"],
            f"--controllers: unknown controller 'pid' (expected one of: {', '.join(comparison.controller_names())})\n",
        ),
        (
            ["--controllers", f"{FIRST},{FIRST}"],
            f"--controllers: '{FIRST}' is given twice (expected each controller once)\n",
        ),
        (
            ["--controllers", f"{FIRST},"],
            f"--controllers: an empty name in '{FIRST},' (expected names separated by "
            f"commas, from: {', '.join(comparison.controller_names())})\n",
        ),
        (["--runs", "0"], None),
        (["--seed", "1"], None),
        (["--dispersion", "parameter_spread=0.1"], None),
        (["--runs", "2", "--dispersion", "parameter_spread=2"], "--dispersion parameter_spread: must be < 1 (got 2)\n"),
        (
            ["--runs", "2", "--dispersion", "position_sigma=west"],
            "--dispersion position_sigma: must be a plain number, in m (got 'west')\n",
        ),
        (
            ["--runs", "2", "--dispersion", "attitude_sigma="],
            "--dispersion attitude_sigma: must be a number (got nothing)\n",
        ),
        (
            ["--runs", "2", "--dispersion", "parameter_spred=0.1"],
            "--dispersion parameter_spred: unknown key (did you mean "
            f"'parameter_spread'? expected one of: {DISPERSION_KEYS})\n",
        ),
        (
            ["--runs", "2", "--dispersion", "colour=red"],
            f"--dispersion colour: unknown key (expected one of: {DISPERSION_KEYS})\n",
        ),
        (
            ["--runs", "2", "--dispersion", "parameter_spread"],
            "--dispersion 'parameter_spread': expected KEY=VALUE, for example parameter_spread=0.05\n",
        ),
        (
            ["--runs", "2", "--dispersion", "position_sigma=1", "--dispersion", "position_sigma=2"],
            "--dispersion position_sigma: given twice (expected each key once)\n",
        ),
        (
            ["--runs", "2", "--dispersion", "current_speed_spread=0.2"],
            "--dispersion current_speed_spread: the mission has "
            "no current to disperse (expected a mission with a 'current' key, or no current dispersion)\n",
        ),
        (
            ["--runs", "2", "--dispersion", "parameter_spread=-1", "--dispersion", "colour=red"],
            f"--dispersion colour: unknown key (expected one of: {DISPERSION_KEYS})\n",
        ),
        (
            ["--runs", "2", "--dispersion", "parameter_spread=-1", "--dispersion", "position_sigma=-2"],
            "--dispersion parameter_spread: must be >= 0 (got -1)\n"
            "--dispersion position_sigma: must be >= 0 (got -2)\n",
        ),
    ],
)
def test_compare_bad_input_exit_2_nothing_written(tmp_path, args, message):
    path = _parking(tmp_path)
    res = _runner().invoke(main, ["compare", str(path), "-o", str(tmp_path / "x"), *args])
    assert res.exit_code == 2
    if message is not None:
        assert res.stderr == message
    else:
        assert len([ln for ln in res.stderr.splitlines() if ln.startswith("Error:")]) == 1
    assert not (tmp_path / "x").exists()
    assert "Traceback" not in res.stderr


def test_a_controller_the_mission_cannot_take_is_one_line_under_its_field(tmp_path):
    """An alos_pid waypoints mission whose corners (radius 0.3 m) the chapter's controller
    cannot take (2.5 delta_e = 0.5 m): the message is worded and filed as a mission file's
    (under waypoints.radius, not '(top level)'), exit 2, nothing written."""
    text = (ROOT / "missions" / "waypoints.yaml").read_text(encoding="utf-8").replace("../configs/", f"{CONFIGS}/")
    text = text.replace(
        f"gains: {CONFIGS}/gains/stand-in.yaml", f"gains: {CONFIGS}/gains/alos_pid.yaml\ncontroller: alos_pid"
    )
    text = re.sub(r"(?m)^  radius: 4\.0", "  radius: 0.3", text)
    path = tmp_path / "wp.yaml"
    path.write_text(text, encoding="utf-8")
    assert _runner().invoke(main, ["validate", str(path)]).exit_code == 0, "the mission itself is valid"
    res = _runner().invoke(main, ["compare", str(path), "-o", str(tmp_path / "x"), "--controllers", "do_pan"])
    assert res.exit_code == 2
    assert res.stderr == ("waypoints: with controller do_pan: waypoints.radius: waypoint 1: a turn of 89.6 degrees "
                          "cannot be taken at radius 0.3 m (expected a radius >= 0.5 m = 2.5 delta_e, or turns of at "
                          "most 45 degrees; docs/controller.md section 6.3)\n")  # fmt: skip
    assert not (tmp_path / "x").exists()


def test_compare_a_bad_mission_is_its_own_messages(tmp_path):
    path = _parking(tmp_path, extra="bogus: 1\n")
    res = _runner().invoke(main, ["compare", str(path), "-o", str(tmp_path / "x")])
    assert res.exit_code == 2
    assert res.stderr.startswith(f"{path}: bogus: unknown key")
    assert len(res.stderr.splitlines()) == 1 and not (tmp_path / "x").exists()


def test_better_and_cells():
    """Lower is better: by the nominal value, or the median then the 95th percentile (over
    the draws that ended ok for every controller); no winner on a tie or when a
    controller has no value."""
    assert comparison._better({"a": {"value": 1.0}, "b": {"value": 2.0}}, False) == "a"
    assert comparison._better({"a": {"value": 1.0}, "b": {"value": 1.0}}, False) is None
    assert comparison._better({"a": None, "b": {"value": 1.0}}, False) is None
    assert comparison._better({"a": {"value": 1.0}}, False) is None
    assert comparison._better({"a": {"median": 1.0, "p95": 3.0}, "b": {"median": 1.0, "p95": 2.0}}, True) == "b"
    rows = [{"controller": c, "run": r, "status": st, "m": v}
            for c, r, st, v in (("a", 0, "ok", 1.0), ("a", 1, "ok", 3.0), ("b", 0, "ok", 2.0), ("b", 1, "failed", None),
                                ("a", "nominal", "ok", 9.0), ("b", "nominal", "ok", 0.0))]  # fmt: skip
    m = comparison.Metric("m", "m", "m")
    orig = comparison.METRICS
    try:
        comparison.METRICS = (m,)
        t = comparison._table(rows, ("a", "b"), 2, load_mission(ROOT / "missions" / "helix.yaml"))[0]
        # over the draws where both ended ok (run 0 only): a 1.0, b 2.0
        assert t["values"] == {"a": {"median": 1.0, "p95": 1.0, "n": 1}, "b": {"median": 2.0, "p95": 2.0, "n": 1}}
        assert t["better"] == "a"
        t = comparison._table(rows, ("a", "b"), 0, load_mission(ROOT / "missions" / "helix.yaml"))[0]
        assert t["values"] == {"a": {"value": 9.0}, "b": {"value": 0.0}} and t["better"] == "b"
    finally:
        comparison.METRICS = orig


def test_compare_with_actuators_has_saturation_and_commands(tmp_path):
    """A mission with actuator limits: the rows carry the commanded peaks and the time at
    a limit of summary.json; the figure's limits are the mission's (lo, hi, speed-scaled
    for the fins with scale_with_speed); a mission without the key has neither."""
    extra = "actuators:\n  tau_u: {max: 300.0}\n  tau_q: {max: 40.0, time_constant: 0.2}\n  scale_with_speed: 1.5\n"
    path = _parking(tmp_path, 8.0, extra=extra)
    out = tmp_path / "a"
    res = _runner().invoke(main, ["compare", str(path), "-o", str(out), "--workers", "1", "--controllers", FIRST])
    assert res.exit_code == 0, res.output + res.stderr
    row = _rows(out)[0]
    m = load_mission(path)
    summary = report.summarise(simulate.run(m))
    for n in ("tau_u", "tau_p", "tau_q", "tau_r"):
        assert row[f"saturation.{n}.fraction"] == repr(summary["saturation"][n]["fraction"])
        assert row[f"max_abs_tau_cmd.{n}"] == repr(summary["max_abs_tau_cmd"][n])
    assert float(row["saturation.tau_u.fraction"]) > 0.0 and float(row["max_abs_tau.tau_u"]) <= 300.0
    assert any(ln.startswith("time at a limit, tau_u") for ln in res.output.splitlines())
    from auvpf.compare.plots import input_limits

    limits, u_ref = input_limits(m)
    assert u_ref == 1.5 and limits["tau_u"] == (-300.0, 300.0, False) and limits["tau_q"] == (-40.0, 40.0, True)
    assert limits["tau_p"][:2] == (-float("inf"), float("inf"))
    plain = load_mission(_parking(tmp_path))
    assert not any(k.actuators and k.applies(plain) for k in comparison.METRICS)
    assert input_limits(plain) == (
        {n: (-float("inf"), float("inf"), False) for n in ("tau_u", "tau_p", "tau_q", "tau_r")},
        0.0,
    )


def test_compare_both_controllers_same_mission(tmp_path):
    """do_pan and alos_pid on the same parking mission: one row each, each the summary of
    the mission switched to that controller (alos_pid with the shipped alos_pid gains,
    which a note says); the table's better column names the lower value."""
    from auvpf.config import with_controller

    path = _parking(tmp_path, 8.0, gains_for=False)
    out = tmp_path / "both"
    res = _runner().invoke(main, ["compare", str(path), "-o", str(out), "--workers", "2", "--controllers",
                                  "do_pan,alos_pid"])  # fmt: skip
    assert res.exit_code == 0, res.output + res.stderr
    rows = _rows(out)
    assert [r["controller"] for r in rows] == ["do_pan", "alos_pid"]
    m = load_mission(path)
    switched, note = with_controller(m, "alos_pid")
    assert note and switched.controller == "alos_pid"
    lines = res.output.splitlines()
    assert lines[0] == "parking: do_pan vs alos_pid, nominal run" and lines[1] == f"parking: {note}"
    values = {}
    for r, mission in zip(rows, (m, switched), strict=True):
        s = comparison._derived(report.summarise(simulate.run(mission)))
        assert r["effort.energy_J"] == repr(s["effort"]["energy_J"])
        values[r["controller"]] = s["steady"]["dist_path_max"]
    line = next(ln for ln in lines if ln.startswith("steady distance to the path, max"))
    assert line.split()[-1] == min(values, key=values.get)
    assert json.loads((out / comparison.JSON_FILE).read_text())["notes"] == [note]


def test_compare_suite_pairs_the_controllers_on_the_same_draws():
    """suites/compare.yaml: every case runs with both controllers, on the same mission,
    overrides besides the controller's, runs, seed and dispersion, so that run i of each
    draws the same plant; the alos_pid scenarios run alos_pid, the do_pan ones do_pan."""
    from auvpf.batch import load_suite

    suite = load_suite(ROOT / "suites" / "compare.yaml")
    by = {sc.name: sc for sc in suite.scenarios}
    cases = {n.rpartition("-")[0] for n in by}
    assert cases == {"helix", "lauv-current", "survey", "off-nominal"}
    for case in cases:
        a, b = by[f"{case}-do_pan"], by[f"{case}-alos_pid"]
        assert a.mission.controller == "do_pan" and b.mission.controller == "alos_pid"
        assert (a.spec.mission, a.spec.runs, a.spec.seed, a.spec.dispersion) == (
            b.spec.mission,
            b.spec.runs,
            b.spec.seed,
            b.spec.dispersion,
        )
        assert a.spec.runs >= 10
        rest = {k: v for k, v in (b.spec.overrides or {}).items() if k not in ("controller", "gains")}
        assert rest == (a.spec.overrides or {})
        assert a.mission.vehicle == b.mission.vehicle
        d0 = draw_mission(a.mission, a.spec.dispersion, a.spec.seed, 3)
        d1 = draw_mission(b.mission, b.spec.dispersion, b.spec.seed, 3)
        assert d0.vehicle == d1.vehicle and d0.initial == d1.initial
