"""``auvpf validate``, ``auvpf schema`` and ``auvpf init``: check files, print their JSON
Schema, write the shipped examples."""

from __future__ import annotations

import json
import os
from pathlib import Path

import click

from auvpf.cli.app import main
from auvpf.cli.build import _start_problems
from auvpf.cli.common import InputError, PathType, RunFailed, compile_notice, file_kind_of, warn_wall_time
from auvpf.config import (
    ConfigError,
    load_file,
    mission_schema,
    printable,
)

__all__ = ["validate", "schema", "init"]


@main.command()
@click.argument("files", nargs=-1, required=True, type=PathType())
@click.pass_context
def validate(ctx: click.Context, files: tuple[Path, ...]) -> None:
    """Check mission, vehicle, gains and suite FILES without running them: print
    'FILE: OK (kind)', or every problem of every file on stderr (exit code 2).

    A file with a 'kind' key is a mission; otherwise one with 'scenarios' is a suite
    (its missions and expectations are checked as auvpf batch does, which runs each
    mission kind for one output step), one with 'm11' a vehicle and one with 'k1' gains."""
    ok = True
    for file in files:
        try:
            kind = file_kind_of(file)
            if kind == "suite":
                from auvpf.batch import load_suite

                compile_notice("rk4", "bs3")
                load_suite(file)
            else:
                kind, model = load_file(file)
                if kind == "mission":
                    problems = _start_problems(file, model)
                    if problems:
                        raise ConfigError(problems)
                    warn_wall_time(file, model)
        except ConfigError as exc:
            ok = False
            for line in exc.messages:
                click.echo(line, err=True)
        else:
            click.echo(printable(f"{os.path.normpath(file)}: OK ({kind})"))
    if not ok:
        ctx.exit(2)


@main.command()
@click.argument("what", type=click.Choice(["mission", "suite"]))
def schema(what: str) -> None:
    """Print the JSON Schema of a WHAT file (mission: units and frames of every key;
    suite: the scenarios of auvpf batch)."""
    if what == "suite":
        from auvpf.batch import suite_schema

        click.echo(json.dumps(suite_schema(), indent=2))
    else:
        click.echo(json.dumps(mission_schema(), indent=2))


# --------------------------------------------------------------------------- init
@main.command()
@click.argument("folder", type=PathType(file_okay=False))
@click.option("--force", is_flag=True, help="Overwrite the files of the same names already in FOLDER.")
def init(folder: Path, force: bool) -> None:
    """Write the example missions (missions/), the vehicle and gains files they use
    (configs/) and the scenario suites (suites/) into FOLDER, so that
    'auvpf run FOLDER/missions/helix.yaml' works from any folder. Files already there are
    refused (exit code 2) unless --force."""
    from auvpf import shipped
    from auvpf.folders import in_the_way

    blocked = in_the_way(folder)
    if blocked is not None:
        where = "" if blocked[0] == folder else f"{blocked[0]} "
        raise InputError([f"auvpf: {folder}: {where}is {blocked[1]}, not a folder (expected a folder for the "
                          "examples; nothing written)"])  # fmt: skip
    try:
        written, refused = shipped.write_examples(folder, force=force)
    except shipped.ExamplesBlocked as exc:
        raise InputError([f"auvpf: {exc.path}: {exc.what}"]) from None
    except OSError as exc:
        raise RunFailed(f"{folder}: cannot write the examples: {exc.strerror or exc}") from None
    if refused:
        shown = ", ".join(refused[:3]) + (f" and {len(refused) - 3} more" if len(refused) > 3 else "")
        raise InputError([f"auvpf: {folder} already holds {shown} (use --force to overwrite them, or another "
                          "folder); nothing written"])  # fmt: skip
    counts = {f: sum(1 for r in written if r.startswith(f + "/")) for f in shipped.FOLDERS}
    parts = ", ".join(f"{f}/ ({n} files)" for f, n in counts.items())
    click.echo(printable(f"{os.path.normpath(folder)}: wrote {parts}; run one with: auvpf run "
                         f"{os.path.normpath(folder / 'missions' / 'helix.yaml')}"))  # fmt: skip
