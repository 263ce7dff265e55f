"""The tables of the shipped files on the reference pages: each file's name (what a
command takes in place of a path), its file and the first sentence of its comment."""

from __future__ import annotations

from auvpf import shipped

__all__ = ["shipped_table"]


def shipped_table(folder: str) -> str:
    """The Markdown table of the shipped files of ``folder`` (``missions``, ``configs/vehicles``, ...)."""
    kind = next(k for k, f in shipped.KIND_FOLDERS.items() if f == folder)
    rows = ["| name | file | what it is |", "|---|---|---|"]
    for name, rel in shipped.named(kind).items():
        text = shipped.summary_of(rel).replace("|", "\\|")
        rows.append(f"| `{name}` | [{rel}](../{rel}) | {text} |")
    return "\n".join(rows) + "\n"
