"""The generated reference pages (issue 24): docs/missions.md, vehicles.md, gains.md,
suites.md, cli.md and outputs.md are what ``python -m auvpf.reference`` makes of the code
now; every key of every file has a description, and every numeric one a unit; every
trajectory column and every key of a real summary.json is documented."""

from __future__ import annotations

import pytest

from auvpf.batch import Suite
from auvpf.config import Mission, Vehicle
from auvpf.config.gains import GAINS_MODELS
from auvpf.reference import BEGIN, END, PAGES, main, page_text, stale_pages
from auvpf.reference.schemas import numeric_without_unit, sections
from helpers import ROOT

ROOTS = (Mission, Vehicle, *GAINS_MODELS, Suite)


def test_the_generated_pages_are_up_to_date():
    stale = stale_pages(ROOT / "docs")
    assert not stale, f"stale pages: {', '.join(stale)}: run `python -m auvpf.reference` and commit them"


def test_check_exits_1_on_a_stale_page_and_keeps_the_prose(tmp_path, capsys):
    docs = tmp_path / "docs"
    docs.mkdir()
    for name in PAGES:
        (docs / name).write_text((ROOT / "docs" / name).read_text())
    assert main(["--check", "--docs", str(docs)]) == 0
    page = docs / "gains.md"
    prose, rest = page.read_text().split(BEGIN)
    page.write_text(prose + BEGIN + "\nold\n" + END + "\ntail written by hand\n")
    assert main(["--check", "--docs", str(docs)]) == 1
    assert "stale: gains.md (run: python -m auvpf.reference)" in capsys.readouterr().err
    assert main(["--docs", str(docs)]) == 0
    text = page.read_text()
    assert text.startswith(prose) and text.endswith(END + "\ntail written by hand\n")
    assert main(["--check", "--docs", str(docs)]) == 0


def test_a_new_page_gets_its_title():
    assert page_text("cli.md", None).startswith("# The auvpf command\n\n" + BEGIN)


@pytest.mark.parametrize("root", ROOTS, ids=lambda m: m.__name__)
def test_every_numeric_key_has_a_unit(root):
    """Through auvpf.config.field: 'dimensionless' for a pure number."""
    assert numeric_without_unit(root) == [], "numeric keys without a unit (use auvpf.config.field(unit=...))"


@pytest.mark.parametrize("root", ROOTS, ids=lambda m: m.__name__)
def test_every_key_has_a_description(root):
    missing = [
        f"{sec.paths[0]}.{name}".lstrip(".") + f" ({sec.model.__name__})"
        for sec in sections(root)
        for name, info in sec.model.model_fields.items()
        if not (info.description or "").strip()
    ]
    assert not missing, "keys without Field(description=...)"


def test_the_unit_is_in_the_json_schema():
    from auvpf.config import mission_schema

    props = mission_schema()["$defs"]["Initial"]["properties"]
    assert props["position"]["unit"] == "m" and props["attitude"]["unit"] == "rad"


def test_every_trajectory_column_has_its_unit():
    from auvpf.layout import TRAJECTORY_COLUMNS, TRAJECTORY_UNITS

    assert list(TRAJECTORY_UNITS) == list(TRAJECTORY_COLUMNS)


def _patterns(node, path=""):
    """The dotted paths of a summary, lists as [], inputs as INPUT, guard columns as COLUMN."""
    if isinstance(node, dict):
        for k, v in node.items():
            if path.startswith("saturation") and path.count(".") == 0:
                k = "INPUT"
            if path == "guard" and k not in ("code", "what", "t", "speed", "rate"):
                k = "COLUMN"
            yield from _patterns(v, f"{path}.{k}".lstrip("."))
    elif isinstance(node, list):
        yield from (_patterns(node[0], path + "[]") if node else [path + "[]"])
    else:
        yield path


@pytest.mark.slow
def test_every_key_of_a_real_summary_is_documented():
    """Short runs of every shipped mission (actuators, currents, parking, waypoints)."""
    from auvpf import shipped
    from auvpf.config import load_mission
    from auvpf.report.summary import SUMMARY_KEYS, summarise
    from auvpf.run import simulate

    documented = {k for k, _, _ in SUMMARY_KEYS}
    seen: set[str] = set()
    for rel in shipped.named("mission").values():
        m = load_mission(shipped.data_root() / rel)
        m = m.model_copy(update={"simulation": m.simulation.model_copy(update={"duration": 1.0})})
        seen |= set(_patterns(summarise(simulate.run(m))))
    parents = {k.rsplit(".", 1)[0] for k in documented} | {k.split("[]")[0] for k in documented}
    undocumented = sorted(k for k in seen if k not in documented and k not in parents)
    assert not undocumented, "summary.json keys missing from auvpf.report.summary.SUMMARY_KEYS"
