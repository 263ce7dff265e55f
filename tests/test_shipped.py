"""The files shipped with the package (auvpf.shipped) and ``auvpf init`` (issues 9, 19):
one copy, carried whole by the wheel, resolvable inside the package, the
defaults of park and waypoints, and written out by init so that a mission runs from any
folder."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest
from click.testing import CliRunner

from auvpf import shipped
from auvpf.batch import load_suite
from auvpf.cli.app import main
from auvpf.config import DEFAULT_CONTROLLER, load_mission
from auvpf.controllers import CONTROLLERS
from helpers import ROOT

DEFAULTS = {"vehicle": shipped.DEFAULT_VEHICLE, "gains": CONTROLLERS[DEFAULT_CONTROLLER].default_gains}
"""The files that park and waypoints use without --vehicle, --gains."""


def runner() -> CliRunner:
    if "mix_stderr" in inspect.signature(CliRunner.__init__).parameters:
        return CliRunner(mix_stderr=False)
    return CliRunner()


def originals() -> list[str]:
    return sorted(p.relative_to(ROOT).as_posix() for f in shipped.FOLDERS for p in (ROOT / f).rglob("*.yaml"))


def test_a_checkout_reads_the_repository_folders_themselves():
    """One copy of the data: the sources of this checkout read configs/, missions/ and
    suites/ at the top of the repository, and nothing else holds a copy."""
    assert shipped.data_root() == ROOT, "the tests run on this checkout's package"
    assert shipped.shipped_files() == originals() and originals()
    assert not (ROOT / "auvpf" / "data").exists(), "auvpf/data/ would be a second copy of the shipped files"


@pytest.mark.slow
def test_the_wheel_carries_every_module_and_shipped_file(tmp_path):
    """``pip wheel`` of the sources (copied out of the repository, so that the build writes
    nothing into it) holds every module of the package, and every file of configs/,
    missions/ and suites/ as auvpf/data/<same path>, byte for byte, and the installed
    package finds them there."""
    import shutil
    import subprocess
    import sys
    import zipfile

    src = tmp_path / "src"
    src.mkdir()
    for rel in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / rel, src / rel)
    for rel in ("auvpf", *shipped.FOLDERS):
        shutil.copytree(ROOT / rel, src / rel, ignore=shutil.ignore_patterns("__pycache__"))
    res = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                          str(tmp_path / "dist"), str(src)], capture_output=True, text=True, cwd=tmp_path)  # fmt: skip
    assert res.returncode == 0, res.stderr
    (wheel,) = (tmp_path / "dist").glob("auvpf-*.whl")
    with zipfile.ZipFile(wheel) as zf:
        inside = {n[len("auvpf/data/") :]: zf.read(n) for n in zf.namelist() if n.startswith("auvpf/data/")}
        zf.extractall(tmp_path / "site")
    assert sorted(inside) == originals(), f"the wheel lacks {sorted(set(originals()) - set(inside))}"
    with zipfile.ZipFile(wheel) as zf:
        modules = {n for n in zf.namelist() if n.endswith(".py")}
    ours = {p.relative_to(ROOT).as_posix() for p in (ROOT / "auvpf").rglob("*.py")}
    assert modules == ours, f"the wheel lacks {sorted(ours - modules)} (pyproject.toml: [tool.setuptools] packages)"
    for rel in originals():
        assert inside[rel] == (ROOT / rel).read_bytes(), f"auvpf/data/{rel} in the wheel differs from {rel}"
    code = ("from auvpf import shipped; import sys; "
            "print(shipped.data_root().relative_to(sys.argv[1]).as_posix(), len(shipped.shipped_files()))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "site")], capture_output=True, text=True,
                         cwd=tmp_path, env={"PYTHONPATH": str(tmp_path / "site"), "PATH": ""})  # fmt: skip
    assert out.stdout.split() == ["auvpf/data", str(len(originals()))], out.stderr


def test_packaged_missions_and_suites_resolve_inside_the_package():
    """Their relative references (../configs/..., ../missions/...) resolve inside the data root."""
    root = shipped.data_root()
    for rel in shipped.shipped_files():
        if rel.startswith("missions/"):
            m = load_mission(root / rel)
            assert m.vehicle.name and m.gains.k1 > 0
    suite = load_suite(root / "suites" / "ci.yaml")
    assert {Path(sc.spec.mission).name for sc in suite.scenarios} <= {p.name for p in (root / "missions").iterdir()}


def test_default_vehicle_and_gains_are_the_shipped_stand_in_files():
    assert shipped.data_file(DEFAULTS["vehicle"]) == shipped.data_root() / "configs" / "vehicles" / "stand-in.yaml"
    assert shipped.data_file(DEFAULTS["gains"]) == shipped.data_root() / "configs" / "gains" / "stand-in.yaml"


def test_init_writes_every_example_and_the_helix_runs_from_there(tmp_path):
    res = runner().invoke(main, ["init", str(tmp_path / "demo")])
    assert res.exit_code == 0, res.output
    assert res.stdout == (f"{tmp_path / 'demo'}: wrote configs/ (13 files), missions/ (7 files), suites/ (3 files); "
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
    assert res.stderr == (
        f"auvpf: {demo} already holds configs/gains/alos_pid-lauv.yaml, configs/gains/alos_pid-remus100.yaml, "
        "configs/gains/alos_pid.yaml and 20 more (use --force to overwrite them, or another "
        "folder); nothing written\n"
    )
    assert edited.read_text() == "# mine\n"
    res = runner().invoke(main, ["init", str(demo), "--force"])
    assert res.exit_code == 0
    assert edited.read_bytes() == (ROOT / "missions" / "helix.yaml").read_bytes()
    (tmp_path / "file").write_text("")
    res = runner().invoke(main, ["init", str(tmp_path / "file")])
    assert res.exit_code == 2 and f"{tmp_path / 'file'}: is a file, not a folder" in res.output


def test_missing_defaults_are_reported_at_once_naming_their_options(tmp_path, monkeypatch):
    empty = tmp_path / "data"
    empty.mkdir()
    monkeypatch.setattr(shipped, "data_root", lambda: empty)
    res = runner().invoke(main, ["park", "--target", "10", "0", "5", "-o", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert res.stderr.splitlines() == [
        f"--{what}: the default {what} file {empty / DEFAULTS[what]} is missing from this installation of "
        f"auvpf (give --{what} FILE, or reinstall auvpf)"
        for what in ("vehicle", "gains")
    ]
    res = runner().invoke(
        main,
        [
            "park",
            "--target",
            "10",
            "0",
            "5",
            "--vehicle",
            str(ROOT / DEFAULTS["vehicle"]),
            "-o",
            str(tmp_path / "o"),
        ],
    )
    assert res.exit_code == 2 and res.stderr.splitlines()[0].startswith("--gains: the default gains file ")
    assert len(res.stderr.splitlines()) == 1 and not (tmp_path / "o").exists()
