"""auvpf: 6-DOF path following of an underactuated AUV by adaptive backstepping.

The package is laid out by the parts of the closed loop (docs/architecture.md): config
(the validated files), paths, plants, environment, actuators, controllers, core (the
compiled closed loop), integrators, run (orchestration), report (output files), compare,
batch and cli.

The Python API (:mod:`auvpf.api`, docs/api.md) is here too: :func:`run_mission`,
:func:`load_mission`, :func:`compare_controllers`, :func:`run_batch` and :class:`Result`, imported when
first used (``import auvpf`` stays quick).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("auvpf")
except PackageNotFoundError:  # the sources on PYTHONPATH, not installed
    __version__ = "0+unknown"
"""The installed distribution's version (pyproject.toml, CHANGELOG.md)."""

__all__ = ["__version__", "run_mission", "load_mission", "compare_controllers", "run_batch", "Result"]

_API = ("run_mission", "load_mission", "compare_controllers", "run_batch", "Result")


def __getattr__(name: str):
    """The API's names (:mod:`auvpf.api`), imported on first use."""
    if name in _API:
        from auvpf import api

        return getattr(api, name)
    raise AttributeError(f"module 'auvpf' has no attribute {name!r}")
