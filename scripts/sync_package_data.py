#!/usr/bin/env python3
"""Copy the repository's editable originals configs/, missions/ and suites/ into the
package (auvpf/data/), which is what an installed auvpf reads (auvpf.shipped) and what
`auvpf init` writes. Run it after editing any of those files; tests/test_shipped.py fails,
naming the file, while a packaged copy differs from its original.

    python scripts/sync_package_data.py          # copy, and remove copies without an original
    python scripts/sync_package_data.py --check  # only list the differences (exit 1 if any)
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("configs", "missions", "suites")  # the same as auvpf.shipped.FOLDERS
DATA = ROOT / "auvpf" / "data"


def differences() -> list[tuple[str, Path, Path]]:
    """(what, original, copy) for every packaged file that is missing, differs or has no original."""
    out = []
    for folder in FOLDERS:
        originals = {p.relative_to(ROOT) for p in (ROOT / folder).rglob("*.yaml")}
        copies = {p.relative_to(DATA) for p in (DATA / folder).rglob("*.yaml")}
        for rel in sorted(originals | copies):
            src, dst = ROOT / rel, DATA / rel
            if rel not in copies:
                out.append(("missing", src, dst))
            elif rel not in originals:
                out.append(("no original", src, dst))
            elif src.read_bytes() != dst.read_bytes():
                out.append(("differs", src, dst))
    return out


def main(argv: list[str]) -> int:
    diffs = differences()
    for what, src, dst in diffs:
        print(f"{dst.relative_to(ROOT)}: {what} ({src.relative_to(ROOT)})")
    if "--check" in argv:
        return 1 if diffs else 0
    for what, src, dst in diffs:
        if what == "no original":
            dst.unlink()
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
