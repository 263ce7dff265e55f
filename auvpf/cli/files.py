"""``auvpf validate``, ``auvpf schema`` and ``auvpf init``: check files, print their JSON
Schema, write the shipped examples."""

from __future__ import annotations

import json
import os
from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.build import _start_problems
from auvpf.cli.common import InputError, RunFailed, compile_notice, file_kind_of
from auvpf.config import (
    ConfigError,
    gains_schema,
    load_file,
    mission_schema,
    radian_warnings,
    vehicle_schema,
)

__all__ = ["SCHEMA_KINDS", "validate", "schema", "list_", "init"]


def _points_kind(file: Path) -> str | None:
    """'points' when ``file`` holds waypoints (a CSV file with the header x,y,z, or a YAML
    list), as auvpf waypoints tells them apart; None otherwise (or when it cannot be read:
    the loader says why)."""
    from auvpf.config import read_text_file
    from auvpf.run.missions import points_file_kind

    try:
        return "points" if points_file_kind(read_text_file(file, "mission")) in ("csv", "yaml") else None
    except ConfigError:
        return None


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.pass_context
def validate(ctx: click.Context, files: tuple[Path, ...]) -> None:
    """Check mission, vehicle, gains, suite and points FILES without running them: print
    'FILE: OK (kind)', or every problem of every file on stderr (exit code 2).

    A file with a 'kind' key is a mission; otherwise one with 'scenarios' is a suite
    (its missions and expectations are checked as auvpf batch does, which runs each
    mission kind for one output step), one with 'm11' a vehicle and one with 'k1' gains;
    a CSV file with the header x,y,z or a YAML list of [x, y, z] is a points file for
    auvpf waypoints. A shipped file may be given by its name (auvpf list)."""
    ok = True
    for file in files:
        try:
            kind = _points_kind(file) or file_kind_of(file)
            if kind == "points":
                from auvpf.run.missions import load_points

                try:
                    kind = f"points, {len(load_points(file).points)} waypoints: auvpf waypoints {file}"
                except ValueError as exc:
                    raise ConfigError(str(exc).splitlines()) from None
            elif kind == "suite":
                from auvpf.batch import load_suite

                compile_notice("rk4", "bs3")
                load_suite(file)
            else:
                kind, model = load_file(file)
                if kind == "mission":
                    problems = _start_problems(file, model)
                    if problems:
                        raise ConfigError(problems)
                    for loc, text in radian_warnings(model):  # a warning: the file is still valid
                        click.echo(f"{os.path.normpath(file)}: {'.'.join(map(str, loc))}: {text}", err=True)
        except ConfigError as exc:
            ok = False
            for line in exc.messages:
                click.echo(line, err=True)
        else:
            click.echo(f"{os.path.normpath(file)}: OK ({kind})")
    if not ok:
        ctx.exit(2)


SCHEMA_KINDS = ("mission", "vehicle", "gains", "suite")
"""The kinds of file whose JSON Schema ``auvpf schema`` prints."""


@main.command()
@click.argument("kind", metavar="KIND", type=click.Choice(SCHEMA_KINDS))
def schema(kind: str) -> None:
    """Print the JSON Schema of a KIND file (mission, vehicle, gains or suite): every key
    with its type, bounds, default, description and unit ("unit"). The same keys, as
    tables: docs/missions.md, docs/vehicles.md, docs/gains.md, docs/suites.md."""
    if kind == "suite":
        from auvpf.batch import suite_schema

        out = suite_schema()
    else:
        out = {"mission": mission_schema, "vehicle": vehicle_schema, "gains": gains_schema}[kind]()
    click.echo(json.dumps(out, indent=2))


_LIST_TITLES = {"mission": "missions", "vehicle": "vehicles", "gains": "gains", "suite": "suites"}


@main.command("list")
@click.argument("kind", metavar="[KIND]", required=False, type=click.Choice(SCHEMA_KINDS))
def list_(kind: str | None) -> None:
    """List the files shipped with auvpf (of KIND: mission, vehicle, gains or suite; all
    without it): each one's name, its file and what it is. A name is taken wherever a file
    of its kind is: auvpf run helix, --vehicle remus100, vehicle: remus100 in a mission,
    auvpf batch ci. auvpf init DIR writes them all into DIR."""
    from auvpf import shipped

    kinds = (kind,) if kind else SCHEMA_KINDS
    for i, k in enumerate(kinds):
        files = shipped.named(k)
        width = max(map(len, files), default=0)
        click.echo(("\n" if i else "") + f"{_LIST_TITLES[k]} ({shipped.KIND_FOLDERS[k]}/):")
        for name, rel in files.items():
            click.echo(f"  {name:<{width}}  {shipped.summary_of(rel)}")


# --------------------------------------------------------------------------- init
@main.command()
@click.argument("folder", type=click.Path(file_okay=False, path_type=Path))
@click.option("--force", is_flag=True, help="Overwrite the files of the same names already in FOLDER.")
def init(folder: Path, force: bool) -> None:
    """Write the example missions (missions/), the vehicle and gains files they use
    (configs/) and the scenario suites (suites/) into FOLDER, so that
    'auvpf run FOLDER/missions/helix.yaml' works from any folder. Files already there are
    refused (exit code 2) unless --force."""
    from auvpf import shipped

    try:  # a FOLDER that is a file is refused by click (file_okay=False)
        written, refused = shipped.write_examples(folder, force=force)
    except OSError as exc:
        raise RunFailed(f"{folder}: cannot write the examples: {exc.strerror or exc}") from None
    if refused:
        shown = ", ".join(refused[:3]) + (f" and {len(refused) - 3} more" if len(refused) > 3 else "")
        raise InputError([f"auvpf: {folder} already holds {shown} (use --force to overwrite them, or another "
                          "folder); nothing written"])  # fmt: skip
    counts = {f: sum(1 for r in written if r.startswith(f + "/")) for f in shipped.FOLDERS}
    parts = ", ".join(f"{f}/ ({n} files)" for f, n in counts.items())
    click.echo(f"{os.path.normpath(folder)}: wrote {parts}; run one with: auvpf run "
               f"{os.path.normpath(folder / 'missions' / 'helix.yaml')}")  # fmt: skip
