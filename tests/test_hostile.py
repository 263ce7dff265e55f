"""Hostile input and faults (issue 11): non-regular and oversized input files, limits
enforced while YAML is parsed, one run per output folder (the lock), commits that roll
back, leftovers of killed runs, OS errors, signals at each stage, numpy warnings, and
missions that would fail at t = 0 or whose messages were wrong.

Slow cases (50 MB files, memory caps) are in benchmarks/bench_hostile.py."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from auvpf import batch as B, folders
from auvpf.cli.app import main
from auvpf.config import MAX_FILE_BYTES, ConfigError, load_mission, read_yaml, yamlfile
from auvpf.config.yamlfile import _LineLoader
from helpers import HELIX, ROOT
from mission_files import helix_text, line_of, write_mission

COMPILING = "auvpf: compiling the simulation core, about "  # the cold-cache notice (cli.run)

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX files, locks and signals")

LONG = "x" * 300  # a path component longer than NAME_MAX (255): OSError 36


def cli(*args: str, cwd: Path | None = None):
    """``auvpf ARGS`` in this process: (exit code, stdout, stderr)."""
    runner = CliRunner(mix_stderr=False) if "mix_stderr" in CliRunner.__init__.__code__.co_varnames else CliRunner()
    old = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        res = runner.invoke(main, list(args))
    finally:
        os.chdir(old)
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    return res.exit_code, res.stdout, res.stderr


def program(args: list[str], cwd: Path, patch: str = "", **kw) -> subprocess.Popen:
    """``python -m auvpf ARGS`` in ``cwd``, with the Python code ``patch`` run after auvpf's
    modules are imported and before the command starts (to stop it at a given stage)."""
    code = textwrap.dedent(f"""
        import sys
        sys.argv = ["auvpf", *{args!r}]
        {patch.strip() or "pass"}
        from auvpf.__main__ import main
        main()
    """)
    return subprocess.Popen([sys.executable, "-c", code] if patch else [sys.executable, "-m", "auvpf", *args],
                            cwd=cwd, stdout=kw.pop("stdout", subprocess.PIPE), stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint, **kw)  # fmt: skip


def _default_sigint() -> None:
    """SIGINT at its default in the child: auvpf keeps a SIGINT that its parent ignores
    ignored (a background job's), and pytest started with '&' by a script or a CI step
    inherits it ignored; a test that sends SIGINT must not depend on that (issue 25)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def short_mission(folder: Path, name: str = "m.yaml", duration: float = 2.0) -> Path:
    return write_mission(folder, helix_text(duration, step=0.0005), name)


def snapshot(folder: Path) -> dict[str, bytes | None]:
    """Every entry of ``folder``: its bytes, None for a folder."""
    return {p.name: (None if p.is_dir() else p.read_bytes()) for p in sorted(folder.iterdir())}


# --------------------------------------------------------------------------- non-regular files, size limits
@pytest.mark.parametrize("path,what", [("/dev/zero", "a character device"), ("/dev/null", "a character device")])
def test_devices_are_refused_for_every_input(tmp_path, path, what):
    expect = f"{path}: is {what}, not a regular file"
    code, _, err = cli("run", path, "-o", str(tmp_path / "o"))
    assert code == 2 and err.startswith(expect) and err.count("\n") == 1, err
    code, _, err = cli("waypoints", "--points", path, "-o", str(tmp_path / "o"))
    assert code == 2 and err == f"{expect} (expected a waypoints file)\n", err
    suite = tmp_path / "s.yaml"
    suite.write_text(f"scenarios:\n  - name: a\n    mission: {path}\n")
    with pytest.raises(ConfigError) as exc:
        B.load_suite(suite)
    assert exc.value.messages == [f"{expect} (expected a mission file)"]
    text = helix_text().replace(f"{(ROOT / 'configs' / 'gains').as_posix()}/section-13.7.yaml", path)
    code, _, err = cli("validate", str(write_mission(tmp_path, text)))
    assert code == 2 and f"gains: not a file: {path} (expected a gains file)" in err, err
    assert not (tmp_path / "o").exists()


def test_a_fifo_without_a_writer_is_refused_at_once(tmp_path):
    fifo = tmp_path / "m.yaml"
    os.mkfifo(fifo)
    proc = program(["validate", str(fifo)], tmp_path)
    try:
        _, err = proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail("auvpf validate blocked on a FIFO without a writer")
    assert proc.returncode == 2
    assert err == f"{fifo}: is a named pipe (FIFO), not a regular file (expected a mission, vehicle or gains file)\n"


def test_a_folder_and_an_oversized_file_are_refused_before_reading(tmp_path):
    code, _, err = cli("validate", str(tmp_path))
    assert code == 2 and err == f"{tmp_path}: is a directory (expected a mission, vehicle or gains file)\n"
    big = tmp_path / "big.yaml"
    with open(big, "wb") as fh:  # sparse: nothing of it needs reading to refuse it
        fh.truncate(MAX_FILE_BYTES + 1)
    code, _, err = cli("validate", str(big))
    assert code == 2
    assert err == (f"{big}: is {MAX_FILE_BYTES + 1} bytes (expected a mission, vehicle or gains file of "
                   f"at most {MAX_FILE_BYTES} bytes, 4 MiB)\n")  # fmt: skip


def test_a_file_of_exactly_the_limit_is_read(tmp_path):
    text = helix_text()
    path = tmp_path / "m.yaml"
    path.write_text(text + "#" * (MAX_FILE_BYTES - len(text.encode()) - 1) + "\n")
    assert path.stat().st_size == MAX_FILE_BYTES
    assert load_mission(path).name == "helix"


def test_yaml_limits_are_enforced_while_composing(tmp_path, monkeypatch):
    """The node count is checked as each node is composed: nothing is constructed when
    the limit is passed (the constructor is never called)."""
    monkeypatch.setattr(yamlfile, "MAX_YAML_NODES", 50)
    monkeypatch.setattr(_LineLoader, "construct_document",
                        lambda self, node: pytest.fail("constructed a document beyond the limit"))  # fmt: skip
    path = tmp_path / "pts.yaml"
    path.write_text("".join(f"- [{i}, 0, 0]\n" for i in range(20)))  # 81 values, the 51st: line 13, column 4
    with pytest.raises(ConfigError) as exc:
        read_yaml(path, "mission")
    assert exc.value.messages == [f"{path}: more than 50 values (expected a smaller file) (line 13, column 4)"]
    code, _, err = cli("waypoints", "--points", str(path), "-o", str(tmp_path / "o"))
    assert code == 2 and err == exc.value.messages[0] + "\n", err


def test_alias_bomb_deep_nesting_and_long_values_are_refused_fast(tmp_path):
    levels = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    levels += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 9)]  # a5: 1111111 values
    cases = {
        "bomb.yaml": (
            "\n".join(levels) + "\n",
            "more than 1000000 values once YAML aliases are expanded (expected a plainer file) (line 6, column 5)",
        ),  # fmt: skip
        "deep.yaml": (
            "k: " + "[" * 150 + "]" * 150 + "\n",
            "nested more than 100 levels deep (expected a plainer file) (line 1, column 103)",
        ),  # fmt: skip
        "long.yaml": (
            "name: " + "1" * 5000 + "\n",
            "a value of 5000 characters (expected at most 4096) (line 1, column 7)",
        ),  # fmt: skip
    }
    for name, (text, message) in cases.items():
        path = tmp_path / name
        path.write_text(text)
        start = time.perf_counter()
        code, _, err = cli("validate", str(path))
        assert code == 2 and err == f"{path}: {message}\n", err
        assert time.perf_counter() - start < 5.0


def test_a_binary_points_file_is_named(tmp_path):
    pts = tmp_path / "pts.csv"
    pts.write_bytes(b"x,y,z\n\x89PNG\r\n\x1a\n\xff\xfe")
    code, _, err = cli("waypoints", "--points", str(pts), "-o", str(tmp_path / "o"))
    assert code == 2
    assert err == f"{pts}: not UTF-8 text: invalid start byte at byte 6 (expected a CSV waypoints file)\n"


def test_control_characters_are_escaped_in_messages(tmp_path):
    text = helix_text().replace("name: helix", 'name: "he\\x07lix"')
    text = text.replace(f"vehicle: {(ROOT / 'configs').as_posix()}/vehicles/stand-in.yaml",
                        'vehicle: "veh\\0icle\\e[31m.yaml"')  # fmt: skip
    path = write_mission(tmp_path, text)
    vehicle_line = line_of(text, "veh\\0icle")
    code, _, err = cli("validate", str(path))
    assert code == 2
    assert err.splitlines() == [
        f"{path}: vehicle: file not found: {tmp_path}/veh\\x00icle\\x1b[31m.yaml (expected an existing vehicle "
        f"file or a shipped vehicle's name: lauv, remus100-fossen, "
        f"remus100, stand-in; a relative path is from the folder of the file "
        f"that names it, {tmp_path}) (line {vehicle_line})",
        f"{path}: name: must contain only letters, digits, '_', '.' and '-' (got 'he\\x07lix') (line 2)",
    ]
    assert "\x00" not in err and "\x1b" not in err and "\x07" not in err


# --------------------------------------------------------------------------- the output folder
def test_a_folder_in_use_is_refused_with_the_holders_pid(tmp_path):
    mission = short_mission(tmp_path)
    out = tmp_path / "out"
    with folders.claim(out):
        code, _, err = cli("run", str(mission), "-o", str(out), "--no-plots", "-q")
        assert code == 2 and err == f"auvpf: output folder {out} is in use by another run (pid {os.getpid()})\n"
        suite = tmp_path / "s.yaml"
        suite.write_text(f"scenarios:\n  - name: a\n    mission: {mission}\n")
        code, _, err = cli("batch", str(suite), "-o", str(out), "-q", "--no-plots")
        assert code == 2 and err == f"auvpf: output folder {out} is in use by another run (pid {os.getpid()})\n"
        assert sorted(os.listdir(out)) == [folders.LOCK_FILE]
    assert not out.exists(), "a folder made only for the lock is removed with it"


def test_the_lock_dies_with_its_process_and_the_next_run_clears_its_leftovers(tmp_path):
    out = tmp_path / "out"
    holder = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import sys, time
        from auvpf import folders
        with folders.claim({str(out)!r}):
            open({str(out / ".trajectory.csv.12345.0123abcd.tmp")!r}, "w").write("half a file")
            print("locked", flush=True)
            time.sleep(60)
    """)], stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert holder.stdout.readline() == "locked\n"
        mission = short_mission(tmp_path)
        code, _, err = cli("run", str(mission), "-o", str(out), "--no-plots", "-q")
        assert code == 2 and f"is in use by another run (pid {holder.pid})" in err
    finally:
        holder.kill()
        holder.wait()
    code, _, err = cli("run", str(mission), "-o", str(out), "--no-plots", "-q")
    assert code == 0, err
    assert sorted(os.listdir(out)) == ["estimates.csv", "resolved.yaml", "summary.json", "trajectory.csv"]


def test_a_failed_rename_leaves_the_folder_as_it_was(tmp_path):
    out = tmp_path / "out"
    assert cli("run", str(short_mission(tmp_path)), "-o", str(out), "-q")[0] == 0
    (out / "errors.png").unlink()
    (out / "errors.png").mkdir()
    before = snapshot(out)
    other = short_mission(tmp_path, "other.yaml", duration=3.0)
    code, _, err = cli("run", str(other), "-o", str(out), "-q", "--force")
    assert code == 1 and err == f"auvpf: {out}: cannot write the outputs ({out}/errors.png): Is a directory\n"
    assert snapshot(out) == before


def fail_replace(monkeypatch, n: int, exc: BaseException) -> list:
    """Make the n-th os.replace of auvpf.folders raise ``exc``; the list of every call's target."""
    real, calls = os.replace, []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == n:
            raise exc
        return real(src, dst)

    monkeypatch.setattr(folders.os, "replace", replace)
    return calls


def test_a_rename_failing_midway_is_rolled_back(tmp_path, monkeypatch):
    out = tmp_path / "out"
    assert cli("run", str(short_mission(tmp_path)), "-o", str(out), "-q", "--no-plots")[0] == 0
    before = snapshot(out)
    calls = fail_replace(monkeypatch, 4, OSError(28, "No space left on device"))  # after the journal and two files
    code, _, err = cli("run", str(short_mission(tmp_path, "b.yaml", 3.0)), "-o", str(out), "-q", "--force")
    assert code == 1 and err.endswith("cannot write the outputs: No space left on device\n"), err
    assert len(calls) > 4, "the old files were put back with os.replace"
    assert snapshot(out) == before


def test_a_commit_cut_short_by_a_kill_is_rolled_back_by_the_next_claim(tmp_path, monkeypatch):
    """SIGKILL in the middle of the renames: emulated by a commit whose rollback never runs."""
    out = tmp_path / "out"
    assert cli("run", str(short_mission(tmp_path)), "-o", str(out), "-q", "--no-plots")[0] == 0
    before = snapshot(out)
    fail_replace(monkeypatch, 6, KeyboardInterrupt())  # after the journal, three data files and path_3d.png
    monkeypatch.setattr(folders, "_roll_back", lambda *a: None)
    code, _, _ = cli("run", str(short_mission(tmp_path, "b.yaml", 3.0)), "-o", str(out), "-q", "--force")
    assert code == 130
    monkeypatch.undo()
    left = snapshot(out)
    assert folders.JOURNAL_FILE in left and any(n.endswith(".old") for n in left), sorted(left)
    assert (out / "path_3d.png").exists(), "a new figure of the cut commit, which the old run did not have"
    with folders.claim(out):
        pass
    assert snapshot(out) == before


def test_batch_clears_a_killed_batchs_temporary_files(tmp_path):
    mission = short_mission(tmp_path)
    suite = tmp_path / "s.yaml"
    suite.write_text(f"scenarios:\n  - name: a\n    mission: {mission}\n")
    out = tmp_path / "b"
    (out / "plots").mkdir(parents=True)
    for stale in (out / ".results.csv.4242.00c0ffee.tmp", out / "plots" / ".a-d_e.png.4242.00c0ffee.tmp"):
        stale.write_text("left by a killed batch")
    (out / "notes.txt").write_text("not ours")
    code, _, err = cli("batch", str(suite), "-o", str(out), "-q", "--workers", "1")
    assert code == 0, err
    assert sorted(os.listdir(out)) == ["batch.json", "junit.xml", "notes.txt", "plots", "results.csv", "series.jsonl"]
    assert sorted(os.listdir(out / "plots")) == ["a-d_e.png", "a-d_e_max.png"]


# --------------------------------------------------------------------------- OS errors
def test_a_name_too_long_is_one_line_and_exit_1(tmp_path):
    mission = short_mission(tmp_path)
    pts = tmp_path / "p.csv"
    pts.write_text("x,y,z\n0,0,0\n40,0,5\n")
    suite = tmp_path / "s.yaml"
    suite.write_text(f"scenarios:\n  - name: a\n    mission: {mission}\n")
    for args in (["run", str(mission)], ["waypoints", "--points", str(pts)],
                 ["park", "--target", "20", "0", "0", "--heading", "0"], ["batch", str(suite)]):  # fmt: skip
        code, out, err = cli(*args, "-o", f"sub/{LONG}", "-q", cwd=tmp_path)
        assert code == 1, (args, err)
        assert err == f"auvpf: output folder sub/{LONG}: cannot use it: File name too long\n", err
        assert not (tmp_path / "sub").exists()


def test_save_mission_that_cannot_be_written(tmp_path):
    base = ["park", "--target", "20", "0", "0", "--heading", "0", "-o", str(tmp_path / "o"), "-q"]
    code, _, err = cli(*base, "--save-mission", "/proc/auvpf-mission.yaml")
    assert code == 1 and err.startswith("auvpf: --save-mission /proc/auvpf-mission.yaml: cannot write it: "), err
    code, _, err = cli(*base, "--save-mission", "/dev/full")
    assert code == 2
    assert err == "auvpf: --save-mission /dev/full: is not a regular file (expected a new file or a regular file)\n"
    code, _, err = cli(*base, "--save-mission", str(tmp_path / LONG))
    assert code == 1 and err.endswith(": cannot write it: File name too long\n"), err
    assert not (tmp_path / "o").exists()


def test_stdout_on_a_full_disk(tmp_path):
    mission = short_mission(tmp_path)
    with open("/dev/full", "w") as full:
        proc = program(["validate", str(mission)], tmp_path, stdout=full)
        _, err = proc.communicate(timeout=60)
    assert proc.returncode == 1
    assert err == "auvpf: cannot write to standard output: No space left on device\n"


# --------------------------------------------------------------------------- signals
def _one_line(proc: subprocess.Popen, timeout: float = 60) -> str:
    """The one line a signalled run prints, apart from the compile notice that a run on a cold
    numba cache (a fresh install, as in CI) prints before it."""
    out, err = proc.communicate(timeout=timeout)
    assert "Traceback" not in err, err
    lines = [line for line in err.splitlines(keepends=True) if not line.startswith(COMPILING)]
    assert len(lines) == 1, err
    return lines[0]


# holds the import of auvpf.cli until the signal (indented by 8 spaces, as program() places a patch)
_PAUSE_IN_THE_IMPORT = """
        import importlib.abc, os, sys, time
        class _Pause(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name == "auvpf.cli":
                    sys.meta_path.remove(self)
                    open("importing", "w").close()  # the parent sends the signal when it sees this file
                    time.sleep(60.0)  # the signal ends the program here; without it, the test fails
                return None
        sys.meta_path.insert(0, _Pause())
"""


def _until(path: Path, proc: subprocess.Popen, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert proc.poll() is None, f"the program ended before {path.name}: {proc.communicate()[1]}"
        assert time.monotonic() < end, f"no {path.name} within {timeout} s"
        time.sleep(0.01)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_the_import_is_exit_130(tmp_path, sig):
    """The child says when it is in the import of the command line (a file), and waits
    there for the signal: on a loaded machine a signal sent after a fixed delay, or after
    polling /proc, may come after the import, or after the program has ended."""
    proc = program(["run", str(short_mission(tmp_path)), "-o", "out"], tmp_path, _PAUSE_IN_THE_IMPORT)
    _until(tmp_path / "importing", proc)  # auvpf.__main__'s handlers are set; auvpf.cli is being imported
    proc.send_signal(sig)
    assert _one_line(proc) == "auvpf: interrupted\n"
    assert proc.returncode == 130
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_while_the_mission_is_parsed_is_exit_130(tmp_path, sig):
    patch = f"""
        import os
        from auvpf.config import yamlfile as config
        parse = config.parse_yaml
        def interrupted(*a):
            os.kill(os.getpid(), {int(sig)})
            return parse(*a)
        config.parse_yaml = interrupted
    """
    proc = program(["run", str(short_mission(tmp_path)), "-o", "out"], tmp_path, patch)
    assert _one_line(proc) == "auvpf: interrupted\n"
    assert proc.returncode == 130
    assert not (tmp_path / "out").exists()


def test_sigterm_just_after_the_commit_is_exit_130_with_complete_outputs(tmp_path):
    patch = """
        import os, signal
        from auvpf.cli import common as cli
        line = cli.summary_line
        def killed_first(*a, **k):  # called once the outputs are in place
            os.kill(os.getpid(), signal.SIGTERM)
            return line(*a, **k)
        cli.summary_line = killed_first
    """
    proc = program(["run", str(short_mission(tmp_path)), "-o", "out", "--no-plots"], tmp_path, patch)
    assert _one_line(proc) == "auvpf: helix: interrupted after writing the outputs: they are complete in out\n"
    assert proc.returncode == 130
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["status"] == "ok"
    assert sorted(os.listdir(tmp_path / "out")) == ["estimates.csv", "resolved.yaml", "summary.json", "trajectory.csv"]


def test_numpy_runtime_warnings_never_reach_stderr(tmp_path):
    patch = """
        import numpy as np
        from auvpf.cli import files as cli
        load = cli.load_file
        def noisy(*a):  # log(0) and an overflow: two RuntimeWarnings
            np.log(np.zeros(1)), np.float64(1e308) * 10
            return load(*a)
        cli.load_file = noisy
    """
    proc = program(["validate", str(short_mission(tmp_path))], tmp_path, patch)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0 and out.endswith(": OK (mission)\n") and err == "", err


def test_a_deleted_current_folder_is_named(tmp_path):
    proc = subprocess.run(["sh", "-c", f'mkdir gone && cd gone && rmdir ../gone && exec "{sys.executable}" -m auvpf '
                           "validate m.yaml"], cwd=tmp_path, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr == "auvpf: the current folder was deleted (expected to be run from an existing folder)\n"


# --------------------------------------------------------------------------- silently wrong
def test_a_start_that_would_fail_at_t0_is_refused_by_validate_and_check(tmp_path):
    text = helix_text()
    on_path = text.replace("  position: [-145.0, -15.0, -5.0]", "  position: [-90.0, 0.0, 0.0]")  # p_d(0), s: 0
    on_path = write_mission(tmp_path, on_path, "on-path.yaml")
    steep = write_mission(tmp_path, text.replace("  attitude: [0.0, 0.2, 0.5]", "  attitude: [0.0, 1.565, 0.5]"),
                          "steep.yaml")  # fmt: skip
    tail = ("(expected a start inside the region where the controller is defined; auvpf check shows the start "
            "conditions)")  # fmt: skip
    expected = {
        on_path: f"{on_path}: initial.s: the run would stop at t = 0: d_e fell below d_e* = 0.001 m (13.40) {tail} "
        f"(line {line_of(text, '  s: 0.0')})",
        steep: f"{steep}: initial.attitude: the run would stop at t = 0: |theta| came within 0.01 rad of pi/2 "
        f"(J2 singular, 13.2) {tail} (line {line_of(text, '  attitude:')})",
    }
    for path, message in expected.items():
        code, out, err = cli("validate", str(path))
        assert (code, out, err) == (2, "", message + "\n")
        code, out, err = cli("check", str(path))
        assert code == 2 and err == message + "\n" and out.startswith("equation"), err
    assert cli("validate", str(HELIX))[0] == 0


def test_a_minimum_length_says_at_least(tmp_path):
    text = (ROOT / "missions" / "waypoints.yaml").read_text().replace("../configs/", f"{ROOT.as_posix()}/configs/")
    start = text.index("    - [50.0, -10.0, 10.0]")
    text = text[:start] + text[text.index("  radius: 4.0") :]
    path = write_mission(tmp_path, text)
    code, _, err = cli("validate", str(path))
    assert code == 2
    line = line_of(text, "  points:")
    assert err == f"{path}: waypoints.points: must have at least 2 entries (got 1) (line {line})\n"
    code, _, err = cli("validate", str(write_mission(tmp_path, helix_text().replace("[0.0, 0.2, 0.5]", "[0.0, 0.2]"),
                                                     "two.yaml")))  # fmt: skip
    assert "initial.attitude: must have exactly 3 entries (got 2)" in err
