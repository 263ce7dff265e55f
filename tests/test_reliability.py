"""Issue 25: the breaks of the second hostile battery, each a black-box test of the
command line (click's CliRunner, or ``python -m auvpf`` in a subprocess where signals,
exit codes or a full standard output matter), asserting what the issue requires after
the fix. Each is ``xfail(strict=True)`` until its fix lands: it must fail today.

Test names start with the battery's category, so that one category can be re-run:
``pytest tests/test_reliability.py -k yaml`` (yaml, csv, folder, batch, numerics, cli,
flaky). Every test uses tmp_path only (the autouse fixture of conftest.py gives each a
fresh current folder). The design of each fix is in the team notes (25-reliability.md).
"""

from __future__ import annotations

import csv
import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from click.testing import CliRunner

from auvpf.cli import main
from helpers import ROOT
from mission_files import CONFIGS, helix_text, line_of, write_mission

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals, files and /proc")

PY = sys.executable
CPUS = len(os.sched_getaffinity(0))
RUNS_PER_SCENARIO = 10_000  # the documented caps of the design (notes/25-reliability.md)
RUNS_PER_SUITE = 20_000
COMPARE_RUNS = 10_000
FULL_STDOUT = "auvpf: cannot write to standard output: No space left on device\n"


def xfail(reason: str):
    return pytest.mark.xfail(strict=True, reason=f"issue 25: {reason}")


# --------------------------------------------------------------------------- helpers
def cli(*args: str) -> tuple[int, str, str]:
    """``auvpf ARGS`` in this process: (exit code, stdout, stderr); no exception but SystemExit."""
    runner = CliRunner(mix_stderr=False) if "mix_stderr" in CliRunner.__init__.__code__.co_varnames else CliRunner()
    res = runner.invoke(main, [str(a) for a in args])
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    return res.exit_code, res.stdout, res.stderr


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # a background job's SIGINT is ignored (item 10)


def start(args: list, cwd: Path, **kw) -> subprocess.Popen:
    """``python -m auvpf ARGS`` in ``cwd``, SIGINT at its default, in its own session."""
    kw.setdefault("stdout", subprocess.PIPE)
    kw.setdefault("stderr", subprocess.PIPE)
    return subprocess.Popen([PY, "-m", "auvpf", *map(str, args)], cwd=cwd, text=True, start_new_session=True,
                            preexec_fn=kw.pop("preexec_fn", _default_sigint), **kw)  # fmt: skip


def run(args: list, cwd: Path, timeout: float = 120, **kw) -> subprocess.CompletedProcess:
    """:func:`start` to the end; its process group is killed if it outlives ``timeout``."""
    proc = start(args, cwd, **kw)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail(f"auvpf {' '.join(map(str, args))} did not end within {timeout} s")
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def capped(gb: float):
    """A preexec_fn: SIGINT at its default and an address-space cap (today's unbounded
    allocations fail fast instead of loading the shared machine)."""

    def limit() -> None:
        _default_sigint()
        resource.setrlimit(resource.RLIMIT_AS, (int(gb * 2**30), int(gb * 2**30)))

    return limit


def no_traceback(err: str) -> None:
    assert "Traceback" not in err and "Exception ignored" not in err, err


def one_line(err: str) -> str:
    no_traceback(err)
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


def mission(folder: Path, duration: float = 1.0, name: str = "m.yaml", **replace: str) -> Path:
    """missions/helix.yaml at fixed-step RK4 0.001 s (absolute configs/), with text replaced."""
    text = helix_text(duration, step=0.001)
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new)
    return write_mission(folder, text, name)


def route(folder: Path, rows: list[str] | None = None, name: str = "route.csv", header: str = "x,y,z") -> Path:
    path = folder / name
    path.write_text("\n".join([header, *(rows or ["0,0,0", "250,0,0", "500,0,0"])]) + "\n", encoding="utf-8")
    return path


def suite(folder: Path, runs: int = 2, duration: float = 0.5, name: str = "s", scenarios: int = 1) -> Path:
    """A suite of ``scenarios`` copies of the shipped helix (bs3), ``runs`` Monte Carlo runs of ``duration`` s."""
    body = "".join(
        f"  - name: {name}{i}\n    mission: {(ROOT / 'missions' / 'helix.yaml').as_posix()}\n    runs: {runs}\n"
        f"    dispersion: {{}}\n    overrides: {{simulation: {{duration: {duration}}}}}\n"
        for i in range(scenarios)
    )
    path = folder / f"{name}.yaml"
    path.write_text(f"name: {name}\nscenarios:\n{body}", encoding="utf-8")
    return path


def data_rows(path: Path) -> list[dict]:
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            return list(csv.DictReader(fh))
    except (OSError, csv.Error):
        return []


def wait_for(predicate, timeout: float, what: str, proc: subprocess.Popen | None = None) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        if proc is not None and proc.poll() is not None:
            pytest.fail(f"the program ended ({proc.returncode}) before {what}: {proc.stderr.read()[-2000:]}")
        time.sleep(0.05)
    pytest.fail(f"not {what} within {timeout} s")


def cpu_s(pid: int) -> float:
    """CPU time (user + system) of process ``pid`` so far, s."""
    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def children(pid: int) -> set[int]:
    """Processes whose parent is ``pid`` (not zombies)."""
    out = set()
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                with open(f"/proc/{p}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid and fields[0] != "Z":
                out.add(int(p))
    return out


def alive(pids: set[int]) -> set[int]:
    def running(p: int) -> bool:
        try:
            with open(f"/proc/{p}/stat") as fh:
                return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
        except OSError:
            return False

    return {p for p in pids if running(p)}


def junit_passes(path: Path) -> bool:
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    return all(int(s.get("failures", 0)) + int(s.get("errors", 0)) == 0 for s in suites)


# ============================================================================ 1. data loss
def test_folder_save_mission_never_overwrites_the_points_file_it_reads(tmp_path):
    points = route(tmp_path)
    before = points.read_bytes()
    code, _, err = cli("waypoints", points, "--save-mission", points, "--duration", "1", "--no-plots",
                       "-o", tmp_path / "out")  # fmt: skip
    assert code == 2, err
    assert one_line(err) == (f"auvpf: --save-mission {points}: is the points file the mission is built from "
                             "(expected another file; nothing written)")  # fmt: skip
    assert points.read_bytes() == before
    assert not (tmp_path / "out").exists()


def test_folder_save_mission_refuses_an_existing_file_without_force(tmp_path):
    saved = tmp_path / "m.yaml"
    saved.write_text("# mine\n", encoding="utf-8")
    code, _, err = cli("waypoints", route(tmp_path), "--save-mission", saved, "--duration", "1", "--no-plots",
                       "-o", tmp_path / "out")  # fmt: skip
    assert code == 2, err
    assert one_line(err) == (f"auvpf: --save-mission {saved}: already exists (use --force to replace it, or "
                             "another file; nothing written)")  # fmt: skip
    assert saved.read_text(encoding="utf-8") == "# mine\n"
    assert not (tmp_path / "out").exists()


def test_folder_save_mission_with_force_replaces_the_file(tmp_path):
    """Guard of the fix above (holds today): --force does replace it."""
    saved = tmp_path / "m.yaml"
    saved.write_text("# mine\n", encoding="utf-8")
    code, _, err = cli("waypoints", route(tmp_path), "--save-mission", saved, "--duration", "1", "--no-plots",
                       "-o", tmp_path / "out", "--force")  # fmt: skip
    assert code == 0, err
    assert saved.read_text(encoding="utf-8").startswith("name: waypoints-from-options")


# ============================================================================ 2. a stale verdict
@pytest.fixture(scope="module")
def passed_batch(tmp_path_factory) -> Path:
    """The folder of a passing batch of suite A (junit.xml, plots/a0-*.png)."""
    folder = tmp_path_factory.mktemp("passed")
    res = run(["batch", suite(folder, runs=2, name="a"), "-o", folder / "out", "--workers", "1", "-q"], folder, 300)
    assert res.returncode == 0, res.stderr
    assert junit_passes(folder / "out" / "junit.xml") and (folder / "out" / "plots" / "a0-d_e.png").exists()
    return folder / "out"


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["SIGKILL", "SIGINT"])
def test_batch_force_start_removes_the_old_verdict_and_marks_the_folder_incomplete(tmp_path, passed_batch, sig):
    out = tmp_path / "out"
    shutil.copytree(passed_batch, out)
    proc = start(["batch", suite(tmp_path, runs=8, duration=4.0, name="b"), "-o", out, "--force", "--workers", "1",
                  "-q"], tmp_path)  # fmt: skip
    try:
        wait_for(lambda: any(r["scenario"] == "b0" for r in data_rows(out / "results.csv")), 300,
                 "a row of the new batch", proc)  # fmt: skip
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    if sig == signal.SIGINT:
        assert proc.returncode == 130
        one_line(err)
    assert not list((out / "plots").glob("a0-*")), "the old suite's plots are gone"
    assert not (out / "junit.xml").exists() or not junit_passes(out / "junit.xml"), "no passing verdict"
    assert json.loads((out / "batch.json").read_text())["complete"] is False


# ============================================================================ 3. unbounded work
def test_batch_runs_above_the_cap_are_refused_by_validate(tmp_path):
    path = suite(tmp_path, runs=RUNS_PER_SCENARIO + 1)
    code, _, err = cli("validate", path)
    assert code == 2
    line = one_line(err)
    assert line.startswith(f"{path}: scenarios.0.runs: ") and str(RUNS_PER_SCENARIO) in line, line
    assert line.endswith(f"(line {line_of(path.read_text(), 'runs:')})"), line


@pytest.mark.parametrize("command", ["validate", "batch"])
def test_batch_runs_of_a_suite_above_the_cap_are_refused_before_any_work(tmp_path, command):
    path = suite(tmp_path, runs=RUNS_PER_SCENARIO, scenarios=3)
    res = run([command, path, *(["-o", tmp_path / "out"] if command == "batch" else [])], tmp_path, 45,
              preexec_fn=capped(1.5))  # fmt: skip
    assert res.returncode == 2, res.stderr[-2000:]
    line = one_line(res.stderr)
    assert line.startswith(f"{path}: scenarios: ") and str(3 * RUNS_PER_SCENARIO) in line, line
    assert str(RUNS_PER_SUITE) in line, line
    assert not (tmp_path / "out").exists()


def test_batch_compare_runs_above_the_cap_are_refused_at_once(tmp_path):
    res = run(["compare", mission(tmp_path), "--runs", "1000000", "-o", tmp_path / "out", "--no-plots"], tmp_path,
              45, preexec_fn=capped(1.5))  # fmt: skip
    assert res.returncode == 2, res.stderr[-2000:]
    no_traceback(res.stderr)
    assert "--runs" in res.stderr and str(COMPARE_RUNS) in res.stderr, res.stderr
    assert not (tmp_path / "out").exists()


def test_batch_workers_are_capped_at_the_cpus_with_a_note(tmp_path):
    proc = start(["batch", suite(tmp_path, runs=6, duration=2.0), "-o", tmp_path / "out", "--workers", "1000",
                  "--no-plots"], tmp_path)  # fmt: skip
    seen: set[int] = set()
    try:
        end = time.monotonic() + 300
        while proc.poll() is None and time.monotonic() < end:
            seen |= children(proc.pid)
            time.sleep(0.05)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 0, err
    assert f"auvpf: --workers 1000: capped at {CPUS}, the CPUs available to this process\n" in err
    assert len(seen) <= CPUS + 1, f"{len(seen)} child processes (the workers and multiprocessing's tracker)"


def test_batch_sigterm_leaves_no_worker_process(tmp_path):
    """Guard (holds today with few workers): after SIGTERM the batch's workers are gone
    within 2 s, and no child prints a traceback."""
    proc = start(["batch", suite(tmp_path, runs=16, duration=2.0), "-o", tmp_path / "out", "--workers", str(CPUS),
                  "--no-plots", "-q"], tmp_path)  # fmt: skip
    seen: set[int] = set()
    try:
        wait_for(lambda: seen.update(children(proc.pid)) or data_rows(tmp_path / "out" / "results.csv"), 300,
                 "a first row", proc)  # fmt: skip
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert one_line(err) == (f"auvpf: {tmp_path / 's.yaml'}: batch interrupted; finished runs are kept "
                             "(complete with --resume)")  # fmt: skip
    time.sleep(2.0)
    assert not alive(seen), "worker processes outlived the batch"


def test_numerics_a_long_run_is_warned_with_its_estimated_wall_time(tmp_path):
    path = mission(tmp_path, duration=100_000.0)  # 1e8 RK4 steps at 0.001 s: minutes of wall time
    code, out, err = cli("validate", path)
    assert code == 0 and out == f"{path}: OK (mission)\n", err
    line = one_line(err)
    assert line.startswith(f"{path}: simulation.duration: ") and "estimated wall time" in line, line


@pytest.mark.slow
def test_batch_memory_does_not_grow_with_the_number_of_runs(tmp_path):
    def peak_mb(runs: int) -> float:
        folder = tmp_path / str(runs)
        folder.mkdir()
        proc = start(["batch", suite(folder, runs=runs, duration=0.5), "-o", folder / "out", "--workers", "1",
                      "--no-plots", "-q"], folder)  # fmt: skip
        try:
            wait_for(lambda: data_rows(folder / "out" / "results.csv"), 300, "a first row", proc)
            proc.send_signal(signal.SIGTERM)
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        proc.returncode = os.waitstatus_to_exitcode(status)
        return usage.ru_maxrss / 1024

    small, large = peak_mb(2), peak_mb(2000)
    assert large - small < 20.0, f"peak RSS {small:.0f} MB with 2 runs, {large:.0f} MB with 2000"


# ============================================================================ 4. slow interrupts, lost samples
def test_numerics_ctrl_c_stops_within_a_second_and_keeps_the_samples(tmp_path):
    # bs3, 200 output intervals of 20 s; today a chunk is 100 of them, 2000 s of simulated time (about 13 s of CPU)
    text = helix_text(4_000.0).replace("output_step: 0.1", "output_step: 20.0")
    path = write_mission(tmp_path, text, "long.yaml")
    out = tmp_path / "out"
    proc = start(["run", path, "-o", out, "--no-plots"], tmp_path)
    try:
        wait_for(lambda: (out / ".auvpf.lock").exists(), 120, "the output folder claimed", proc)
        cpu0 = cpu_s(proc.pid)
        wait_for(lambda: cpu_s(proc.pid) > cpu0 + 5.0, 300, "5 s of CPU in the run", proc)  # in the compiled loop
        cpu_at_signal = cpu_s(proc.pid)
        proc.send_signal(signal.SIGINT)
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        err = proc.stderr.read()
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    after = usage.ru_utime + usage.ru_stime - cpu_at_signal
    assert after < 1.5, f"{after:.1f} s of CPU between Ctrl-C and the exit"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and summary["t_end"] > 0.0, summary["t_end"]
    assert summary["reason"] == f"interrupted by the user at t = {summary['t_end']:g} s", summary["reason"]
    rows = data_rows(out / "trajectory.csv")
    assert len(rows) >= 2 and float(rows[-1]["t"]) == pytest.approx(summary["t_end"]), "it says where it stopped"


# ============================================================================ 5. wrong success
def test_numerics_end_within_beyond_the_last_leg_is_refused(tmp_path):
    out = tmp_path / "out"
    code, _, err = cli("waypoints", route(tmp_path), "--end-within", "1e6", "--no-plots", "-o", out)
    assert code == 2, err
    assert one_line(err).startswith("--end-within: "), err
    assert not out.exists()


# ============================================================================ 6. strict numbers
YAML_1_1 = ["0132", "1:30", "9_0", "0x5A", "0o132", "0b1011010", "1_000.5", "1:30.0"]


@pytest.mark.parametrize("literal", YAML_1_1)
def test_yaml_numbers_of_yaml_1_1_are_refused_with_the_line(tmp_path, literal):
    path = mission(tmp_path, **{"radius: 90.0": f"radius: {literal}"})
    code, _, err = cli("validate", path)
    assert code == 2
    line = one_line(err)
    n = line_of(path.read_text(), "radius:")
    assert line.startswith(f"{path}: path.radius: ") and line.endswith(f"(line {n})"), line
    assert literal in line and "YAML 1.2" in line, line


def test_yaml_numbers_of_a_suite_are_yaml_1_2(tmp_path):
    path = suite(tmp_path)
    path.write_text(path.read_text().replace("runs: 2", "runs: 0x2"), encoding="utf-8")
    code, _, err = cli("validate", path)
    assert code == 2
    line = one_line(err)
    assert line.startswith(f"{path}: scenarios.0.runs: ") and "0x2" in line and "YAML 1.2" in line, line


@pytest.mark.parametrize("literal", ["90", "+90", "90.0", "90.", "9.0e1", "9e1", "900e-1"])
def test_yaml_numbers_of_yaml_1_2_are_read(tmp_path, literal):
    """Guard of the fix above (holds today): the YAML 1.2 core schema's numbers stay numbers."""
    path = mission(tmp_path, **{"radius: 90.0": f"radius: {literal}"})
    assert cli("validate", path)[:2] == (0, f"{path}: OK (mission)\n")


@pytest.mark.parametrize("field", ["6_0", "1_0.5", "\u0666\u0660", "\uff16\uff10"],
                         ids=["6_0", "1_0.5", "arabic-indic", "fullwidth"])  # fmt: skip
def test_csv_fields_are_plain_decimal_or_scientific(tmp_path, field):
    points = route(tmp_path, ["0,0,0", f"{field},0,0", "500,0,0"])
    code, _, err = cli("check", points)
    assert code == 2
    assert one_line(err).startswith(f"{points}: line 3: ") and field in err, err


def test_csv_with_quoted_fields_is_read_as_csv(tmp_path):
    points = route(tmp_path, ['"0","0","0"', '"250","0","0"', '"500","0","0"'], header='"x","y","z"')
    code, out, err = cli("check", points)
    assert code == 0, err
    assert out.splitlines()[-1].startswith("verdict: ")


# ============================================================================ 7. infrastructure failures
@pytest.mark.slow
def test_batch_runs_lost_with_the_scheduler_are_lost_and_resumed(tmp_path):
    pytest.importorskip("distributed")
    dask = str(Path(PY).with_name("dask"))
    if not os.path.exists(dask):
        pytest.skip("no dask command beside the interpreter")

    def cluster(tag: str) -> tuple[subprocess.Popen, subprocess.Popen, str]:
        info = tmp_path / f"{tag}.json"
        quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "start_new_session": True}
        sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(info)], **quiet)  # fmt: skip
        wait_for(lambda: info.exists() and info.stat().st_size > 0, 120, "the scheduler up")
        time.sleep(0.5)
        worker = subprocess.Popen([dask, "worker", "--scheduler-file", str(info), "--nthreads", "1", "--nworkers",
                                   "1", "--no-dashboard"], **quiet)  # fmt: skip
        return sched, worker, json.loads(info.read_text())["address"]

    def stop(*procs: subprocess.Popen) -> None:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            p.wait()

    path, out = suite(tmp_path, runs=6, duration=8.0), tmp_path / "out"
    sched, worker, address = cluster("first")
    try:
        proc = start(["batch", path, "-o", out, "--scheduler", address, "--no-plots", "-q"], tmp_path)
        wait_for(lambda: data_rows(out / "results.csv"), 300, "a first row", proc)
        stop(sched)  # the scheduler is gone mid-batch
        _, err = proc.communicate(timeout=120)
    finally:
        stop(sched, worker)
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 1, err
    no_traceback(err)
    assert not re.search(r"(?m)^\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d+ - distributed\.", err), "a raw distributed log"
    rows = data_rows(out / "results.csv")
    assert len(rows) == 6 and {r["result"] for r in rows} <= {"pass", "lost"} and "lost" in {r["result"] for r in rows}
    assert not junit_passes(out / "junit.xml")
    sched, worker, address = cluster("second")
    try:
        res = run(["batch", path, "-o", out, "--scheduler", address, "--resume", "--no-plots", "-q"], tmp_path, 300)
    finally:
        stop(sched, worker)
    assert res.returncode == 0, res.stderr
    assert [r["result"] for r in data_rows(out / "results.csv")] == ["pass"] * 6


# ============================================================================ 8. tracebacks
@pytest.mark.parametrize("args", [["--help"], ["--version"], ["run", "--help"]], ids=" ".join)
def test_cli_help_and_version_into_a_full_stdout_are_one_line(tmp_path, args):
    """(``run --help`` held before the fix: a command's help is written inside the command group.)"""
    with open("/dev/full", "w") as full:
        res = run(args, tmp_path, 60, stdout=full)
    assert (res.returncode, res.stderr) == (1, FULL_STDOUT)


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_cli_connect_timeout_must_be_finite(tmp_path, value):
    """(``-inf`` held before the fix: click's range refuses it.)"""
    code, _, err = cli("batch", suite(tmp_path), "--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", value)
    assert code == 2
    no_traceback(err)
    assert "--connect-timeout" in err and value in err, err
    assert not (tmp_path / "runs").exists() and not os.listdir(".")


def test_cli_worker_timeout_must_be_finite(tmp_path):
    code, _, err = cli("batch", suite(tmp_path), "--scheduler", "tcp://127.0.0.1:1", "--worker-timeout", "inf")
    assert code == 2
    no_traceback(err)
    assert "--worker-timeout" in err and "inf" in err, err


@pytest.mark.slow  # it compiles the core once and the fixed-step integrator again (minutes under load)
@pytest.mark.parametrize("which", ["index", "data"])
def test_folder_a_corrupted_numba_cache_is_recompiled_with_a_note(tmp_path, which):
    """A cache of the core made by ``python -m auvpf`` itself, under NUMBA_CACHE_DIR, then cut.

    The cache is not copied from ``auvpf.__file__``'s tree: under ``.ci/run`` the tests import the
    checkout while ``python -m auvpf`` in a temporary folder imports the installed package, whose
    cache lies elsewhere (a copy of the checkout's cache went unread, and the test failed there)."""
    cache = tmp_path / "numba-cache"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    res = run(["run", mission(tmp_path), "-o", tmp_path / "out0", "--no-plots", "-q"], tmp_path, 900, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    victims = sorted(cache.rglob("fixed.integrate-*" + (".nbi" if which == "index" else ".nbc")))
    assert victims, "the fixed-step integrator is in numba's cache (mission() runs RK4)"
    for victim in victims:
        victim.write_bytes(victim.read_bytes()[: victim.stat().st_size // 2])
    res = run(["run", mission(tmp_path), "-o", tmp_path / "out", "--no-plots", "-q"], tmp_path, 900, env=env)
    assert res.returncode == 0, res.stderr[-3000:]
    assert one_line(res.stderr).startswith("auvpf: numba's cache of the simulation core was damaged"), res.stderr
    res = run(["run", mission(tmp_path), "-o", tmp_path / "out2", "--no-plots", "-q"], tmp_path, 600, env=env)
    assert (res.returncode, res.stderr) == (0, ""), "repaired: the next run is quiet"


# ============================================================================ 9. smaller
def test_csv_coordinates_beyond_any_route_are_named_not_called_vertical(tmp_path):
    points = route(tmp_path, ["0,0,0", "1e308,0,0"])
    code, _, err = cli("check", points)
    assert code == 2
    line = one_line(err)
    assert line.startswith(f"{points}: line 3: ") and "vertical" not in line, line


def test_folder_the_summary_line_of_a_long_route_stays_short(tmp_path):
    points = route(tmp_path, [f"{10.0 * i},{10.0 * (i % 2)},0" for i in range(3000)])
    code, out, err = cli("waypoints", points, "--duration", "1", "--no-plots", "-o", tmp_path / "out")
    assert code == 0, err
    assert len(out.splitlines()) == 1 and len(out) < 2000, f"{len(out)} characters"


@pytest.mark.slow
def test_folder_what_waypoints_accepts_its_saved_mission_reruns(tmp_path):
    points = route(tmp_path, [f"{10.0 * i},{10.0 * (i % 2)},0" for i in range(26_000)])  # > 100 000 YAML values
    saved = tmp_path / "saved.yaml"
    code, _, err = cli("waypoints", points, "--save-mission", saved, "--duration", "1", "--no-plots",
                       "-o", tmp_path / "out")  # fmt: skip
    if code == 2:  # refused by a documented cap of waypoints: one line, nothing written
        assert one_line(err).startswith(f"{points}: ") and not saved.exists(), err
    else:
        assert cli("validate", saved)[:2] == (0, f"{saved}: OK (mission)\n")


def test_folder_an_output_path_with_a_newline_keeps_one_summary_line(tmp_path):
    code, out, err = cli("run", mission(tmp_path), "-o", tmp_path / "a\nb", "--no-plots")
    assert code == 0, err
    assert len(out.splitlines()) == 1 and out.rstrip("\n").endswith("a\\nb"), out


def test_folder_an_empty_output_path_is_refused(tmp_path):
    code, _, err = cli("run", mission(tmp_path), "-o", "", "--no-plots")
    assert code == 2
    assert "-o" in one_line(err), err
    assert os.listdir(".") == [], "nothing written into the current folder"


def test_folder_an_output_path_under_a_file_names_the_file(tmp_path):
    (tmp_path / "afile").write_text("")
    code, _, err = cli("run", mission(tmp_path), "-o", tmp_path / "afile" / "sub", "--no-plots")
    assert code == 2
    line = one_line(err)
    assert f"{tmp_path / 'afile'}" in line and "not a folder" in line, line


def test_batch_an_unusable_junit_path_is_refused_before_any_run(tmp_path):
    (tmp_path / "afile").write_text("")
    code, _, err = cli("batch", suite(tmp_path), "-o", tmp_path / "out", "--junit", tmp_path / "afile" / "j.xml",
                       "--no-plots", "-q")  # fmt: skip
    assert code == 2
    assert one_line(err).startswith(f"auvpf: --junit {tmp_path / 'afile' / 'j.xml'}: "), err
    assert not (tmp_path / "out" / "results.csv").exists(), "refused before any run"


def test_batch_resume_repairs_series_jsonl(tmp_path):
    path, out = suite(tmp_path, runs=3), tmp_path / "out"
    assert cli("batch", path, "-o", out, "--workers", "1", "--no-plots", "-q")[0] == 0
    lines = (out / "series.jsonl").read_text().splitlines()
    (out / "series.jsonl").write_text(lines[0] + "\n" + lines[1][: len(lines[1]) // 2], encoding="utf-8")  # torn
    assert cli("batch", path, "-o", out, "--resume", "--workers", "1", "--no-plots", "-q")[0] == 0
    series = [json.loads(ln) for ln in (out / "series.jsonl").read_text().splitlines()]
    assert sorted(rec["run"] for rec in series) == [0, 1, 2], "a series line for every row"
    assert len(data_rows(out / "results.csv")) == 3


@pytest.mark.parametrize("old, new, key", [("rtol: 1.0e-6", "rtol: 1.0e-300", "rtol"),
                                           ("atol: 1.0e-6", "atol: 1.0e-6\n  min_step: 1", "min_step")])  # fmt: skip
def test_numerics_tolerances_that_fail_at_t0_are_refused_by_validate(tmp_path, old, new, key):
    path = write_mission(tmp_path, helix_text(1.0).replace(old, new))
    code, _, err = cli("validate", path)
    assert code == 2
    line = one_line(err)
    n = line_of(path.read_text(), f"{key}:")
    assert line.startswith(f"{path}: simulation.{key}: ") and line.endswith(f"(line {n})"), line


def test_numerics_a_one_row_depth_profile_says_at_least_two(tmp_path):
    text = (ROOT / "missions" / "lauv-helix-current.yaml").read_text().replace("../configs/", f"{CONFIGS}/")
    text = text.replace("  velocity: [0.0, 0.25, 0.0]", "  velocity: [0.0, 0.25, 0.0]\n  depth_profile: [[0, 1.0]]")
    path = write_mission(tmp_path, text)
    code, _, err = cli("validate", path)
    assert code == 2
    line = one_line(err)
    assert line.startswith(f"{path}: current.depth_profile: ") and "at least 2" in line, line


def test_folder_init_force_over_a_file_named_missions_writes_nothing(tmp_path):
    folder = tmp_path / "i"
    folder.mkdir()
    (folder / "missions").write_text("mine\n")
    code, _, err = cli("init", folder, "--force")
    assert code == 2
    line = one_line(err)
    assert f"{folder / 'missions'}" in line and "nothing written" in line, line
    assert sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*")) == ["missions"]


# ============================================================================ 10. tests that flake
FLAKY = ["tests/test_cli.py::test_an_interrupt_during_the_renames_waits_until_the_run_is_whole",
         "tests/test_hostile.py::test_a_signal_during_the_import_is_exit_130",
         "tests/test_hostile.py::test_a_signal_while_the_mission_is_parsed_is_exit_130"]  # fmt: skip


@pytest.mark.slow
def test_flaky_signal_tests_pass_with_sigint_ignored(tmp_path):
    """The flake of item 10, made deterministic: a job started with ``&`` by a
    non-interactive shell (CI steps, the battery's runner) inherits SIGINT ignored; auvpf
    keeps an ignored SIGINT ignored (by design), so these tests' SIGINT does nothing."""

    def ignore() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)

    res = subprocess.run([PY, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-o", "addopts=", *FLAKY],
                         cwd=ROOT, capture_output=True, text=True, timeout=600, preexec_fn=ignore)  # fmt: skip
    assert res.returncode == 0, res.stdout[-3000:]
