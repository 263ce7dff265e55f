"""The Dask executor: runs on a ``dask.distributed`` scheduler, which is checked before
anything is written (its address, its handshake, the client, a first worker)."""

from __future__ import annotations

import re
import socket
import struct
import time
import uuid
from collections.abc import Callable
from typing import Any

from auvpf.batch.tasks import OnDone, Task, _error_outcome, run_task
from auvpf.batch.verdicts import LOST
from auvpf.config import ConfigError

__all__ = ["CONNECT_TIMEOUT_S", "WORKER_TIMEOUT_S"]

CONNECT_TIMEOUT_S = 5.0
"""s: default of ``--connect-timeout``: how long a Dask scheduler has to accept the
connection and send its handshake (and the client to connect)."""

WORKER_TIMEOUT_S = 30.0
"""s: default of ``--worker-timeout``: how long to wait for the scheduler's first worker."""


_ADDRESS = re.compile(r"^(?:tcp://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):([0-9]{1,5})$")
"""A Dask scheduler address: ``tcp://HOST:PORT`` or ``HOST:PORT`` (an IPv6 host in brackets)."""


def _scheduler_address(address: str) -> tuple[str, int]:
    """(host, port) of a ``--scheduler`` address; ConfigError if it is not one."""
    m = _ADDRESS.match(address)
    if m is None or not 0 < int(m[2]) < 65536:
        raise ConfigError([f"--scheduler {address!r}: not a Dask scheduler address "
                           "(expected tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786)"])  # fmt: skip
    return m[1].strip("[]"), int(m[2])


def _probe(address: str, host: str, port: int, timeout: float) -> None:
    """Check, within ``timeout`` s in all, that a Dask scheduler listens at (host, port):
    it sends its handshake as soon as it accepts a connection (distributed's TCP comm: an
    8-byte little-endian byte count, then msgpack frames naming ``pickle-protocol``). A
    server that says nothing (a web server waits for a request), or something else (an
    HTTP error page, whose first 8 bytes would read as a 3 EiB message), is refused here,
    before distributed would wait on it without bound or try to allocate that much."""
    where = f"--scheduler {address}"
    deadline = time.monotonic() + timeout
    data, need = b"", 8
    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            while len(data) < need:
                left = deadline - time.monotonic()
                if left <= 0.0:
                    raise TimeoutError
                sock.settimeout(left)
                chunk = sock.recv(need - len(data))
                if not chunk:
                    raise ConfigError([f"{where}: the server there closed the connection without a Dask "
                                       "handshake (expected a Dask scheduler)"])  # fmt: skip
                data += chunk
                if need == 8 and len(data) == 8:
                    size = struct.unpack("<Q", data)[0]
                    if size > 1 << 16:
                        raise ConfigError([f"{where}: the server there is not a Dask scheduler (it answered "
                                           f"{data!r}...)"])  # fmt: skip
                    need += size
    except TimeoutError:
        raise ConfigError([f"{where}: no Dask scheduler answered there within {timeout:g} s (a server that "
                           "is not a Dask scheduler, or none reachable; see --connect-timeout)"]) from None  # fmt: skip
    except OSError as exc:
        raise ConfigError([f"{where}: cannot connect to a Dask scheduler there "
                           f"({exc.strerror or type(exc).__name__})"]) from None  # fmt: skip
    if b"pickle-protocol" not in data:
        raise ConfigError([f"{where}: the server there is not a Dask scheduler (its first message is not a "
                           "Dask handshake)"])  # fmt: skip


def _close_quietly(client: Any, timeout: float) -> None:
    try:
        client.close(timeout=timeout)
    except Exception:  # noqa: BLE001 - closing a client that failed; the failure is reported
        pass


def _connect(address: str, timeout: float | None = None, worker_timeout: float | None = None) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address`` with at least one worker.

    ConfigError (exit 2, one line) if dask.distributed is not installed, if ``address`` is
    not a scheduler address, if no Dask scheduler answers there within ``timeout`` s
    (default :data:`CONNECT_TIMEOUT_S`; :func:`_probe`), or if no worker joins within
    ``worker_timeout`` s (default :data:`WORKER_TIMEOUT_S`): "the scheduler has no
    workers". A client made half-way is closed before the error is raised."""
    timeout = CONNECT_TIMEOUT_S if timeout is None else timeout
    worker_timeout = WORKER_TIMEOUT_S if worker_timeout is None else worker_timeout
    host, port = _scheduler_address(address)
    try:
        import distributed
    except ImportError:
        raise ConfigError(
            [
                f"--scheduler {address}: needs dask.distributed, which is not installed "
                "(pip install 'auvpf[distributed]')"
            ]  # fmt: skip
        ) from None
    _probe(address, host, port, timeout)
    made: list[Any] = []

    class Client(distributed.Client):  # keeps a handle on itself, to close it if it fails half-way
        def start(self, **kwargs: Any) -> Any:
            made.append(self)
            return super().start(**kwargs)

    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - any failure to connect is an unusable scheduler
        for half in made:
            _close_quietly(half, timeout)
        raise ConfigError(
            [f"--scheduler {address}: cannot connect to a Dask scheduler there ({type(exc).__name__}: {exc})"]
        ) from None
    _quiet(client)
    try:
        client.wait_for_workers(1, timeout=worker_timeout)
    except Exception:  # noqa: BLE001 - a timeout, or the scheduler went away
        _close_quietly(client, timeout)
        raise ConfigError([f"--scheduler {address}: the scheduler has no workers (none joined within "
                           f"{worker_timeout:g} s; start some, or see --worker-timeout)"]) from None  # fmt: skip
    return client


def _execute_dask(tasks: list[Task], client: Any, on_done: OnDone, runner: Callable = run_task) -> None:
    """Run ``tasks`` through ``client`` (see :func:`_connect`); call ``on_done`` as each
    finishes."""
    import distributed

    token = uuid.uuid4().hex[:8]
    futures = {
        client.submit(runner, t, pure=False, retries=1, key=f"auvpf-batch-{t.scenario}-{t.run}-{token}"): t
        for t in tasks
    }
    for fut in distributed.as_completed(futures, loop=client.loop):
        task = futures[fut]
        try:
            outcome = fut.result()
        except distributed.KilledWorker as exc:
            outcome = _error_outcome("worker died", f"its Dask worker died ({exc})")
        except _lost_errors() as exc:  # the scheduler went away: not the run's failure
            outcome = _error_outcome(LOST, f"lost with the Dask scheduler ({type(exc).__name__}; its connection "
                                           "closed); --resume runs it again")  # fmt: skip
        except Exception as exc:  # noqa: BLE001 - recorded, the batch goes on
            outcome = _error_outcome("raised", f"{type(exc).__name__}: {exc}")
        on_done(task, outcome)
        fut.release()


def _lost_errors() -> tuple[type[BaseException], ...]:
    import asyncio
    import concurrent.futures

    from distributed.comm.core import CommClosedError

    return (concurrent.futures.CancelledError, asyncio.CancelledError, CommClosedError)


def _quiet(client: Any) -> None:
    """Keep distributed's own log lines (a lost scheduler: "distributed.client - ERROR -"
    and its traceback) off stderr while ``client`` lives: the batch says what happened in
    one line. :func:`_close` puts the levels back."""
    import logging

    names = {"distributed", "tornado"} | {n for n in logging.root.manager.loggerDict
                                          if n.startswith(("distributed.", "tornado."))}  # fmt: skip
    saved = {}
    for name in names:  # dask's config gives some of them levels of their own (distributed.client)
        logger = logging.getLogger(name)
        saved[name] = logger.level
        logger.setLevel(logging.CRITICAL + 1)
    client._auvpf_log_levels = saved


def _close(client: Any, timeout: float = 2.0) -> None:
    """Close ``client`` within ``timeout`` s, quietly (its scheduler may be gone), and
    put back the log levels of :func:`_quiet`."""
    import logging

    _close_quietly(client, timeout)
    for name, level in getattr(client, "_auvpf_log_levels", {}).items():
        logging.getLogger(name).setLevel(level)
