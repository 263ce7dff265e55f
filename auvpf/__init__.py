"""auvpf: 6-DOF path following of an underactuated AUV by adaptive backstepping.

Modules follow the flow of data: layout (the saved columns), config (mission files),
vehicle, paths, errors, controller, simulate (the compiled loop), report (output files)
and cli.
"""

__all__: list[str] = []
