"""The ``auvpf`` command line: the group and its error handling (:mod:`.app`), options
and helpers that several commands share (:mod:`.common`), and one module per group of
commands."""

from auvpf.cli import batch, build, compare, files, run, vehicle  # noqa: F401  (each registers its commands)
from auvpf.cli.app import main

__all__ = ["main"]
