"""README.md and docs/ refer only to files of the repository (issue 9): every relative
link names a file that exists, and its #anchor a heading of that file."""

from __future__ import annotations

import re

from helpers import ROOT

LINK = re.compile(r"\]\(([^)\s]+)\)")


def _anchors(path) -> set[str]:
    """GitHub's anchors of the headings of a Markdown file."""
    out = set()
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            text = line.lstrip("#").strip().lower()
            out.add(re.sub(r"[^\w\- ]", "", text).replace(" ", "-"))
    return out


def test_every_relative_link_of_the_readme_and_docs_exists():
    docs = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    checked = 0
    for doc in docs:
        text = doc.read_text(encoding="utf-8")
        assert "../shared" not in text and "reading-notes trap" not in text, doc
        for target in LINK.findall(text):
            if re.match(r"[a-z]+:", target):
                continue
            file, _, anchor = target.partition("#")
            path = (doc.parent / file).resolve() if file else doc
            assert path.is_relative_to(ROOT) and path.exists(), f"{doc.name}: link to a missing file: {target}"
            if anchor:
                assert anchor in _anchors(path), f"{doc.name}: no heading for #{anchor} in {path.name}"
            checked += 1
    assert checked >= 10
