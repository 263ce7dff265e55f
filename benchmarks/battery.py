"""Re-run the hostile battery by category and count what held and what broke (issue 25,
closing note): the tests of tests/test_reliability.py (issue 25: named by category,
``test_<category>_...``), of tests/test_hostile.py and tests/test_hostile_core.py (issue
11, the battery's first round) and of tests/test_interrupt.py, each run as it is today
with ``--runxfail``, so that a break not fixed yet counts as broke, not as expected.

    python benchmarks/battery.py [--slow] [--category yaml,csv,...] [-- PYTEST ARGS]

Categories: yaml (bad YAML and numbers in files), csv (points files), folders (output
folders, files and faults: --save-mission, -o, init, the numba cache, locks, renames,
kills), batch (suites, resume, JUnit, workers, Dask), numerics (interrupts, tolerances,
estimates, guards), cli (exit codes, full stdout, options), flaky (the signal tests with
SIGINT ignored). The first-round tests of issue 11 are sorted into the same categories by
name. ``--slow`` adds the tests marked slow (a Dask cluster, a recompile of the core, ...).
benchmarks/bench_hostile.py (size limits under a memory cap, too slow for the suite) is run
too, as category "limits", unless ``--no-bench``.

Prints one line per category, ``CATEGORY: N held, M broke``, the broken test ids, and a
total; exits 1 if anything broke.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FILES = ["tests/test_reliability.py", "tests/test_hostile.py", "tests/test_hostile_core.py", "tests/test_interrupt.py"]
CATEGORIES = ("yaml", "csv", "folders", "batch", "numerics", "cli", "flaky")

# first-round tests (no category prefix): a keyword of their name -> category
_BY_WORD = [
    (r"yaml|alias|nesting|control_characters|devices|fifo|oversized|limit", "yaml"),
    (r"points_file|binary_points", "csv"),
    (r"batch|scheduler|server|client|workers|resume|scenario_name", "batch"),
    (r"peaks|closest_approach|diverging|runtime_warnings|start_that_would_fail|minimum_length|drawing", "numerics"),
    (r"signal|sigterm|interrupt", "cli"),
    (r"folder|lock|rename|commit|name_too_long|save_mission|stdout|deleted", "folders"),
]


def category(test_name: str) -> str:
    m = re.match(r"test_(yaml|csv|folder|batch|numerics|cli|flaky)_", test_name)
    if m:
        return {"folder": "folders"}.get(m[1], m[1])
    for pattern, cat in _BY_WORD:
        if re.search(pattern, test_name):
            return cat
    return "cli"


def run_pytest(slow: bool, extra: list[str]) -> list[tuple[str, bool]]:
    """(test id, held) of every test of FILES."""
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "junit.xml"
        args = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--runxfail", f"--junitxml={report}",
                "-W", "ignore::pytest.PytestUnknownMarkWarning", *FILES, *extra]  # fmt: skip
        if not slow:
            args += ["-m", "not slow"]
        subprocess.run(args, cwd=ROOT, check=False, stdout=subprocess.DEVNULL)
        out = []
        for case in ET.parse(report).getroot().iter("testcase"):
            if case.find("skipped") is not None:
                continue
            held = case.find("failure") is None and case.find("error") is None
            out.append((f"{case.get('classname')}::{case.get('name')}", held))
        return out


def run_bench() -> list[tuple[str, bool]]:
    script = Path(sys.executable).with_name("auvpf")  # the auvpf of this interpreter, not the one on PATH
    extra = ["--auvpf", str(script)] if script.exists() else []
    res = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_hostile.py"), *extra], cwd=ROOT,
                         check=False, capture_output=True, text=True)  # fmt: skip
    line = re.compile(r"^(.*?)\s+([\d.]+)\s+(\d+)\s+(-?\d+)\s{2}(.*)$")
    rows = [m for m in (line.match(ln) for ln in res.stdout.splitlines()) if m]
    if not rows or res.returncode != 0:
        print(res.stdout[-2000:], res.stderr[-2000:], sep="\n")
    if not rows:
        return [("benchmarks/bench_hostile.py", False)]
    # a case holds with exit code 2 and one line (bench_hostile's own verdict, exit 1 if one does not)
    return [(f"benchmarks/bench_hostile.py::{m[1].strip()}", m[4] == "2" and res.returncode == 0) for m in rows]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--slow", action="store_true", help="also the tests marked slow")
    ap.add_argument("--no-bench", action="store_true", help="without benchmarks/bench_hostile.py")
    ap.add_argument("--category", default=None, help="comma-separated categories (default: all)")
    ap.add_argument("pytest_args", nargs="*", help="more pytest arguments (after --)")
    a = ap.parse_args()
    wanted = set(a.category.split(",")) if a.category else set(CATEGORIES) | {"limits"}
    results: dict[str, list[tuple[str, bool]]] = defaultdict(list)
    for test_id, held in run_pytest(a.slow, a.pytest_args):
        results[category(test_id.rsplit("::", 1)[-1])].append((test_id, held))
    if not a.no_bench and "limits" in wanted:
        results["limits"] = run_bench()
    total_held = total_broke = 0
    for cat in (*CATEGORIES, "limits"):
        if cat not in wanted or cat not in results:
            continue
        held = sum(1 for _, h in results[cat] if h)
        broke = [t for t, h in results[cat] if not h]
        total_held, total_broke = total_held + held, total_broke + len(broke)
        print(f"{cat}: {held} held, {len(broke)} broke")
        for t in broke:
            print(f"  broke: {t}")
    print(f"battery: {total_held + total_broke} cases, {total_held} held, {total_broke} broke")
    return 1 if total_broke else 0


if __name__ == "__main__":
    sys.exit(main())
