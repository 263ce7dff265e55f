"""Running a suite: :func:`run_suite` loads it, claims the output folder, hands the runs
to an executor, stores each as it finishes, then judges, plots and writes the JUnit XML."""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass
from pathlib import Path

from auvpf.batch.dask import _close, _connect, _execute_dask
from auvpf.batch.junit import JUNIT_FILE, junit_incomplete, write_junit
from auvpf.batch.local import _execute_local, capped_workers
from auvpf.batch.plots import PLOTS_DIR, write_plots
from auvpf.batch.store import MANIFEST_FILE, RESULTS_FILE, _header, _Store
from auvpf.batch.suite import LoadedSuite, load_suite
from auvpf.batch.tasks import BatchError, Task, make_tasks, run_task
from auvpf.batch.verdicts import ScenarioVerdict, _verdict
from auvpf.config import ConfigError
from auvpf.folders import signals_held, temporary, write_atomic

__all__ = ["BatchOutcome", "run_suite"]


@dataclass
class BatchOutcome:
    """What :func:`run_suite` did: one verdict per scenario, and where the files are."""

    suite: str
    outdir: Path
    junit: Path
    verdicts: list[ScenarioVerdict]
    runs: int
    ran: int
    wall_time_s: float
    notes: tuple[str, ...] = ()  # LoadedSuite.notes: the controller overrides run with shipped gains

    @property
    def passed(self) -> bool:
        return all(v.passed for v in self.verdicts)

    def lines(self) -> list[str]:
        out = [f"{self.suite}: {n}" for n in self.notes]
        out += [line for v in self.verdicts for line in v.lines()]
        n_ok = sum(v.passed for v in self.verdicts)
        out.append(
            f"{self.suite}: {n_ok}/{len(self.verdicts)} scenario(s) passed, {self.runs} run(s) "
            f"({self.ran} run now) in {self.wall_time_s:.1f} s -> {self.outdir}"
        )
        return out


def run_suite(
    suite_path: str | Path,
    outdir: str | Path | None = None,
    *,
    junit: str | Path | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    connect_timeout: float | None = None,
    worker_timeout: float | None = None,
    resume: bool = False,
    force: bool = False,
    plots: bool = True,
    progress: Callable[[int, int], None] | None = None,
    runner: Callable[[Task], dict] = run_task,
    note: Callable[[str], None] | None = None,
) -> BatchOutcome:
    """Run every scenario of the suite file and write the outputs listed in the docstring
    of :mod:`auvpf.batch` into ``outdir`` (default ``runs/batch/<suite name>/``), the
    JUnit XML into ``junit`` (default ``outdir/junit.xml``).

    An output folder that already holds a batch (results.csv or batch.json) is refused
    unless ``resume`` (complete it) or ``force`` (start it again). Runs go to ``workers``
    local processes (default: the CPUs this process may use), or to the Dask scheduler at
    ``scheduler``, which must answer within ``connect_timeout`` s and have a worker within
    ``worker_timeout`` s (:func:`auvpf.batch.dask._connect`). ``progress(done, total)`` is called as runs finish.
    ``runner`` simulates one :class:`Task` (a picklable module-level function; the tests
    replace it to inject faults). ``note(line)`` says what the batch changed of what it
    was asked before the runs start (``--workers`` capped at the CPUs); default: a line
    on stderr. Raises :class:`auvpf.config.ConfigError` for invalid
    input (the suite, its missions, a resume that does not match, an unusable scheduler)
    and :class:`BatchError` when the outputs cannot be written."""
    start = time.perf_counter()
    _check_timeouts(connect_timeout, worker_timeout)
    suite = load_suite(suite_path)
    outdir = Path(outdir) if outdir is not None else Path("runs") / "batch" / suite.name
    if junit is not None:
        _check_junit(Path(junit), outdir)
    junit = Path(junit) if junit is not None else outdir / JUNIT_FILE
    with _claim(outdir):
        return _run_claimed(suite, outdir, junit, start, workers=workers, scheduler=scheduler,
                            connect_timeout=connect_timeout, worker_timeout=worker_timeout, resume=resume,
                            force=force, plots=plots, progress=progress, runner=runner, note=note)  # fmt: skip


TIMEOUT_MAX_S = 86_400.0
"""s: the largest --connect-timeout and --worker-timeout."""


def _to_stderr(line: str) -> None:
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


def _check_timeouts(connect_timeout: float | None, worker_timeout: float | None) -> None:
    """ConfigError, before anything is read or written, for a ``--connect-timeout`` or
    ``--worker-timeout`` that is not a number of seconds in (0, :data:`TIMEOUT_MAX_S`]
    (nan and inf pass click's range check; a socket or asyncio timeout beyond a day
    overflows)."""
    problems = [f"--{name}: must be a finite number of seconds > 0 and at most {TIMEOUT_MAX_S:g} (a day) "
                f"(got {value:g})"
                for name, value in (("connect-timeout", connect_timeout), ("worker-timeout", worker_timeout))
                if value is not None and not 0.0 < value <= TIMEOUT_MAX_S]  # fmt: skip
    if problems:
        raise ConfigError(problems)


def _start(store: _Store, suite_name: str, junit: Path, resume: bool) -> None:
    """Make the output folder a unit before the first run: the JUnit file says the batch
    is incomplete and batch.json has ``complete`` false, written together with the
    rewritten results.csv and series.jsonl (:meth:`_Store.open`), so that an old verdict
    never stands beside new rows (a JUnit file outside the folder is replaced first); then
    the old plots go. A kill from here on leaves a folder that says it is incomplete;
    the plots and the verdicts come back at the end."""
    marker = junit_incomplete(suite_name, 0, len(store.tasks), False)
    inside = junit.parent.resolve() == store.outdir.resolve()
    if not inside:
        junit.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(junit, marker)
    store.open(resume, staged={junit.name: marker} if inside else None)
    folder = store.outdir / PLOTS_DIR
    if folder.is_dir():
        for old in folder.glob("*.png"):
            old.unlink()


def _check_junit(junit: Path, outdir: Path) -> None:
    """ConfigError, before any run, for a ``--junit`` path that could not be written at the
    end: a folder, a path under a file, or one whose nearest existing folder does not take
    a new file (permissions, a read-only or virtual file system such as /proc). Its
    missing folders are made at the end, as before; nothing is left here."""
    where = f"auvpf: --junit {junit}"
    if os.path.abspath(junit) == os.path.abspath(outdir):
        raise ConfigError([f"{where}: is the output folder (expected a file; nothing run)"])
    if junit.is_dir():
        raise ConfigError([f"{where}: is a folder (expected a file; nothing run)"])
    folder = junit.parent
    while not os.path.lexists(folder) and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
        raise ConfigError([f"{where}: {folder} is not a folder (expected a file in a folder; nothing run)"])
    probe = temporary(folder / junit.name)
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
        os.unlink(probe)
    except OSError as exc:
        raise ConfigError([f"{where}: cannot write into {folder}: {exc.strerror or exc} (nothing run)"]) from None


@contextmanager
def _claim(outdir: Path) -> Iterator[None]:
    """Hold the lock of the batch's output folder (:func:`auvpf.folders.claim`: the
    temporary files of a killed batch there and in plots/ are removed) while the block
    runs: ConfigError if another batch or run holds it, BatchError if it cannot be made."""
    from auvpf import folders

    with ExitStack() as stack:
        try:
            blocked = folders.in_the_way(outdir)
            if blocked is not None and blocked[0] == outdir:
                raise ConfigError([f"auvpf: output folder {outdir} is not a folder (expected a folder or a new path)"])
            if blocked is not None:
                raise ConfigError([f"auvpf: output folder {outdir}: {blocked[0]} is {blocked[1]}, not a folder "
                                   "(expected a folder or a new path)"])  # fmt: skip
            stack.enter_context(folders.claim(outdir, subfolders=(PLOTS_DIR,)))
        except folders.FolderBusy as exc:
            raise ConfigError([f"auvpf: {exc}"]) from None
        except OSError as exc:
            raise BatchError(f"output folder {outdir}: cannot use it: {exc.strerror or exc}") from None
        yield


def _run_claimed(suite: LoadedSuite, outdir: Path, junit: Path, start: float, *, workers: int | None,
                 scheduler: str | None, connect_timeout: float | None, worker_timeout: float | None,
                 resume: bool, force: bool, plots: bool,
                 progress: Callable[[int, int], None] | None,
                 runner: Callable[[Task], dict], note: Callable[[str], None] | None) -> BatchOutcome:  # fmt: skip
    """The body of :func:`run_suite`, with the output folder claimed."""
    if workers is not None and workers < 1:
        raise ConfigError([f"--workers: must be >= 1 (got {workers})"])
    if not resume and not force and any((outdir / f).exists() for f in (RESULTS_FILE, MANIFEST_FILE)):
        raise ConfigError(
            [
                f"auvpf: output folder {outdir} already holds a batch (use --resume to complete it, "
                "--force to start it again, or -o DIR)"
            ]  # fmt: skip
        )
    tasks, invalid = make_tasks(suite)
    local_workers, capped = capped_workers(workers)
    if capped is not None and scheduler is None:
        (note or _to_stderr)(capped)
    if scheduler is not None:  # before any file is written
        client = _connect(scheduler, connect_timeout, worker_timeout)
    else:
        client = None
    store = _Store(outdir, tasks, _header(suite), {sc.name: sc for sc in suite.scenarios})
    try:
        _start(store, suite.name, junit, resume)
        try:
            if progress is not None:
                progress(len(store.rows), len(tasks))

            def on_done(task: Task, outcome: dict) -> None:
                store.add(task, outcome)
                if progress is not None:
                    progress(len(store.rows), len(tasks))

            for key, outcome in invalid.items():
                if key not in store.rows:
                    on_done(store.task(key), outcome)
            todo = [t for t in tasks if t.key not in store.rows]
            if todo and client is not None:
                _execute_dask(todo, client, on_done, runner)
            elif todo:
                _execute_local(todo, min(local_workers, len(todo)), on_done, runner)
        finally:
            store.close()
        verdicts = [_verdict(sc, store.rows_of(sc), store.times_of(sc)) for sc in suite.scenarios]
        store.rewrite()
        if plots:
            for sc in suite.scenarios:
                write_plots(outdir / PLOTS_DIR, sc, store.rows_of(sc), store.series_of(sc))
        junit.parent.mkdir(parents=True, exist_ok=True)
        wall = time.perf_counter() - start
        write_junit(junit, suite.name, verdicts, wall)
        store.finish(True)  # last: batch.json says complete only once every output is there
    except KeyboardInterrupt:
        with signals_held():  # the folder says it is incomplete, in batch.json and in the JUnit file
            try:
                write_atomic(junit, junit_incomplete(suite.name, len(store.rows), len(tasks), True))
                store.finish(False, interrupted=True)
            except OSError:
                pass  # the marker written at the start stays
        raise
    except OSError as exc:
        raise BatchError(f"{outdir}: cannot write the outputs: {exc.strerror or exc}") from None
    finally:
        if client is not None:
            _close(client)
    return BatchOutcome(suite.name, outdir, junit, verdicts, len(tasks), store.ran, wall, suite.notes)
