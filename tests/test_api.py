"""The Python API (auvpf.api, docs/api.md): the worked example of docs/api.md runs as
written, and a Result holds what auvpf run writes."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import auvpf
from auvpf.config import ConfigError
from helpers import ROOT


def _blocks(page: str) -> list[str]:
    text = (ROOT / "docs" / page).read_text(encoding="utf-8")
    worked = text.split("## A worked example", 1)[1]
    return re.findall(r"```python\n(.*?)```", worked, flags=re.S)


def test_the_worked_example_of_docs_api_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    blocks = _blocks("api.md")
    assert len(blocks) == 5
    for block in blocks:
        exec(compile(block, "docs/api.md", "exec"), scope)
    r = scope["r"]
    assert r.status == "ok" and r["t"][-1] == pytest.approx(30.0)
    assert set(scope["worst"]) == {0.0, 0.1, 0.2} and all(v < 1.0 for v in scope["worst"].values())
    assert (tmp_path / "runs" / "park-remus" / "summary.json").is_file()
    assert (tmp_path / "helix-horizontal.png").stat().st_size > 0
    assert scope["outcome"].passed
    assert (tmp_path / "runs" / "mine" / "results.csv").is_file()


def test_a_result_holds_what_auvpf_run_writes(tmp_path):
    r = auvpf.run_mission("helix", duration=2.0, controller="alos_pid", output=tmp_path / "out")
    assert r.mission.controller == "alos_pid" and r.resolved["controller"] == "alos_pid"
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == r.summary
    csv = np.loadtxt(tmp_path / "out" / "trajectory.csv", delimiter=",", skiprows=1, usecols=(0, 1, 2))
    np.testing.assert_allclose(csv, np.column_stack([r["t"], r["x"], r["y"]]), rtol=1e-9)
    assert r.columns == tuple(r.raw.columns) and r["t"] is not None
    with pytest.raises(KeyError, match="not a column"):
        r["nope"]
    with pytest.raises(KeyError, match="not a figure"):
        r.plot("nope")


def test_bad_input_is_a_config_error_naming_the_argument():
    with pytest.raises(ConfigError) as info:
        auvpf.run_mission("helix", duration=-1.0)
    assert info.value.messages == ["duration: must be > 0 (got -1.0)"]
    with pytest.raises(ConfigError) as info:
        auvpf.load_mission({"name": "x"})
    assert any("kind: missing required field" in m for m in info.value.messages)
