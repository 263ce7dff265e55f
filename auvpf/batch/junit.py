"""The JUnit XML report of a batch: one testcase per scenario."""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from pathlib import Path

from auvpf.batch.verdicts import ScenarioVerdict
from auvpf.folders import write_atomic

__all__ = ["JUNIT_FILE", "write_junit"]

JUNIT_FILE = "junit.xml"


INCOMPLETE_TESTCASE = "(batch incomplete)"
"""The name of the one testcase of the JUnit file of a batch that has not finished."""


def junit_incomplete(suite_name: str, done: int, total: int, interrupted: bool) -> bytes:
    """The JUnit XML of a batch that is running or was stopped: one testcase, an error
    that says so, so that a reader of the folder never sees a pass (or an older verdict).
    Written when a batch starts (a kill leaves it) and when it is interrupted."""
    how = "interrupted" if interrupted else "running, or killed"
    text = (f"batch incomplete ({how}): {done} of {total} run(s) finished; complete it with "
            "auvpf batch --resume, or start it again with --force")  # fmt: skip
    counts = {"tests": "1", "failures": "0", "errors": "1"}
    root = ET.Element("testsuites", name=suite_name, **counts, time="0.000")
    ts = ET.SubElement(root, "testsuite", name=suite_name, **counts, skipped="0", time="0.000")
    tc = ET.SubElement(ts, "testcase", classname="auvpf.batch", name=INCOMPLETE_TESTCASE, time="0.000")
    ET.SubElement(tc, "error", message=text, type="BatchIncomplete").text = text
    ET.indent(root)
    buf = io.BytesIO()
    ET.ElementTree(root).write(buf, encoding="utf-8", xml_declaration=True)
    return buf.getvalue() + b"\n"


def write_junit(path: Path, suite_name: str, verdicts: list[ScenarioVerdict], time_s: float) -> None:
    """JUnit XML: one testcase per scenario (see the docstring of :mod:`auvpf.batch`)."""
    n_fail = sum(1 for v in verdicts if v.failures and not v.errors)
    n_err = sum(1 for v in verdicts if v.errors)
    counts = {"tests": str(len(verdicts)), "failures": str(n_fail), "errors": str(n_err)}
    root = ET.Element("testsuites", name=suite_name, **counts, time=f"{time_s:.3f}")
    ts = ET.SubElement(root, "testsuite", name=suite_name, **counts, skipped="0", time=f"{time_s:.3f}")
    for v in verdicts:
        tc = ET.SubElement(ts, "testcase", classname="auvpf.batch", name=v.name, time=f"{v.time_s:.3f}")
        if v.errors:
            el = ET.SubElement(tc, "error", message=v.errors[0], type="RunError")
            el.text = "\n".join(v.errors + v.failures)
        elif v.failures:
            el = ET.SubElement(tc, "failure", message=v.failures[0], type="ExpectationFailed")
            el.text = "\n".join(v.failures)
        ET.SubElement(tc, "system-out").text = "\n".join(v.lines())
    ET.indent(root)
    buf = io.BytesIO()
    ET.ElementTree(root).write(buf, encoding="utf-8", xml_declaration=True)
    write_atomic(path, buf.getvalue() + b"\n")
