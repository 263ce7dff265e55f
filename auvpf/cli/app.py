"""The ``auvpf`` command line: ``run``, ``check``, ``park``, ``waypoints``, ``batch``,
``compare``, ``init``, ``validate`` and ``schema``.

The commands are thin: each parses its options, loads the mission with
:func:`auvpf.config.load_mission` (or builds one from the options of ``park``,
``waypoints`` and ``check``, on the files shipped in the package, :mod:`auvpf.shipped`),
and calls the core (:func:`auvpf.run.simulate.run`) and the output writer
(:func:`auvpf.report.files.write_outputs`). Options shared by several commands are defined
once below.

Errors are click exceptions, so that click prints them and sets the exit code; the
codes are :data:`EXIT_CODES` (docs/cli.md is generated from it).

Output folders: a simulating command refuses, before simulating, to write into a folder
that already holds a run (any file of :data:`auvpf.report.files.OUTPUT_FILES`) unless
``--force`` is given, which replaces that run's files; it holds the folder's lock
(:func:`auvpf.folders.claim`) from that check to the last rename, so a second run into
the folder is refused meanwhile. The program's entry point, with the signal handling
while it starts, is :func:`auvpf.__main__.main`."""

from __future__ import annotations

import errno
import os
import sys

import click

from auvpf.cli.common import Interrupted, RunFailed

__all__ = ["main", "EXIT_CODES"]

EXIT_CODES: tuple[tuple[int, str], ...] = (
    (0, "the run finished with status `ok` (`validate`: every file is valid)"),
    (1, "the run failed (status `failed`, outputs still written), or an output could not be written (an output "
        "folder or file that cannot be made, a rename that fails, standard output on a full disk)"),
    (2, "bad input: a mission, vehicle, gains, suite or waypoints file (one line per problem on stderr, as "
        "`FILE: field.path: what is wrong (what was expected)`), a bad command line, an output folder that already "
        "holds a run (without `--force`) or that another run holds; `validate`, `check`: a mission that would stop "
        "at t = 0"),
    (130, "interrupted by Ctrl-C (SIGINT) or `kill` (SIGTERM), wherever it lands: during a run, what was computed "
          "is written with status `interrupted`"),
)  # fmt: skip
"""The exit codes of every command and what each means."""

# --------------------------------------------------------------------------- commands
_STREAM_ERRORS = (errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.EFBIG, errno.EBADF)


class _Commands(click.Group):
    """The group of every auvpf command: Ctrl-C or SIGTERM anywhere in a command (while
    a file is read, say) ends it with one line and exit code 130; an OSError that no
    command handled (standard output on a full disk: no file name) with one line and
    exit code 1. A broken pipe is left to click (exit code 1, nothing shown)."""

    def make_context(self, *args, **kwargs) -> click.Context:
        try:
            return super().make_context(*args, **kwargs)
        except KeyboardInterrupt:
            raise Interrupted("interrupted") from None

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            raise Interrupted("interrupted") from None
        except OSError as exc:
            if exc.errno == errno.EPIPE:
                raise
            if exc.filename is None and exc.errno in _STREAM_ERRORS:
                _silence_stdout()
                raise RunFailed(f"cannot write to standard output: {exc.strerror}") from None
            where = f"{exc.filename}: " if exc.filename is not None else ""
            raise RunFailed(f"{where}{exc.strerror or exc}") from None


def _silence_stdout() -> None:
    """Point standard output at /dev/null, so that what it still holds is not flushed
    again (and fails again) when the program exits."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


@click.group(cls=_Commands, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="auvpf", prog_name="auvpf")
def main() -> None:
    """Path following of an underactuated AUV by adaptive backstepping (6-DOF simulation)."""
