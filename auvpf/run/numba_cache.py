"""A damaged numba cache file is a cache miss, not a traceback on every run.

numba keeps the compiled code of every ``@njit(cache=True)`` function beside its source
(``__pycache__/*.nbi``, the index, and ``*.nbc``, the data; or under ``NUMBA_CACHE_DIR``).
Its ``IndexDataCacheFile`` lets anything but OSError out of unpickling them, so a file
cut short (a full disk, a copy interrupted, a kill during a write elsewhere) raised
UnpicklingError or EOFError on every run until the file was removed by hand.

:func:`install` (called when :mod:`auvpf.run` is imported, before the first compiled
call) wraps ``IndexDataCacheFile``'s index and data loads: a file that cannot be read
back is a miss, said once per file on stderr (even with ``--quiet``: the run takes the
time of a compilation). numba then compiles the function and overwrites the entry, so
the next run is quiet again.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["install", "NOTE"]

NOTE = "auvpf: numba's cache of the simulation core was damaged ({file}): recompiling it, about a minute"
"""The line written to stderr, once per damaged file."""


_noted: set[str] = set()


def _note(path: str) -> None:
    if path not in _noted:
        _noted.add(path)
        try:
            print(NOTE.format(file=path), file=sys.stderr, flush=True)
        except (OSError, ValueError):  # stderr closed or full: the run goes on
            pass


def install() -> None:
    """Wrap numba's cache file loads (once; harmless if numba's internals differ)."""
    try:
        from numba.core.caching import IndexDataCacheFile
    except ImportError:  # pragma: no cover - another numba layout: its own behaviour
        return
    if getattr(IndexDataCacheFile, "_auvpf_wrapped", False):
        return
    load_index = IndexDataCacheFile._load_index
    load_data = IndexDataCacheFile._load_data

    def _load_index(self: Any) -> dict:
        try:
            return load_index(self)
        except OSError:
            raise  # numba's own handling (a missing index is already {})
        except Exception:  # noqa: BLE001 - unpickling a damaged index: any error
            _note(self._index_path)
            return {}  # a miss: numba compiles and saves a new index

    def _load_data(self: Any, name: str) -> Any:
        try:
            return load_data(self, name)
        except OSError:
            raise  # numba's load() treats it as a miss
        except Exception:  # noqa: BLE001 - unpickling a damaged data file: any error
            _note(self._data_path(name))
            raise OSError(f"damaged numba cache file {self._data_path(name)}") from None

    IndexDataCacheFile._load_index = _load_index
    IndexDataCacheFile._load_data = _load_data
    IndexDataCacheFile._auvpf_wrapped = True
