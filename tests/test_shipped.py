"""The files shipped in the package (auvpf/data/, auvpf.shipped) and ``auvpf init``
(issue 9): identical to the repository's originals, resolvable inside the package, the
defaults of park and waypoints, and written out by init so that a mission runs from any
folder."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
from click.testing import CliRunner

from auvpf import shipped
from auvpf.batch import load_suite
from auvpf.cli import main
from auvpf.config import load_mission
from helpers import ROOT

SYNC = "python scripts/sync_package_data.py"


def runner() -> CliRunner:
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


def originals() -> list[str]:
    return sorted(p.relative_to(ROOT).as_posix() for f in shipped.FOLDERS for p in (ROOT / f).rglob("*.yaml"))


def test_packaged_copies_are_identical_to_the_originals():
    """Each of configs/, missions/, suites/ is shipped as auvpf/data/<same path>; the
    message names the file that differs and the command that copies it."""
    assert shipped.data_root() == ROOT / "auvpf" / "data", "the tests run on this checkout's package"
    ours, theirs = originals(), shipped.shipped_files()
    assert ours, "the repository has its originals"
    assert theirs == ours, (f"packaged files {sorted(set(theirs) ^ set(ours))} differ from the originals in "
                            f"configs/, missions/, suites/: run {SYNC}")  # fmt: skip
    for rel in ours:
        assert (shipped.data_root() / rel).read_bytes() == (ROOT / rel).read_bytes(), (
            f"auvpf/data/{rel} differs from {rel}: run {SYNC}"
        )


def test_pyproject_ships_every_packaged_file():
    """The package-data patterns of pyproject.toml cover every file of auvpf/data/."""
    import fnmatch
    import tomllib

    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["auvpf"]
    for rel in shipped.shipped_files():
        assert any(fnmatch.fnmatch(f"data/{rel}", p) for p in patterns), f"data/{rel} is not in package-data"


def test_packaged_missions_and_suites_resolve_inside_the_package():
    """Their relative references (../configs/..., ../missions/...) point into auvpf/data/."""
    root = shipped.data_root()
    for rel in shipped.shipped_files():
        if rel.startswith("missions/"):
            m = load_mission(root / rel)
            assert m.vehicle.name and m.gains.k1 > 0
    suite = load_suite(root / "suites" / "ci.yaml")
    assert {Path(sc.spec.mission).name for sc in suite.scenarios} <= {p.name for p in (root / "missions").iterdir()}


def test_default_vehicle_and_gains_are_the_shipped_stand_in_files():
    assert shipped.default_file("vehicle") == shipped.data_root() / "configs" / "vehicles" / "stand-in.yaml"
    assert shipped.default_file("gains") == shipped.data_root() / "configs" / "gains" / "stand-in.yaml"


def test_init_writes_every_example_and_the_helix_runs_from_there(tmp_path):
    res = runner().invoke(main, ["init", str(tmp_path / "demo")])
    assert res.exit_code == 0, res.output
    assert res.stdout == (f"{tmp_path / 'demo'}: wrote configs/ (10 files), missions/ (7 files), suites/ (3 files); "
                          f"run one with: auvpf run {tmp_path / 'demo' / 'missions' / 'helix.yaml'}\n")  # fmt: skip
    written = sorted(p.relative_to(tmp_path / "demo").as_posix() for p in (tmp_path / "demo").rglob("*") if p.is_file())
    assert written == originals()
    for rel in written:
        assert (tmp_path / "demo" / rel).read_bytes() == (ROOT / rel).read_bytes()
    m = load_mission(tmp_path / "demo" / "missions" / "parking.yaml")
    short = tmp_path / "demo" / "missions" / "short.yaml"
    short.write_text((tmp_path / "demo" / "missions" / "parking.yaml").read_text().replace(
        f"duration: {m.simulation.duration:g}", "duration: 2"))  # fmt: skip
    res = runner().invoke(main, ["run", str(short), "-o", str(tmp_path / "out"), "--no-plots", "-q"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out" / "summary.json").is_file()


def test_init_refuses_to_overwrite_unless_forced(tmp_path):
    demo = tmp_path / "demo"
    assert runner().invoke(main, ["init", str(demo)]).exit_code == 0
    edited = demo / "missions" / "helix.yaml"
    edited.write_text("# mine\n")
    res = runner().invoke(main, ["init", str(demo)])
    assert res.exit_code == 2 and res.stdout == ""
    assert res.stderr == (f"auvpf: {demo} already holds configs/gains/alos_pid-lauv.yaml, configs/gains/alos_pid-remus100.yaml, "
                          "configs/gains/alos_pid.yaml and 17 more (use --force to overwrite them, or another "
                          "folder); nothing written\n")  # fmt: skip
    assert edited.read_text() == "# mine\n"
    res = runner().invoke(main, ["init", str(demo), "--force"])
    assert res.exit_code == 0
    assert edited.read_bytes() == (ROOT / "missions" / "helix.yaml").read_bytes()
    (tmp_path / "file").write_text("")
    res = runner().invoke(main, ["init", str(tmp_path / "file")])
    assert res.exit_code == 2 and f"Directory '{tmp_path / 'file'}' is a file" in res.output


def test_missing_defaults_are_reported_at_once_naming_their_options(tmp_path, monkeypatch):
    empty = tmp_path / "data"
    empty.mkdir()
    monkeypatch.setattr(shipped, "data_root", lambda: empty)
    res = runner().invoke(main, ["park", "--target", "10", "0", "5", "-o", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert res.stderr.splitlines() == [
        f"--{what}: the default {what} file {empty / shipped.DEFAULTS[what]} is missing from this installation of "
        f"auvpf (give --{what} FILE, or reinstall auvpf)"
        for what in ("vehicle", "gains")
    ]
    res = runner().invoke(main, ["park", "--target", "10", "0", "5", "--vehicle", str(ROOT / shipped.DEFAULTS["vehicle"]),
                                 "-o", str(tmp_path / "o")])  # fmt: skip
    assert res.exit_code == 2 and res.stderr.splitlines()[0].startswith("--gains: the default gains file ")
    assert len(res.stderr.splitlines()) == 1 and not (tmp_path / "o").exists()


@pytest.mark.parametrize("rel", ["missions/helix.yaml", "suites/ci.yaml"])
def test_sync_script_names_a_copy_that_differs(tmp_path, rel):
    """scripts/sync_package_data.py --check lists the packaged copy that differs (on a copy of the tree)."""
    import shutil
    import subprocess
    import sys

    tree = tmp_path / "tree"
    for f in shipped.FOLDERS:
        shutil.copytree(ROOT / f, tree / f)
        shutil.copytree(ROOT / "auvpf" / "data" / f, tree / "auvpf" / "data" / f)
    (tree / "scripts").mkdir()
    shutil.copy(ROOT / "scripts" / "sync_package_data.py", tree / "scripts")
    (tree / rel).write_text((tree / rel).read_text() + "\n# edited\n")
    cmd = [sys.executable, str(tree / "scripts" / "sync_package_data.py")]
    res = subprocess.run([*cmd, "--check"], capture_output=True, text=True, cwd=tmp_path)
    assert (res.returncode, res.stdout) == (1, f"auvpf/data/{rel}: differs ({rel})\n")
    assert subprocess.run(cmd, capture_output=True, cwd=tmp_path).returncode == 0
    assert (tree / "auvpf" / "data" / rel).read_bytes() == (tree / rel).read_bytes()
    assert subprocess.run([*cmd, "--check"], capture_output=True, cwd=tmp_path).returncode == 0
