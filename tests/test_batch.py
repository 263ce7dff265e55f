"""auvpf batch: suite validation, Monte Carlo draws, results.csv, JUnit XML, exit codes,
determinism across workers and Dask, faults and resume.

Every suite here runs the helix mission for 2 s (4000 RK4 steps of 0.0005 s), a few runs
each, so that a batch takes a few seconds, most of it starting the worker processes.
"""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from auvpf import batch as B
from auvpf.cli.app import main
from auvpf.config import AdaptiveSimulation, ConfigError, load_mission, resolved_mission_dict
from helpers import HELIX, ROOT
from mission_files import line_of

DISPERSION = (
    "{parameter_spread: 0.15, disturbance_amplitude_spread: 0.15, disturbance_phase: true, "
    "position_sigma: 1.0, attitude_sigma: 0.02}"
)


def write_suite(folder: Path, body: str, name: str = "suite.yaml") -> Path:
    """A suite file in ``folder``; MISSION in ``body`` is the shipped helix mission."""
    path = folder / name
    path.write_text(body.replace("MISSION", HELIX.as_posix()), encoding="utf-8")
    return path


def scenario(name: str, runs: int = 1, seed: int = 0, expectations: str = "[status == ok]",
             duration: float = 2.0, dispersion: str | None = DISPERSION) -> str:  # fmt: skip
    disp = f"\n    dispersion: {dispersion}" if dispersion else ""
    return (
        f"  - name: {name}\n    mission: MISSION\n    overrides: {{simulation: {{duration: {duration}}}}}\n"
        f"    runs: {runs}\n    seed: {seed}{disp}\n    expectations: {expectations}\n"
    )


SMALL = "scenarios:\n" + scenario("nominal", dispersion=None) + scenario("mc", runs=3, seed=11)
"""A nominal run and a 3-run Monte Carlo, every expectation holding."""


def results_text(outdir: Path) -> str:
    return (outdir / B.RESULTS_FILE).read_text(encoding="utf-8")


def rows(outdir: Path) -> list[dict[str, str]]:
    with open(outdir / B.RESULTS_FILE, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def small_reference(tmp_path_factory) -> tuple[Path, Path]:
    """SMALL run once with 2 workers: (suite file, output folder)."""
    folder = tmp_path_factory.mktemp("small")
    suite = write_suite(folder, SMALL)
    out = folder / "out2"
    outcome = B.run_suite(suite, out, workers=2)
    assert outcome.passed, outcome.lines()
    return suite, out


# --------------------------------------------------------------------------- expectations
GRAMMAR = ("expected 'METRIC OP VALUE', 'pQ(METRIC) OP VALUE' or 'fraction(METRIC OP VALUE) OP NUMBER', OP one "
           "of <=, <, >=, >, ==, for example 'steady.d_e_max <= 1.0', 'p95(steady.d_e_max) <= 0.5' or "
           "'fraction(status == ok) >= 0.9'")  # fmt: skip
NESTED = ("a fraction holds one 'METRIC OP VALUE', not a percentile or another fraction (expected for example "
          "'fraction(status == ok) >= 0.9')")  # fmt: skip


@pytest.mark.parametrize(
    "text, metric, op, value, quantile",
    [
        ("status == ok", "status", "==", "ok", None),
        ("steady.d_e_max <= 1.0", "steady.d_e_max", "<=", 1.0, None),
        ("max_abs_tau.tau_u<5e3", "max_abs_tau.tau_u", "<", 5000.0, None),
        ("p95(steady.d_e_max) >= -0.5", "steady.d_e_max", ">=", -0.5, 95.0),
        ("  p2.5( steady.d_e_mean ) > .25 ", "steady.d_e_mean", ">", 0.25, 2.5),
    ],
)
def test_expectations_parse(text, metric, op, value, quantile):
    e = B.parse_expectation(text)
    assert (e.metric, e.op, e.value, e.quantile, e.inner) == (metric, op, value, quantile, None), text


@pytest.mark.parametrize(
    "text, shown, op, value, inner",
    [
        ("fraction(status == ok) >= 0.85", "fraction(status == ok) >= 0.85", ">=", 0.85, ("status", "==", "ok")),
        (" fraction ( steady.dist_path_max<=0.1 )>1e-1 ", "fraction(steady.dist_path_max <= 0.1) > 1e-1", ">", 0.1,
         ("steady.dist_path_max", "<=", 0.1)),
        ("fraction(waypoints.in_order == true) == 1", "fraction(waypoints.in_order == true) == 1", "==", 1.0,
         ("waypoints.in_order", "==", "true")),
    ],
)  # fmt: skip
def test_fraction_expectations_parse(text, shown, op, value, inner):
    e = B.parse_expectation(text)
    assert (e.text, e.op, e.value, e.quantile) == (shown, op, value, None), text
    assert (e.inner.metric, e.inner.op, e.inner.value, e.inner.quantile, e.inner.inner) == (*inner, None, None)
    assert e.metric == e.inner.metric, "a fraction names its inner metric (so that status is named)"


@pytest.mark.parametrize(
    "text, message",
    [
        ("status <= ok", "the word 'ok' can only be compared with =="),
        ("p101(steady.d_e_max) < 1", "the percentile p101 is out of range (expected 0 <= Q <= 100)"),
        ("p50(status) == ok", "a percentile is a number; compare it with a number"),
        ("steady.d_e_max != 1", GRAMMAR),
        ("steady.d_e_max <= 1,0", "the value '1,0' must be a number or a word"),
        ("fraction(status == ok) >= 1.5", "the fraction 1.5 is out of range (expected 0 <= NUMBER <= 1)"),
        ("fraction(status == ok) > -0.1", "the fraction -0.1 is out of range (expected 0 <= NUMBER <= 1)"),
        ("fraction(status == ok) >= ok", "a fraction is a number from 0 to 1; compare it with a number (got 'ok')"),
        ("fraction(status <= ok) >= 0.9", "inside fraction( ): the word 'ok' can only be compared with =="),
        ("fraction(status) >= 0.9", "the expectation 'status' inside fraction( ) is not 'METRIC OP VALUE' (OP one "
         "of <=, <, >=, >, ==; for example 'fraction(status == ok) >= 0.9')"),
        ("fraction(p95(steady.d_e_max) <= 1) >= 0.5", NESTED),
        ("fraction(fraction(status == ok) >= 0.5) >= 0.9", NESTED),
        ("fraction(status == ok)", GRAMMAR),
    ],
)  # fmt: skip
def test_expectations_refused(text, message):
    with pytest.raises(ValueError) as exc:
        B.parse_expectation(text)
    assert str(exc.value) == message


# --------------------------------------------------------------------------- validation
def problems(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as exc:
        B.load_suite(path)
    return exc.value.messages


def test_suite_unknown_key_and_bad_expectation_reported_with_lines(tmp_path):
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("a", expectations="[status == ok, 'd_e <= x y']")
                        + "    colour: red\n")  # fmt: skip
    text = suite.read_text()
    msgs = problems(suite)
    assert msgs == [
        f"{suite}: scenarios.0.expectations.1: {GRAMMAR} (got 'd_e <= x y') (line {line_of(text, 'x y')})",
        f"{suite}: scenarios.0.colour: unknown key (not part of the schema) (line {line_of(text, 'colour')})",
    ], msgs


def test_unknown_metric_and_duplicate_name_are_errors(tmp_path):
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("a", expectations="[steady.d_e_maxx <= 1]")
                        + scenario("a", expectations="['status == failed', 'steady.d_e_max == ok']"))  # fmt: skip
    text = suite.read_text()
    second = line_of(text, "status == failed")
    msgs = problems(suite)
    assert len(msgs) == 3, msgs
    assert msgs[0].startswith(
        f"{suite}: scenarios.0.expectations.0: unknown metric 'steady.d_e_maxx' "
        "(expected one of: mission, controller, status, reason, t_end, steps, integration.method, "
        "integration.steps, integration.rejected_steps, integration.step_min_s, "
        "integration.step_max_s, steady.from_t, steady.d_e_max, "
    ), msgs[0]
    assert msgs[0].endswith(f" (line {line_of(text, 'maxx')})") and "wall_time_s" not in msgs[0], msgs[0]
    assert msgs[1] == (
        f"{suite}: scenarios.1.name: duplicate scenario name 'a' (expected a name unused by "
        f"scenario 0) (line {[i for i, x in enumerate(text.splitlines(), 1) if x == '  - name: a'][1]})"
    )
    assert msgs[2] == (f"{suite}: scenarios.1.expectations.1: steady.d_e_max is a number; compare it with a "
                       f"number (got 'steady.d_e_max == ok') (line {second})")  # fmt: skip


def test_bad_fractions_are_reported_by_validate(tmp_path):
    exps = ("['fraction(status == ok) >= 1.5', 'fraction(steady.nope <= 1) >= 0.5', "
            "'fraction(status == 1) >= 0.5', 'fraction(fraction(status == ok) > 0) > 0']")  # fmt: skip
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("a", expectations=exps))
    line = line_of(suite.read_text(), "fraction(")
    res = CliRunner().invoke(main, ["validate", str(suite)])
    assert res.exit_code == 2, res.output
    got = res.output.splitlines()
    assert got[0] == (f"{suite}: scenarios.0.expectations.0: the fraction 1.5 is out of range (expected 0 <= "
                      f"NUMBER <= 1) (got 'fraction(status == ok) >= 1.5') (line {line})")  # fmt: skip
    assert got[1] == (f"{suite}: scenarios.0.expectations.3: {NESTED} "
                      f"(got 'fraction(fraction(status == ok) > 0) > 0') (line {line})")  # fmt: skip
    # the metrics are checked once the grammar holds everywhere
    fixed = write_suite(tmp_path, "scenarios:\n" + scenario("a", expectations=exps.replace(">= 1.5", ">= 1")
                        .replace("'fraction(fraction(status == ok) > 0) > 0'", "'fraction(t_end > 1) >= 0.5'")),
                        "fixed.yaml")  # fmt: skip
    res = CliRunner().invoke(main, ["validate", str(fixed)])
    assert res.exit_code == 2, res.output
    got = res.output.splitlines()
    assert len(got) == 2, got
    assert got[0].startswith(f"{fixed}: scenarios.0.expectations.1: unknown metric 'steady.nope' (expected one of: "
                             "mission, controller, status, "), got[0]  # fmt: skip
    assert got[1] == (f"{fixed}: scenarios.0.expectations.2: status is a word; compare it with == and a word "
                      f"(got 'fraction(status == 1) >= 0.5') (line {line})")  # fmt: skip
    good = write_suite(tmp_path, "scenarios:\n" + scenario("a", expectations="['fraction(status == ok) >= 0.85', "
                       "'fraction(steady.dist_path_max <= 0.1) >= 0.9']"), "good.yaml")  # fmt: skip
    res = CliRunner().invoke(main, ["validate", str(good)])
    assert (res.exit_code, res.output) == (0, f"{good}: OK (suite)\n")
    (sc,) = B.load_suite(good).scenarios
    assert [e.text for e in sc.expectations] == [
        "fraction(status == ok) >= 0.85",
        "fraction(steady.dist_path_max <= 0.1) >= 0.9",
    ], "a fraction of status replaces the implied status == ok"
    other = write_suite(
        tmp_path, "scenarios:\n" + scenario("a", expectations="['fraction(t_end > 1) >= 0.5']"), "o.yaml"
    )
    (sc,) = B.load_suite(other).scenarios
    assert [e.text for e in sc.expectations] == ["status == ok", "fraction(t_end > 1) >= 0.5"]


def test_integer_and_flag_fields_of_a_suite_say_so_through_validate(tmp_path):
    body = (
        "scenarios:\n"
        + scenario("a", runs=2, dispersion="{disturbance_phase: maybe}").replace("runs: 2", "runs: 2.5")
        + "    seed: x\n"
    )
    suite = write_suite(tmp_path, body.replace("    seed: 0\n", ""))
    text = suite.read_text()
    res = CliRunner().invoke(main, ["validate", str(suite)])
    assert res.exit_code == 2, res.output
    assert res.output.splitlines() == [
        f"{suite}: scenarios.0.runs: must be an integer (got 2.5) (line {line_of(text, 'runs: 2.5')})",
        f"{suite}: scenarios.0.dispersion.disturbance_phase: must be true or false (got 'maybe') "
        f"(line {line_of(text, 'maybe')})",
        f"{suite}: scenarios.0.seed: must be an integer (got 'x') (line {line_of(text, 'seed: x')})",
    ], res.output


def test_override_errors_point_at_the_suite(tmp_path):
    body = (
        "scenarios:\n  - name: a\n    mission: MISSION\n    overrides:\n      simulation:\n"
        "        duration: -1.0\n      speed: {u0_star: 5.0, chi1: 0.8, chi2: 2.0, chi3: 0.5, extra: 1}\n"
    )
    suite = write_suite(tmp_path, body)
    msgs = problems(suite)
    assert len(msgs) == 2, msgs
    for field, line in (("simulation.duration", 6), ("speed.extra", 7)):
        prefix = f"{suite}: scenarios.0.overrides.{field}: "
        assert any(m.startswith(prefix) and m.endswith(f" (line {line})") for m in msgs), (field, msgs)


def test_duplicate_keys_in_a_suite_are_errors(tmp_path):
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("a", dispersion=None) + "    runs: 2\n")
    msgs = problems(suite)
    assert len(msgs) == 1 and msgs[0].startswith(f"{suite}: scenarios.0.runs: key given twice"), msgs


def test_summary_values_and_what_expectations_may_compare():
    """Numbers and words as text, flags as true/false, lists and mappings as JSON; an
    expectation on a list, or a flag compared with a number, is refused."""
    assert [B.expectations._kind(v) for v in (1.5, None, 3, "ok", True, [1], {"a": 1})] == [
        "number", "number", "number", "word", "flag", "data", "data"]  # fmt: skip
    assert [B.store._fmt(v) for v in (0.1, None, 3, True, [{"a": 0.1, "b": None}])] == [
        "0.1", "", "3", "true", '[{"a":0.1,"b":null}]']  # fmt: skip
    metrics = {"feasibility": "data", "waypoints.in_order": "flag", "status": "word", "t_end": "number"}
    ok = ("waypoints.in_order == true", "status == failed", "p5(t_end) >= 1")
    assert [B.expectations._metric_problem(B.parse_expectation(t), metrics) for t in ok] == ["", "", ""]
    for text in ("feasibility == x", "waypoints.in_order == 1", "status == 1", "t_end == ok", "p50(status) == 1"):
        assert B.expectations._metric_problem(B.parse_expectation(text), metrics), f"{text!r} should be refused"
    row = {"waypoints.in_order": "true", "t_end": "", "status": "ok"}
    assert B.parse_expectation("waypoints.in_order == true").holds(B.verdicts._value(row, "waypoints.in_order", "flag"))
    assert not B.parse_expectation("t_end >= 0").holds(B.verdicts._value(row, "t_end", "number")), "null fails"


def test_missing_mission_file(tmp_path):
    suite = tmp_path / "s.yaml"
    suite.write_text("scenarios:\n  - {name: a, mission: nowhere.yaml}\n", encoding="utf-8")
    assert problems(suite) == [f"{tmp_path / 'nowhere.yaml'}: file not found (expected an existing mission file)"]


def test_ci_suite_is_valid_and_covers_every_mission():
    suite = B.load_suite(ROOT / "suites" / "ci.yaml")
    used = {Path(os.path.normpath(ROOT / "suites" / sc.spec.mission)) for sc in suite.scenarios}
    shipped = {p for p in (ROOT / "missions").glob("*.yaml")}
    assert shipped <= used, f"suites/ci.yaml does not run {sorted(str(p) for p in shipped - used)}"
    # Cost in RK4-step equivalents (4 evaluations each): the helix takes about 450 bs3 steps
    # (3 evaluations) per simulated second, about 340 dopri5 steps (6 evaluations).
    per_second = {"bs3": 450 * 3 / 4, "dopri5": 340 * 6 / 4}
    cost = sum(
        sc.spec.runs * (sc.mission.simulation.n_steps if sc.mission.simulation.method == "rk4"
                        else per_second[sc.mission.simulation.method] * sc.mission.simulation.duration)
        for sc in suite.scenarios
    )  # fmt: skip
    assert cost <= 8e6, f"suites/ci.yaml costs {cost:.3g} RK4 steps (at most 8e6, about 40 s on 2 cores, for CI)"


# --------------------------------------------------------------------------- draws
def test_draws_are_within_their_ranges_and_keep_the_nominal_controller():
    m = load_mission(HELIX)
    d = B.Dispersion(parameter_spread=0.15, disturbance_amplitude_spread=0.1, disturbance_phase=True,
                     position_sigma=3.0, attitude_sigma=0.5)  # fmt: skip
    base = resolved_mission_dict(m)
    for run in range(20):
        got = resolved_mission_dict(B.draw_mission(m, d, 5, run))
        for k in B.VEHICLE_PARAMS:
            f = got["vehicle"][k] / base["vehicle"][k]
            assert 0.85 <= f <= 1.15, f"run {run}: vehicle.{k} factor {f}"
        assert got["nominal_vehicle"] == base["nominal_vehicle"], "the controller must keep the nominal vehicle"
        assert got["disturbance"]["assumed_bound"] == base["disturbance"]["assumed_bound"]
        for ax in "uvwpqr":
            g, b = got["disturbance"]["axes"][ax], base["disturbance"]["axes"][ax]
            assert 0.9 <= g["bias"] / b["bias"] <= 1.1, f"run {run}: axis {ax} bias"
            for gs, bs in zip(g["sinusoids"], b["sinusoids"], strict=True):
                assert 0.9 <= gs["amplitude"] / bs["amplitude"] <= 1.1
                assert 0.0 <= gs["phase"] < 2 * math.pi and gs["frequency"] == bs["frequency"]
        assert abs(got["initial"]["attitude"][1]) <= B.THETA_LIMIT, "theta must stay clear of pi/2"
        assert got["gains"] == base["gains"] and got["path"] == base["path"]
    assert B.draw_mission(m, d, 5, 3) == B.draw_mission(m, d, 5, 3), "the same seed and run give the same draw"
    assert B.draw_mission(m, d, 5, 3) != B.draw_mission(m, d, 6, 3)
    assert B.draw_mission(m, None, 5, 3).model_dump() == B.draw_mission(m, None, 0, 0).model_dump()


def test_streams_are_the_spawned_children_of_the_seed():
    """The docstring's claim: stream k of run i is child k of child i of SeedSequence(seed)."""
    for seed, run, k in ((0, 0, 0), (7, 12, 2), (2024, 99, 1)):
        direct = np.random.SeedSequence(seed, spawn_key=(run, k)).generate_state(4)
        spawned = np.random.SeedSequence(seed).spawn(run + 1)[run].spawn(k + 1)[k].generate_state(4)
        assert np.array_equal(direct, spawned), (seed, run, k)


def test_one_dispersion_does_not_change_the_others_draws():
    m = load_mission(HELIX)
    full = resolved_mission_dict(B.draw_mission(m, B.Dispersion(position_sigma=2.0), 3, 4))
    plant_only = resolved_mission_dict(B.draw_mission(m, B.Dispersion(), 3, 4))
    assert full["vehicle"] == plant_only["vehicle"]


# --------------------------------------------------------------------------- outputs
def test_results_and_junit(small_reference):
    suite, out = small_reference
    got = rows(out)
    assert [(r["scenario"], r["run"]) for r in got] == [("nominal", "0"), ("mc", "0"), ("mc", "1"), ("mc", "2")]
    for r in got:
        assert r["result"] == "pass" and r["status"] == "ok" and r["failed"] == "" and r["error"] == "", r
        assert float(r["t_end"]) == 2.0 and "wall_time_s" not in r
    assert got[0]["vehicle.m11"] == "215.0", "the nominal run has the nominal plant"
    assert len({r["vehicle.m11"] for r in got[1:]}) == 3, "each Monte Carlo run draws its own plant"
    root = ET.parse(out / B.JUNIT_FILE).getroot()
    assert root.tag == "testsuites"
    (ts,) = root.findall("testsuite")
    assert (ts.get("tests"), ts.get("failures"), ts.get("errors")) == ("2", "0", "0")
    assert [tc.get("name") for tc in ts.findall("testcase")] == ["nominal", "mc"]
    assert all(tc.get("classname") == "auvpf.batch" for tc in ts.findall("testcase"))
    assert sorted(p.name for p in (out / B.PLOTS_DIR).iterdir()) == [
        "mc-d_e.png", "mc-d_e_max.png", "nominal-d_e.png", "nominal-d_e_max.png"]  # fmt: skip
    lines = (out / B.SERIES_FILE).read_text().splitlines()
    assert len(lines) == 4


def test_failing_expectations_exit_1_and_junit_counts(tmp_path):
    body = ("name: mixed\nscenarios:\n" + scenario("good", runs=2, seed=1)
            + scenario("bad", runs=3, seed=2, expectations="['steady.d_e_max <= 1e-3', 'p50(steady.d_e_max) <= 1e-3']")
            + scenario("bad2", expectations="['max_abs_tau.tau_u <= 1.0']", dispersion=None))  # fmt: skip
    suite = write_suite(tmp_path, body)
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["batch", str(suite), "-o", str(out), "--junit", str(tmp_path / "j.xml"),
                                    "--workers", "2", "--no-plots"])  # fmt: skip
    assert res.exit_code == 1, res.output
    got = rows(out)
    bad = [r for r in got if r["scenario"] == "bad"]
    assert all(r["result"] == "fail" for r in bad) and all(
        r["result"] == "pass" for r in got if r["scenario"] == "good"
    )
    first = float(bad[0]["steady.d_e_max"])
    assert bad[0]["failed"] == f"steady.d_e_max <= 1e-3: got {first:.6g}"
    ts = ET.parse(tmp_path / "j.xml").getroot().find("testsuite")
    assert (ts.get("name"), ts.get("tests"), ts.get("failures"), ts.get("errors")) == ("mixed", "3", "2", "0")
    cases = {tc.get("name"): tc for tc in ts.findall("testcase")}
    assert cases["good"].find("failure") is None
    msg = cases["bad"].find("failure").get("message")
    assert msg == f"steady.d_e_max <= 1e-3: got {first:.6g} (run 0; 3 of 3 runs fail)", msg
    median = float(np.quantile([float(r["steady.d_e_max"]) for r in bad], 0.5))
    assert f"p50(steady.d_e_max) <= 1e-3: got {median:.6g} (over 3 runs)" in cases["bad"].find("failure").text
    peak = float(next(r for r in got if r["scenario"] == "bad2")["max_abs_tau.tau_u"])
    assert cases["bad2"].find("failure").get("message") == f"max_abs_tau.tau_u <= 1.0: got {peak:.6g} (run 0)"
    assert not (out / B.PLOTS_DIR).exists(), "--no-plots draws nothing"


def test_invalid_suite_exits_2(tmp_path):
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("a", expectations="[steady.nope <= 1]"))
    res = CliRunner().invoke(main, ["batch", str(suite), "-o", str(tmp_path / "out")])
    assert res.exit_code == 2, res.output
    assert "scenarios.0.expectations.0: unknown metric 'steady.nope'" in res.output
    assert not (tmp_path / "out").exists(), "nothing is written for an invalid suite"
    res = CliRunner().invoke(main, ["batch", str(suite), "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"])
    assert res.exit_code == 2, res.output


def test_same_seed_same_file_with_1_and_2_workers(small_reference, tmp_path):
    suite, out2 = small_reference
    out1 = tmp_path / "out1"
    assert B.run_suite(suite, out1, workers=1, plots=False).passed
    assert results_text(out1) == results_text(out2), "results.csv must not depend on the number of workers"


def test_dask_local_cluster_gives_the_same_results(small_reference, tmp_path):
    distributed = pytest.importorskip("distributed")
    suite, out2 = small_reference
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, host="127.0.0.1",
                                  protocol="tcp://", dashboard_address=None) as cluster:  # fmt: skip
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        outcome = B.run_suite(suite, tmp_path / "dask", scheduler=cluster.scheduler_address, plots=False)
    assert outcome.passed, outcome.lines()
    assert results_text(tmp_path / "dask") == results_text(out2), "Dask and the local pool must agree bit for bit"


def test_unreachable_scheduler_is_an_input_error(small_reference, tmp_path, monkeypatch):
    pytest.importorskip("distributed")
    monkeypatch.setattr(B.dask, "CONNECT_TIMEOUT_S", 1.0)
    with pytest.raises(ConfigError) as exc:
        B.run_suite(small_reference[0], tmp_path / "x", scheduler="tcp://127.0.0.1:9", plots=False)
    assert exc.value.messages[0].startswith("--scheduler tcp://127.0.0.1:9: cannot connect to a Dask scheduler there")
    assert not (tmp_path / "x").exists(), "nothing is written before the scheduler answers"


# --------------------------------------------------------------------------- resume
def test_resume_after_a_cut_file_completes_only_the_missing_runs(small_reference, tmp_path):
    suite, out2 = small_reference
    out = tmp_path / "cut"
    out.mkdir()
    full = results_text(out2)
    lines = full.splitlines(keepends=True)
    (out / B.RESULTS_FILE).write_text(lines[0] + lines[3] + lines[1] + lines[2][:25], encoding="utf-8")
    (out / B.MANIFEST_FILE).write_bytes((out2 / B.MANIFEST_FILE).read_bytes())
    (out / B.SERIES_FILE).write_bytes((out2 / B.SERIES_FILE).read_bytes())  # a kept row needs its series line
    ran = []
    outcome = B.run_suite(suite, out, resume=True, workers=1, plots=False,
                          progress=lambda done, total: ran.append((done, total)))  # fmt: skip
    assert outcome.ran == 2, "rows 0 and 2 were finished; the half row and row 3 are run again"
    assert ran[0] == (2, 4) and ran[-1] == (4, 4)
    assert results_text(out) == full


def test_resume_refuses_another_suite_and_a_used_folder_needs_resume_or_force(small_reference, tmp_path):
    suite, out2 = small_reference
    other = write_suite(tmp_path, SMALL.replace("seed: 11", "seed: 12"), "other.yaml")
    with pytest.raises(ConfigError) as exc:
        B.run_suite(other, out2, resume=True)
    assert exc.value.messages[0].startswith(f"{out2}: --resume: the results there are not from this suite")
    with pytest.raises(ConfigError) as exc:
        B.run_suite(suite, out2)
    assert exc.value.messages == [f"auvpf: output folder {out2} already holds a batch (use --resume to "
                                  "complete it, --force to start it again, or -o DIR)"]  # fmt: skip
    outcome = B.run_suite(suite, out2, resume=True, plots=False)
    assert outcome.ran == 0 and outcome.passed, "a finished batch resumes to nothing"


def test_killed_batch_keeps_its_rows_and_resumes(tmp_path):
    """SIGKILL the whole process group of a running `auvpf batch`, then --resume."""
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("k", runs=10, seed=4, duration=20.0))
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "auvpf", "batch", str(suite), "-o", str(out), "--workers", "1", "--no-plots", "-q"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and proc.poll() is None:
            if (out / B.RESULTS_FILE).exists() and len(results_text(out).splitlines()) >= 3:
                break
            time.sleep(0.01)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    kept = len(results_text(out).splitlines()) - 1
    if proc.returncode == 0 or kept >= 10:
        pytest.skip("the batch finished before it could be killed")
    assert kept >= 2, f"the finished rows are kept (found {kept})"
    res = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    ref = tmp_path / "ref"
    assert B.run_suite(suite, ref, workers=2, plots=False).passed
    assert results_text(out) == results_text(ref), "a resumed batch gives the file of an uninterrupted one"


# --------------------------------------------------------------------------- faults
FAULT_DIR = "AUVPF_TEST_FAULT_DIR"


def faulty_runner(task: B.Task) -> dict:
    """run_task, except: run 1 of 'raises' raises; run 1 of 'dies' kills its worker on its
    first attempt only (a marker file remembers); run 2 of 'dies' kills its worker every
    time, but only once that marker exists.

    This order and the wait make the test deterministic. When a worker dies, every run in
    flight in its pool is charged a death, even one that was submitted but had not started
    (the other worker still starting, under load). When the run that always dies came
    first, the run that dies once could be submitted behind it, be charged a death it
    never had, die on its real first attempt, and end as ``worker died``. Now the run that
    dies once is earlier in the queue, so it starts no later than the other (the pool hands
    out runs in order), and the other cannot kill the pool before that first attempt ran."""
    if task.scenario == "raises" and task.run == 1:
        raise RuntimeError("injected fault")
    if task.scenario != "dies":
        return B.run_task(task)
    marker = Path(os.environ[FAULT_DIR]) / "died-once"
    if task.run == 1 and not marker.exists():
        marker.write_text("x")
        os._exit(9)
    if task.run == 2:
        deadline = time.monotonic() + 300.0  # a safety net: run 1 always starts first
        while not marker.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        os._exit(9)
    return B.run_task(task)


def test_faults_are_recorded_and_the_batch_goes_on(tmp_path, monkeypatch):
    monkeypatch.setenv(FAULT_DIR, str(tmp_path))
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("raises", runs=3) + scenario("dies", runs=4))
    outcome = B.run_suite(suite, tmp_path / "out", workers=2, plots=False, runner=faulty_runner)
    got = {(r["scenario"], int(r["run"])): r for r in rows(tmp_path / "out")}
    assert len(got) == 7
    r = got[("raises", 1)]
    assert (r["result"], r["error"], r["status"], r["reason"]) == (
        "error",
        "raised",
        "failed",
        "RuntimeError: injected fault",
    )
    r = got[("dies", 2)]
    assert (r["result"], r["error"], r["status"]) == ("error", "worker died", "failed"), r
    assert r["reason"].startswith("its worker process died twice"), r["reason"]
    assert got[("dies", 1)]["result"] == "pass", "a run whose worker died once is retried"
    assert (tmp_path / "died-once").exists()
    for key in (("raises", 0), ("raises", 2), ("dies", 0), ("dies", 3)):
        assert got[key]["result"] == "pass", key
    assert not outcome.passed
    ts = ET.parse(tmp_path / "out" / B.JUNIT_FILE).getroot().find("testsuite")
    assert (ts.get("tests"), ts.get("failures"), ts.get("errors")) == ("2", "0", "2")
    cases = {tc.get("name"): tc for tc in ts.findall("testcase")}
    assert cases["raises"].find("error").get("message") == "run 1: raised: RuntimeError: injected fault"


def guard_runner(task: B.Task) -> dict:
    """run_task, except that run 1 of every scenario runs with bs3 and max_steps = 5, so that
    the run-time guard stops it (status failed, guard code 9): a run that fails, not one that
    raises."""
    if task.run == 1:
        sim = task.mission.simulation
        short = AdaptiveSimulation(method="bs3", duration=sim.duration, output_step=sim.output_step, max_steps=5)
        task = replace(task, mission=task.mission.model_copy(update={"simulation": short}))
    return B.run_task(task)


def test_a_fraction_of_status_lets_a_guarded_run_pass_its_scenario(tmp_path):
    body = ("name: frac\nscenarios:\n" + scenario("loose", runs=4, expectations="['fraction(status == ok) >= 0.75']")
            + scenario("strict", runs=4, expectations="['fraction(status == ok) >= 0.8']")
            + scenario("implied", runs=4, expectations="['fraction(t_end == 2) >= 0.5']"))  # fmt: skip
    suite = write_suite(tmp_path, body)
    out = tmp_path / "out"
    outcome = B.run_suite(suite, out, workers=2, plots=False, runner=guard_runner)
    lines = outcome.lines()
    assert lines[:-1] == [
        "loose: pass, 4 run(s), 1 failed",
        "  fraction: status == ok = 0.75",
        "strict: FAIL, 4 run(s), 1 failed",
        "  fraction: status == ok = 0.75",
        "  failed: fraction(status == ok) >= 0.8: got 0.75 (3 of 4 runs)",
        "implied: FAIL, 4 run(s), 1 failed",
        "  fraction: t_end == 2 = 0.75",
        "  failed: status == ok: got failed (run 1)",
    ], lines
    got = {(r["scenario"], int(r["run"])): r for r in rows(out)}
    guarded = got[("loose", 1)]
    assert (guarded["result"], guarded["status"], guarded["error"], guarded["failed"]) == (
        "fail", "failed", "", "status == ok: got failed"), guarded  # fmt: skip
    assert json.loads(guarded["guard"])["code"] == 9 and float(guarded["t_end"]) < 2.0, guarded
    t_end = float(got[("implied", 1)]["t_end"])
    assert got[("implied", 1)]["failed"] == f"status == ok: got failed; t_end == 2: got {t_end:.6g}"
    assert all(got[(name, i)]["result"] == "pass" for name in ("loose", "strict", "implied") for i in (0, 2, 3))
    ts = ET.parse(out / B.JUNIT_FILE).getroot().find("testsuite")
    assert (ts.get("tests"), ts.get("failures"), ts.get("errors")) == ("3", "2", "0")
    cases = {tc.get("name"): tc for tc in ts.findall("testcase")}
    assert cases["loose"].find("failure") is None
    assert cases["loose"].find("system-out").text == "loose: pass, 4 run(s), 1 failed\n  fraction: status == ok = 0.75"
    assert cases["strict"].find("failure").get("message") == "fraction(status == ok) >= 0.8: got 0.75 (3 of 4 runs)"
    res = CliRunner().invoke(main, ["batch", str(write_suite(tmp_path, "scenarios:\n" + scenario(
        "ok", runs=2, expectations="['fraction(status == ok) >= 1']"), "ok.yaml")), "-o", str(tmp_path / "ok"),
        "--workers", "1", "--no-plots"])  # fmt: skip
    assert res.exit_code == 0, res.output
    assert res.output.splitlines()[:2] == ["ok: pass, 2 run(s), 0 failed", "  fraction: status == ok = 1"]


def test_an_upper_bound_fraction_fails_the_rows_it_counts_not_the_others(tmp_path):
    """fraction(E) <= F bounds the share of runs where E holds: those rows are 'fail',
    the others 'pass' (before: every run where E did not hold, the good ones, was 'fail')."""
    body = "name: upper\nscenarios:\n" + scenario(
        "upper", runs=4, expectations="['fraction(status == failed) <= 0.25']"
    )
    out = tmp_path / "out"
    outcome = B.run_suite(write_suite(tmp_path, body), out, workers=2, plots=False, runner=guard_runner)
    assert outcome.lines()[:-1] == ["upper: pass, 4 run(s), 1 failed", "  fraction: status == failed = 0.25"]
    got = {int(r["run"]): (r["result"], r["failed"]) for r in rows(out)}
    assert got == {0: ("pass", ""), 1: ("fail", "fraction(status == failed) <= 0.25: this run has status == failed "
                                              "(got failed)"), 2: ("pass", ""), 3: ("pass", "")}  # fmt: skip


def test_a_run_that_raises_on_dask_is_recorded(tmp_path):
    distributed = pytest.importorskip("distributed")
    suite = write_suite(tmp_path, "scenarios:\n" + scenario("raises", runs=3))
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, host="127.0.0.1",
                                  protocol="tcp://", dashboard_address=None) as cluster:  # fmt: skip
        outcome = B.run_suite(suite, tmp_path / "out", scheduler=cluster.scheduler_address, plots=False,
                              runner=faulty_runner)  # fmt: skip
    got = [(r["run"], r["result"], r["error"], r["reason"]) for r in rows(tmp_path / "out")]
    assert got == [
        ("0", "pass", "", ""),
        ("1", "error", "raised", "RuntimeError: injected fault"),
        ("2", "pass", "", ""),
    ]
    assert not outcome.passed


def test_histogram_of_a_tiny_spread_reads_as_numbers_with_the_legend_off_the_bars(tmp_path, monkeypatch):
    """A spread of 6 um on 0.2 m: drawn as differences in um, no offset label, the
    legend above the axes (issue 9, item 7)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    assert B.plots._histogram_scale([0.2, 0.2000061]) == (0.2, 1e6, "µm")
    assert B.plots._histogram_scale([0.2, 0.3]) == (0.0, 1.0, "m") and B.plots._histogram_scale([0.2]) == (
        0.0,
        1.0,
        "m",
    )
    sc = next(s for s in B.load_suite(ROOT / "suites" / "ci.yaml").scenarios if s.name == "helix-monte-carlo")
    rows = [{"steady.d_e_max": repr(0.2 + k * 1e-6)} for k in range(7)]
    figures = {}
    monkeypatch.setattr(B.plots, "_save_figure", lambda fig, path: figures.setdefault(path.name, fig))
    B.write_plots(tmp_path, sc, rows, {})
    fig = figures["helix-monte-carlo-d_e_max.png"]
    FigureCanvasAgg(fig).draw()
    (ax,) = fig.axes
    assert ax.get_xlabel() == "steady.d_e_max - 0.2 m [µm]"
    assert ax.xaxis.get_offset_text().get_text() == ""
    ticks = [t.get_text() for t in ax.get_xticklabels() if t.get_text()]
    assert len(set(ticks)) == len(ticks) >= 3, ticks
    legend, box = ax.get_legend().get_window_extent(), ax.get_window_extent()
    assert legend.y0 >= box.y1 - 1.0, "the legend sits above the bars"


@pytest.mark.parametrize("values", [[0.2000203919], [0.2, 0.2000061]])
def test_histogram_axis_holds_the_values_and_the_thresholds_it_says_are_on_it(tmp_path, monkeypatch, values):
    """One run: the axis spans the value and the 0.25 m threshold beside it, drawn as a
    line and not labelled off the axis (it ran -0.3..0.7 with "(off the axis)"). A spread
    of µm: thresholds 5e4 µm away are off the axis, to the right, and said so."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    suite = B.load_suite(ROOT / "suites" / "ci.yaml")
    sc = next(s for s in suite.scenarios if s.name == ("helix" if len(values) == 1 else "helix-monte-carlo"))
    figures = {}
    monkeypatch.setattr(B.plots, "_save_figure", lambda fig, path: figures.setdefault(path.name, fig))
    B.write_plots(tmp_path, sc, [{"steady.d_e_max": repr(v)} for v in values], {})
    fig = figures[f"{sc.name}-d_e_max.png"]
    FigureCanvasAgg(fig).draw()
    (ax,) = fig.axes
    lo, hi = ax.get_xlim()
    ref, scale, _ = B.plots._histogram_scale(values)
    shown = [(v - ref) * scale for v in values]
    assert lo < min(shown) and max(shown) < hi
    bars = [p for p in ax.patches if p.get_height() > 0]
    assert sum(p.get_height() for p in bars) == len(values)
    assert all(lo <= p.get_x() and p.get_x() + p.get_width() <= hi for p in bars)
    labels = ax.get_legend().get_texts()
    thresholds = [e for e in sc.expectations if e.metric == "steady.d_e_max" and e.numeric]
    assert thresholds and len(labels) == len(thresholds)
    for exp, text in zip(thresholds, labels, strict=True):
        x = (float(exp.value) - ref) * scale
        on = lo <= x <= hi
        assert text.get_text() == (exp.text if on else f"{exp.text} (off the axis, to the right)")
        if len(values) == 1:
            assert on and hi - lo < 0.1  # 0.25 beside 0.2, not -0.3..0.7
            assert any(list(line.get_xdata()) == [x, x] for line in ax.lines)
        else:
            assert not on


def test_histogram_draws_the_threshold_of_a_fraction_not_its_fraction(tmp_path, monkeypatch):
    suite = B.load_suite(ROOT / "suites" / "ci.yaml")
    sc = next(s for s in suite.scenarios if s.name == "helix-monte-carlo")
    sc = replace(sc, expectations=(B.parse_expectation("fraction(steady.d_e_max <= 0.2) >= 0.5"),))
    figures = {}
    monkeypatch.setattr(B.plots, "_save_figure", lambda fig, path: figures.setdefault(path.name, fig))
    B.write_plots(tmp_path, sc, [{"steady.d_e_max": repr(v)} for v in (0.1, 0.15, 0.25)], {})
    (ax,) = figures[f"{sc.name}-d_e_max.png"].axes
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["fraction(steady.d_e_max <= 0.2) >= 0.5"]
    ref, scale, _ = B.plots._histogram_scale([0.1, 0.15, 0.25])
    x = (0.2 - ref) * scale
    assert [list(line.get_xdata()) for line in ax.lines] == [[x, x]], "the line is at 0.2 m, not at 0.5"


def test_batch_plots_print_no_warning(tmp_path, monkeypatch, capfd):
    """A warning raised while the batch figures are drawn (here injected) reaches neither
    the warnings machinery of the caller nor stderr; both figures are written."""
    import warnings

    sc = next(s for s in B.load_suite(ROOT / "suites" / "ci.yaml").scenarios if s.name == "helix")
    real = B.plots._histogram_scale

    def noisy(vals):
        warnings.warn("injected", UserWarning, stacklevel=2)
        return real(vals)

    monkeypatch.setattr(B.plots, "_histogram_scale", noisy)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        B.write_plots(tmp_path, sc, [{"steady.d_e_max": "0.2"}], {0: {"t": [0.0, 1.0], "d_e": [1.0, 0.2]}})
    assert caught == []
    assert capfd.readouterr().err == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["helix-d_e.png", "helix-d_e_max.png"]
