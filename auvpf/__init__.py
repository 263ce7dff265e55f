"""auvpf: 6-DOF path following of an underactuated AUV by adaptive backstepping.

Modules follow the flow of data (docs/architecture.md): layout (columns, state layout,
parameter table), config (mission files), the parts of the closed loop (vehicle,
environment, paths, errors, controller; their table of kinds in parts), core (the
compiled closed loop and integrators), feasibility and simulate (run orchestration),
report (output files), batch and cli.
"""

__all__: list[str] = []
