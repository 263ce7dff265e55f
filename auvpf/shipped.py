"""The files shipped with auvpf: the default vehicles and gains (configs/), the example
missions (missions/) and the suites (suites/).

The repository's configs/, missions/ and suites/ are the only copy. The wheel carries
them as auvpf/data/<folder>/ (the ``package-dir`` mapping of pyproject.toml), laid out
as in the repository, so that the missions' relative references (``vehicle:
../configs/vehicles/stand-in.yaml``) and the suites' (``mission: ../missions/helix.yaml``)
resolve inside the package as they do in the repository. An installed auvpf reads them
with :mod:`importlib.resources`; a source checkout (an editable install, or the sources
on ``PYTHONPATH``) reads the repository's own folders. ``auvpf init DIR`` writes them
into DIR (:func:`write_examples`).
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

__all__ = [
    "FOLDERS", "DEFAULT_VEHICLE", "KIND_FOLDERS", "data_root", "shipped_files", "data_file", "named", "find_named",
    "locate", "locate_any", "names_text", "summary_of", "write_examples",
]  # fmt: skip

FOLDERS = ("configs", "missions", "suites")
"""The shipped folders, as in the repository (and in auvpf/data/ of the wheel)."""

DEFAULT_VEHICLE = "configs/vehicles/stand-in.yaml"
"""The vehicle that ``auvpf park`` and ``auvpf waypoints`` use without --vehicle. Each
controller's default gains are its registry entry's ``default_gains``
(:data:`auvpf.controllers.CONTROLLERS`)."""


KIND_FOLDERS = {"mission": "missions", "vehicle": "configs/vehicles", "gains": "configs/gains", "suite": "suites"}
"""The shipped folder of each kind of file: a shipped file is named by its stem
(``remus100``, ``helix``) wherever a file of its kind is taken (:func:`find_named`)."""


def data_root() -> Path:
    """The folder that holds configs/, missions/ and suites/: auvpf/data/ of an installed
    package (a folder on disk: auvpf is never imported from a zip, since numba caches its
    compiled code beside the sources), else the repository of a source checkout (the
    folder above the package, which holds pyproject.toml)."""
    package = Path(str(resources.files("auvpf")))
    installed = package / "data"
    if installed.is_dir():
        return installed
    checkout = package.parent
    if (checkout / "pyproject.toml").is_file() and all((checkout / f).is_dir() for f in FOLDERS):
        return checkout
    return installed  # neither: the installation lacks its data (default_file says None)


def shipped_files() -> list[str]:
    """The shipped files, as paths relative to :func:`data_root` with '/' separators, sorted."""
    root = data_root()
    out = []
    for folder in FOLDERS:
        base = root / folder
        if base.is_dir():
            out.extend(p.relative_to(root).as_posix() for p in base.rglob("*.yaml") if p.is_file())
    return sorted(out)


def data_file(rel: str) -> Path | None:
    """The shipped file ``rel`` (a path relative to :func:`data_root`, '/' separators),
    or None if the installation lacks it."""
    path = data_root() / rel
    return path if path.is_file() else None


def named(kind: str) -> dict[str, str]:
    """The shipped files of ``kind`` (a key of :data:`KIND_FOLDERS`) by name, the file's
    stem: ``{"remus100": "configs/vehicles/remus100.yaml", ...}``, sorted by name."""
    folder = KIND_FOLDERS[kind] + "/"
    return {
        Path(rel).stem: rel for rel in shipped_files() if rel.startswith(folder) and rel.count("/") == folder.count("/")
    }


def find_named(kind: str, name: str) -> Path | None:
    """The shipped file of ``kind`` named ``name`` (its stem, as ``auvpf list`` shows it;
    ``remus100``), or None when ``name`` is not one (a path, say: no '/' nor '.yaml')."""
    rel = named(kind).get(name)
    return data_root() / rel if rel is not None and "/" not in name and not name.endswith(".yaml") else None


def locate(kind: str, given: str | Path, base: Path | None = None) -> Path:
    """The file a user gives where a file of ``kind`` is taken: the path ``given``
    (relative to ``base`` when given and relative) when it exists, else the shipped file
    of that name (``remus100``, :func:`find_named`), else the path, for the loader to
    report as not found."""
    path = Path(given)
    if base is not None and not path.is_absolute():
        path = base / path
    try:
        if path.exists():
            return path
    except (OSError, ValueError):
        return path
    found = find_named(kind, str(given))
    return found if found is not None else path


def locate_any(given: str | Path, kinds: tuple[str, ...] = ("mission", "vehicle", "gains", "suite")) -> Path:
    """:func:`locate` for a file of any of ``kinds`` (the first shipped one of that name)."""
    for kind in kinds:
        found = locate(kind, given)
        if found.exists():
            return found
    return Path(given)


def names_text(kind: str) -> str:
    """The names of the shipped files of ``kind``, for a message: ``lauv, remus100, stand-in``."""
    return ", ".join(named(kind))


def summary_of(rel: str) -> str:
    """The first sentence of the comment at the top of the shipped file ``rel``: what it is."""
    import re

    lines = []
    for line in (data_root() / rel).read_text(encoding="utf-8").splitlines():
        if not line.startswith("#") or line.strip() == "#":
            break
        lines.append(line.lstrip("#").strip())
    text = " ".join(lines)
    match = re.search(r"[.](\s|$)", text)
    return text[: match.start() + 1] if match else text


def write_examples(folder: Path, force: bool = False) -> tuple[list[str], list[str]]:
    """Write every shipped file into ``folder`` (created if needed) under the same
    relative path: (written, refused). Without ``force`` nothing is written when any of
    them exists already; ``refused`` then lists those (relative paths). Each file is
    written to a temporary name and renamed into place."""
    folder = Path(folder)
    files = shipped_files()
    existing = [rel for rel in files if os.path.lexists(folder / rel)]
    if existing and not force:
        return [], existing
    root = data_root()
    for rel in files:
        target = folder / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        tmp.write_bytes((root / rel).read_bytes())
        os.replace(tmp, target)
    return files, []
