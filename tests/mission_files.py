"""Mission files for the config and CLI tests: the shipped helix mission as text, made
loadable from any folder, and the line numbers that error messages must point at."""

from __future__ import annotations

import re
from pathlib import Path

from helpers import HELIX, ROOT

__all__ = ["CONFIGS", "GAINS", "VEHICLE", "helix_text", "line_of", "write_mission"]

CONFIGS = ROOT / "configs"
VEHICLE = CONFIGS / "vehicles" / "stand-in.yaml"
GAINS = CONFIGS / "gains" / "section-13.7.yaml"


def helix_text(duration: float | None = None, step: float | None = None) -> str:
    """missions/helix.yaml with absolute paths to configs/, optionally a new duration (s)
    and, with ``step`` (s), fixed-step RK4 instead of its adaptive bs3."""
    text = HELIX.read_text(encoding="utf-8").replace("../configs/", f"{CONFIGS.as_posix()}/")
    if step is not None:
        text, n = re.subn(r"(?m)^  method: bs3\n(  (rtol|atol): .*\n)*", f"  step: {step!r}\n", text)
        assert n == 1, "missions/helix.yaml should have one 'method: bs3' block"
    if duration is not None:
        text, n = re.subn(r"(?m)^(\s+duration:\s*)[^\s#]+", rf"\g<1>{duration!r}", text)
        assert n == 1, "missions/helix.yaml should have exactly one simulation.duration line"
    return text


def line_of(text: str, fragment: str) -> int:
    """1-based number of the only line of ``text`` that contains ``fragment``."""
    hits = [i for i, line in enumerate(text.splitlines(), 1) if fragment in line]
    assert len(hits) == 1, f"{fragment!r} should occur on exactly one line, found {hits}"
    return hits[0]


def write_mission(folder: Path, text: str, name: str = "m.yaml") -> Path:
    """Write ``text`` as ``folder/name`` and return its path."""
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path
