"""The ``auvpf`` command line: the group and its error handling (:mod:`.app`), options
and helpers that several commands share (:mod:`.common`), and one module per group of
commands. :data:`SHORT_HELP` gives each command its line in ``auvpf --help``, whole."""

from auvpf.cli import batch, build, compare, files, run, vehicle  # noqa: F401  (each registers its commands)
from auvpf.cli.app import main

__all__ = ["main", "SHORT_HELP"]

SHORT_HELP = {
    "run": "Simulate a mission (a file or a shipped name); write its outputs.",
    "park": "Park the vehicle (13.6.1): a mission, or one built from options.",
    "waypoints": "Navigate through waypoints (13.6.2): a mission or a points file.",
    "check": "Print a mission's start conditions at t0 and the verdict.",
    "compare": "Run a mission with each controller and compare the metrics.",
    "batch": "Run a suite of scenarios (Monte Carlo too); check expectations.",
    "validate": "Check mission, vehicle, gains, suite and points files.",
    "schema": "Print the JSON Schema of a mission, vehicle, gains or suite file.",
    "list": "List the shipped missions, vehicles, gains and suites, by name.",
    "init": "Write the shipped missions, configs and suites into a folder.",
    "drive": "Drive a full-plant vehicle in open loop under a schedule.",
    "nominal": "Print the diagonal vehicle derived from a full-plant vehicle.",
}
"""The line of each command in ``auvpf --help`` (click's ``short_help``), whole (click
would cut the first sentence of the help text) and on one line of 80 columns;
tests/test_front_door.py checks that every command has one."""

for _name, _text in SHORT_HELP.items():
    if _name in main.commands:  # (a command of another module may be added later)
        main.commands[_name].short_help = _text
