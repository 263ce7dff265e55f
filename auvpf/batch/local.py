"""The local executor: runs in spawned worker processes on this machine, with a retry
of the runs whose worker died and a watchdog that ends a worker when the batch dies."""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from collections import Counter, deque
from collections.abc import Callable

from auvpf.batch.tasks import BatchError, OnDone, Task, _error_outcome, run_task

__all__ = ["BARREN_POOLS", "WATCHDOG_PERIOD_S", "default_workers"]

BARREN_POOLS = 3
"""The batch stops when this many local worker pools in a row break before finishing a run
(the workers cannot start, rather than one run killing its worker)."""

WATCHDOG_PERIOD_S = 0.5
"""s: how often a local worker process checks that the batch process is still alive."""


def _init_worker(parent: int) -> None:
    """Worker start: ignore Ctrl-C (the parent stops the batch), keep numpy's
    RuntimeWarnings off stderr (as the parent does), watch the parent process ``parent``
    (:func:`_watch_parent`), and import the core once."""
    import warnings

    warnings.filterwarnings("ignore", category=RuntimeWarning)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch_parent, args=(parent,), name="auvpf-parent-watchdog", daemon=True).start()


def _watch_parent(parent: int) -> None:
    """Exit this worker process within :data:`WATCHDOG_PERIOD_S` of its batch process
    ``parent`` dying, even by SIGKILL (which runs no clean-up in the parent): the worker is
    then re-parented, so ``os.getppid()`` changes. A worker busy in the compiled loop
    exits too, since the loop releases the GIL. Once the parent and every worker are gone,
    multiprocessing's resource tracker sees its pipe close and exits as well."""
    while os.getppid() == parent:
        time.sleep(WATCHDOG_PERIOD_S)
    os._exit(3)


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def capped_workers(requested: int | None) -> tuple[int, str | None]:
    """The local worker processes for ``--workers requested`` (None: the default): at most
    the CPUs this process may use (:func:`default_workers`), more only load the machine
    and hold memory; and the note that says so when the request was capped."""
    cpus = default_workers()
    if requested is None or requested <= cpus:
        return requested or cpus, None
    return cpus, f"auvpf: --workers {requested}: capped at {cpus}, the CPUs available to this process"


def _execute_local(tasks: list[Task], workers: int, on_done: OnDone, runner: Callable = run_task) -> None:
    """Run ``tasks`` in ``workers`` spawned processes (at most the CPUs available:
    :func:`capped_workers`); call ``on_done`` (in this thread) as each finishes. At most
    ``workers`` tasks are in flight. When a worker dies the pool breaks and every task in
    flight is retried once, alone, in a new pool. When this ends by an exception (Ctrl-C,
    SIGTERM) the worker processes are terminated, not left to their watchdog."""
    workers = max(1, min(workers, default_workers()))
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    ctx = multiprocessing.get_context("spawn")
    queue, retry = deque(tasks), deque()
    deaths: Counter = Counter()
    running: dict = {}
    pool = None
    finished_in_pool, barren_pools = 0, 0  # pools in a row that broke before finishing a run

    def died(task: Task, detail: str) -> None:
        deaths[task.key] += 1
        if deaths[task.key] < 2:
            retry.append(task)
        else:
            on_done(task, _error_outcome("worker died", f"its worker process died twice ({detail})"))

    try:
        while queue or retry or running:
            if pool is None:
                pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                                           initargs=(os.getpid(),))  # fmt: skip
            if retry:
                if not running:
                    task = retry.popleft()
                    running[pool.submit(runner, task)] = task
            else:
                while queue and len(running) < workers:
                    task = queue.popleft()
                    running[pool.submit(runner, task)] = task
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            broken = any(isinstance(f.exception(), BrokenProcessPool) for f in done)
            if broken:
                done, _ = wait(running)  # the others are broken too, or just finished
                pool.shutdown(wait=True, cancel_futures=True)
                pool = None
            for fut in done:
                task = running.pop(fut)
                exc = fut.exception()
                if isinstance(exc, BrokenProcessPool):
                    died(task, str(exc) or "the process pool broke")
                    continue
                finished_in_pool += 1
                if exc is not None:
                    on_done(task, _error_outcome("raised", f"{type(exc).__name__}: {exc}"))
                else:
                    on_done(task, fut.result())
            if broken:
                barren_pools = barren_pools + 1 if finished_in_pool == 0 else 0
                finished_in_pool = 0
                if barren_pools >= BARREN_POOLS:
                    raise BatchError(
                        f"{BARREN_POOLS} worker pools in a row died before finishing any run: the worker "
                        "processes cannot start or run auvpf (finished rows are kept; fix the cause and "
                        "use --resume)"
                    )
    except BaseException:
        if pool is not None:
            _terminate(pool)
            pool = None
        raise
    finally:
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)


def _terminate(pool) -> None:
    """End the worker processes of ``pool`` at once (SIGTERM; they ignore SIGINT) and wait a
    moment for them, so that none outlives the batch or prints a traceback on a pipe the
    batch has closed."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        try:
            proc.terminate()
        except (OSError, ValueError, AttributeError):
            pass
    for proc in procs:
        try:
            proc.join(1.0)
        except (OSError, ValueError, AttributeError, AssertionError):
            pass
