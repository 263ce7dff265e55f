"""The command-line reference (docs/cli.md), generated from the click commands: each
command's usage, help text and options as ``auvpf COMMAND --help`` gives them, and the
exit codes (:data:`auvpf.cli.app.EXIT_CODES`)."""

from __future__ import annotations

import inspect

import click

__all__ = ["render_commands"]


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _paragraphs(text: str) -> str:
    """A click help text as Markdown paragraphs (click's ``\\b`` blocks kept as they are)."""
    out = []
    for para in inspect.cleandoc(text).split("\n\n"):
        if para.startswith("\b\n"):
            out.append("```\n" + para[2:] + "\n```")
        else:
            out.append(" ".join(para.split()))
    return "\n\n".join(out)


def _command(name: str, cmd: click.Command, parent: click.Context) -> str:
    ctx = click.Context(cmd, info_name=name, parent=parent)
    usage = " ".join(cmd.collect_usage_pieces(ctx))
    lines = [f"### `auvpf {name}`", "", "```", f"auvpf {name} {usage}".rstrip(), "```", ""]
    lines += [_paragraphs(cmd.help or ""), ""]
    rows = [p.get_help_record(ctx) for p in cmd.get_params(ctx) if isinstance(p, click.Option)]
    rows = [r for r in rows if r is not None]
    if rows:
        lines += ["| option | what it does |", "|---|---|"]
        lines += [f"| `{_cell(opts)}` | {_cell(text)} |" for opts, text in rows]
        lines.append("")
    return "\n".join(lines)


def render_commands() -> str:
    """The Markdown of every command of ``auvpf``, in the order of ``auvpf --help``."""
    from auvpf.cli import main
    from auvpf.cli.app import EXIT_CODES

    root = click.Context(main, info_name="auvpf", **main.context_settings)  # -h, --help, as auvpf gives them
    names = main.list_commands(root)
    out = ["## Commands", "", "| command | what it does |", "|---|---|"]
    for name in names:
        cmd = main.get_command(root, name)
        out.append(f"| [`auvpf {name}`](#auvpf-{name}) | {_cell(cmd.get_short_help_str(limit=1000))} |")
    out += ["", "`python -m auvpf` is the same as `auvpf`; `auvpf --version` prints the version.", ""]
    out += [_command(name, main.get_command(root, name), root) for name in names]
    out += ["## Exit codes", "", "| code | meaning |", "|---|---|"]
    out += [f"| {code} | {_cell(text)} |" for code, text in EXIT_CODES]
    return "\n".join(out) + "\n"
