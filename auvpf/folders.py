"""Output folders: one writer at a time, files committed all or nothing, and the
leftovers of a killed writer cleared away.

* :func:`claim` takes an exclusive lock on a folder (``fcntl.flock`` on the hidden file
  :data:`LOCK_FILE` in it, which the kernel releases when the process ends, however it
  ends), and holds it until the block ends. A second claim, from another process, fails
  at once with :class:`FolderBusy`, which names the holder's process id. With the lock
  held, the leftovers of an earlier writer that was killed are cleared: a commit it
  left half-done is rolled back (see below) and its temporary files are removed.
* :class:`Staging` writes a writer's files as temporary files in the folder and commits
  them together (:func:`commit`), or discards them.
* :func:`commit` moves complete temporary files into place together: the files they
  replace are first renamed aside, then the new ones are renamed in, the one named
  ``last`` at the end; if any rename fails, the new files are taken out and the old ones
  put back, so the folder is as it was. A journal (:data:`JOURNAL_FILE`) written before
  the first rename lets the next claim roll back a commit that a SIGKILL cut short.
  SIGINT and SIGTERM are held back meanwhile (:func:`signals_held`).

Temporary files are named ``.NAME.PID.HEX.tmp`` (:func:`temporary`) and the files set
aside ``.NAME.PID.HEX.old``; nothing else in a folder is touched.
"""

from __future__ import annotations

import errno
import json
import os
import re
import secrets
import signal
import threading
import time
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO

__all__ = [
    "JOURNAL_FILE",
    "LOCK_FILE",
    "FolderBusy",
    "Staging",
    "atomic",
    "claim",
    "in_the_way",
    "commit",
    "signals_held",
    "temporary",
    "write_atomic",
]

LOCK_FILE = ".auvpf.lock"
"""The lock file of a claimed folder; it holds the process id of the claimant."""

JOURNAL_FILE = ".auvpf-commit.json"
"""What a commit in progress renames: read by the next claim if the commit was killed."""

_LEFTOVER = re.compile(r"^\..+\.[0-9]+\.[0-9a-f]{8}\.(tmp|old)$")


class FolderBusy(Exception):
    """The folder is claimed by another process (``pid``, or None if it is not known)."""

    def __init__(self, folder: Path, pid: int | None):
        shown = pid if pid is not None else "unknown"
        super().__init__(f"output folder {folder} is in use by another run (pid {shown})")
        self.folder = folder
        self.pid = pid


def temporary(path: Path, suffix: str = "tmp", tag: str | None = None) -> Path:
    """A hidden name beside ``path``: ``.NAME.PID.HEX.tmp`` (or ``.old``)."""
    tag = tag or f"{os.getpid()}.{secrets.token_hex(4)}"
    return path.with_name(f".{path.name}.{tag}.{suffix}")


@contextmanager
def atomic(path: Path) -> Iterator[BinaryIO]:
    """Open a binary temporary file beside ``path`` (:func:`temporary`); move it onto
    ``path`` when the block ends, remove it when the block raises."""
    tmp = temporary(path)
    try:
        with open(tmp, "xb") as fh:
            yield fh
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename: a reader sees the
    old file or the new one, never a part."""
    with atomic(path) as fh:
        fh.write(data)


@contextmanager
def signals_held() -> Iterator[None]:
    """Hold back SIGINT and SIGTERM while the block runs, then act on the first one that
    came as its own handler would have (KeyboardInterrupt for Ctrl-C). Python runs
    signal handlers in the main thread only; elsewhere this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = {}
    for name in ("SIGINT", "SIGTERM"):
        sig = getattr(signal, name, None)
        if sig is not None:
            previous[sig] = signal.signal(sig, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if caught:
            handler = previous[caught[0]]
            if callable(handler):
                handler(caught[0], None)  # e.g. signal.default_int_handler: KeyboardInterrupt
            elif handler == signal.SIG_DFL:
                os.kill(os.getpid(), caught[0])


# --------------------------------------------------------------------------- the lock
def _holder(fd: int) -> int | None:
    """The process id written in an open lock file, or None (not written yet)."""
    for _ in range(10):  # the holder writes its pid just after taking the lock
        os.lseek(fd, 0, os.SEEK_SET)
        text = os.read(fd, 32).decode("ascii", "replace").strip()
        if text.isdigit():
            return int(text)
        time.sleep(0.02)
    return None


def _lock(folder: Path) -> int:
    """An open descriptor of ``folder``/:data:`LOCK_FILE`, locked, with our pid in it."""
    import fcntl

    path = folder / LOCK_FILE
    flags = os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOFOLLOW", 0)
    while True:
        fd = os.open(path, flags, 0o644)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError as exc:
                if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise FolderBusy(folder, _holder(fd)) from None
                raise
            try:  # the file we locked may have been removed by its last holder meanwhile
                same = os.path.samestat(os.fstat(fd), os.stat(path, follow_symlinks=False))
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode("ascii"))
                return fd
        except BaseException:
            os.close(fd)
            raise
        os.close(fd)


@contextmanager
def claim(folder: Path, subfolders: Sequence[str] = ()) -> Iterator[Path]:
    """Create ``folder`` if needed and hold its lock while the block runs (:class:`FolderBusy`
    if another process holds it; OSError if the folder cannot be made or locked).

    Once the lock is taken, a commit that a killed writer left half-done is rolled back
    and the writer's temporary files, in ``folder`` and in its ``subfolders``, are
    removed. At the end the lock file is removed, and so is the folder if this claim
    created it and nothing was written into it."""
    folder = Path(folder)
    made = _make_folders(folder)
    try:
        fd = _lock(folder)
    except BaseException:
        _remove_if_empty(made)
        raise
    try:
        _recover(folder)
        for sub in (folder, *(folder / s for s in subfolders)):
            _remove_leftovers(sub)
        yield folder
    finally:
        try:
            (folder / LOCK_FILE).unlink(missing_ok=True)  # while still locked: see _lock
        finally:
            os.close(fd)
        _remove_if_empty(made)


def in_the_way(folder: Path) -> tuple[Path, str] | None:
    """What keeps ``folder`` from being a folder: the nearest of it and its parents that
    exists and is not a folder, with what it is ('a file', 'a special file'); None if
    there is none (or it cannot be looked at: making the folder then says why)."""
    import stat

    for p in (Path(folder), *Path(folder).parents):
        try:
            st = os.stat(p)
        except (FileNotFoundError, NotADirectoryError):
            continue  # missing, or under a file: look further up
        except OSError:
            return None
        if stat.S_ISDIR(st.st_mode):
            return None
        return p, "a file" if stat.S_ISREG(st.st_mode) else "a special file"
    return None


def _make_folders(folder: Path) -> list[Path]:
    """Create ``folder`` and its missing parents; the ones created, deepest first. If one
    cannot be made, those made before it are removed again and the OSError is raised."""
    missing = []
    for p in (folder, *folder.parents):
        if os.path.isdir(p):
            break
        missing.append(p)
    made: list[Path] = []
    try:
        for p in reversed(missing):
            p.mkdir()
            made.insert(0, p)
    except FileExistsError:
        if not folder.is_dir():
            _remove_if_empty(made)
            raise
    except BaseException:
        _remove_if_empty(made)
        raise
    return made


def _remove_if_empty(folders: list[Path]) -> None:
    """Remove each folder of ``folders`` (deepest first) that is empty."""
    for p in folders:
        try:
            p.rmdir()
        except OSError:
            return


def _remove_leftovers(folder: Path) -> None:
    """Remove the temporary files (``.NAME.PID.HEX.tmp`` and ``.old``) in ``folder``."""
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for name in names:
        if _LEFTOVER.match(name):
            try:
                os.unlink(folder / name)
            except OSError:
                pass


def _recover(folder: Path) -> None:
    """Roll back the commit of :data:`JOURNAL_FILE`, left by a writer killed in it."""
    journal = folder / JOURNAL_FILE
    try:
        record = json.loads(journal.read_text(encoding="utf-8"))
        tag, names, existed = record["tag"], list(record["names"]), set(record["existed"])
    except FileNotFoundError:
        return
    except (OSError, ValueError, KeyError, TypeError):
        journal.unlink(missing_ok=True)  # not ours, or unreadable: nothing can be rolled back
        return
    for name in names:
        if not isinstance(name, str) or "/" in name or name in ("", ".", ".."):
            continue
        old = temporary(folder / name, "old", tag)
        if os.path.lexists(old):
            os.replace(old, folder / name)  # the file it had set aside, over the new one
        elif name not in existed:
            (folder / name).unlink(missing_ok=True)  # a new file of the killed commit
        # else: the old file was never set aside; it is still in place
    journal.unlink(missing_ok=True)


# --------------------------------------------------------------------------- the commit
def commit(folder: Path, staged: Mapping[str, Path], remove: Sequence[str] = (), last: str | None = None) -> None:
    """Move the complete temporary files ``staged`` (final name -> temporary file in
    ``folder``) into place and remove the files ``remove`` of an earlier writer, all or
    nothing: on any failure the folder is left as it was and the exception is raised.
    ``last`` is renamed after the others. SIGINT and SIGTERM are held back meanwhile.
    The temporary files are gone afterwards, whatever happens."""
    folder = Path(folder)
    order = [n for n in staged if n != last] + ([last] if last in staged else [])
    names = list(dict.fromkeys([*order, *remove]))
    tag = f"{os.getpid()}.{secrets.token_hex(4)}"
    journal = folder / JOURNAL_FILE
    with signals_held():
        try:
            existing = [n for n in names if os.path.lexists(folder / n)]
            for n in existing:
                if (folder / n).is_dir() and not (folder / n).is_symlink():
                    raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(folder / n))
            record = json.dumps({"pid": os.getpid(), "tag": tag, "names": names, "existed": existing})
            tmp = temporary(journal)
            try:
                with open(tmp, "x", encoding="utf-8") as fh:
                    fh.write(record + "\n")
                os.replace(tmp, journal)
            except BaseException:
                tmp.unlink(missing_ok=True)
                raise
            moved: list[str] = []
            placed: list[str] = []
            try:
                for n in existing:
                    os.rename(folder / n, temporary(folder / n, "old", tag))
                    moved.append(n)
                for n in order:
                    os.replace(staged[n], folder / n)
                    placed.append(n)
            except BaseException:
                _roll_back(folder, tag, moved, placed, journal)
                raise
            journal.unlink(missing_ok=True)  # first: from here on the commit is complete
            for n in moved:
                temporary(folder / n, "old", tag).unlink(missing_ok=True)
        finally:
            for tmp in staged.values():
                Path(tmp).unlink(missing_ok=True)


class Staging:
    """Temporary files in ``outdir`` (:func:`temporary`) that :meth:`commit` moves into
    place together; ``done`` maps each final name to its complete temporary file."""

    def __init__(self, outdir: Path):
        self.outdir = Path(outdir)
        self.done: dict[str, Path] = {}  # final name -> complete temporary file

    @contextmanager
    def open(self, name: str) -> Iterator[BinaryIO]:
        """A new temporary file for ``name``, open for binary writing; staged when the
        block ends without an exception, removed otherwise."""
        tmp = temporary(self.outdir / name)
        try:
            with open(tmp, "xb") as fh:
                yield fh
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
        self.done[name] = tmp

    def write(self, name: str, data: bytes) -> None:
        """Stage ``data`` as the file ``name``."""
        with self.open(name) as fh:
            fh.write(data)

    def discard(self) -> None:
        """Remove every staged file (the folder stays as it was)."""
        for tmp in self.done.values():
            tmp.unlink(missing_ok=True)
        self.done.clear()

    def commit(self, remove: Sequence[str] = (), last: str | None = None) -> None:
        """Move every staged file into place and remove the files ``remove`` of an
        earlier writer, ``last`` at the end, all or nothing (:func:`commit`): if a rename
        fails the folder is left as it was."""
        try:
            commit(self.outdir, dict(self.done), remove=remove, last=last)
        finally:
            self.done.clear()


def _roll_back(folder: Path, tag: str, moved: list[str], placed: list[str], journal: Path) -> None:
    """Undo the renames of a failed :func:`commit`; keep the journal if any step fails,
    so that the next claim of the folder finishes the job."""
    ok = True
    for n in placed:
        try:
            (folder / n).unlink(missing_ok=True)
        except OSError:
            ok = False
    for n in moved:
        try:
            os.replace(temporary(folder / n, "old", tag), folder / n)
        except OSError:
            ok = False
    if ok:
        journal.unlink(missing_ok=True)
