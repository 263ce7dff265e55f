"""Monte Carlo draws of a scenario's runs (the streams and what they draw are in the
docstring of :mod:`auvpf.batch`): the plant (13.3)-(13.6), the disturbance (13.8) and
the initial pose."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from auvpf.config import AXES, Mission, Vehicle, resolved_mission_dict

from .suite import Dispersion

THETA_LIMIT = 0.5 * math.pi - 0.1
"""rad: a drawn initial pitch is clipped to |theta| <= THETA_LIMIT (J2 of 13.2 is
singular at pi/2, and the run guard trips 0.01 rad before)."""

VEHICLE_PARAMS = tuple(k for k in Vehicle.model_fields if k != "name")
"""The vehicle parameters that the plant draw multiplies, in a fixed order."""


def _streams(seed: int, run: int) -> list[np.random.Generator]:
    return [np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(run, k))) for k in range(3)]


def draw_mission(mission: Mission, dispersion: Dispersion | None, seed: int, run: int) -> Mission:
    """Run ``run`` of a scenario: ``mission`` made fully explicit, with the draws of the
    docstring of :mod:`auvpf.batch` applied when ``dispersion`` is given."""
    d = resolved_mission_dict(mission)
    if dispersion is None:
        return Mission.model_validate(d)
    plant, dist, pose = _streams(seed, run)
    a = dispersion.parameter_spread
    factors = plant.uniform(1.0 - a, 1.0 + a, len(VEHICLE_PARAMS))
    for key, f in zip(VEHICLE_PARAMS, factors):
        d["vehicle"][key] = float(d["vehicle"][key]) * float(f)
    a = dispersion.disturbance_amplitude_spread
    for axis in AXES:
        part = d["disturbance"]["axes"][axis]
        f = float(dist.uniform(1.0 - a, 1.0 + a))
        part["bias"] = float(part["bias"]) * f
        for sn in part["sinusoids"]:
            f, phase = float(dist.uniform(1.0 - a, 1.0 + a)), float(dist.uniform(0.0, 2.0 * math.pi))
            sn["amplitude"] = float(sn["amplitude"]) * f
            if dispersion.disturbance_phase:
                sn["phase"] = phase
    dp, da = pose.standard_normal(3), pose.standard_normal(3)
    ini = d["initial"]
    ini["position"] = [float(x) + dispersion.position_sigma * float(e) for x, e in zip(ini["position"], dp)]
    att = [float(x) + dispersion.attitude_sigma * float(e) for x, e in zip(ini["attitude"], da)]
    att[1] = min(max(att[1], -THETA_LIMIT), THETA_LIMIT)
    ini["attitude"] = att
    return Mission.model_validate(d)


def _parameters(mission: Mission) -> dict[str, Any]:
    """The values that a draw may change, at their mission paths (columns of results.csv)."""
    d = resolved_mission_dict(mission)
    out = {f"vehicle.{k}": d["vehicle"][k] for k in VEHICLE_PARAMS}
    for axis in AXES:
        part = d["disturbance"]["axes"][axis]
        out[f"disturbance.axes.{axis}.bias"] = part["bias"]
        for j, sn in enumerate(part["sinusoids"]):
            out[f"disturbance.axes.{axis}.sinusoids.{j}.amplitude"] = sn["amplitude"]
            out[f"disturbance.axes.{axis}.sinusoids.{j}.phase"] = sn["phase"]
    for name in ("position", "attitude"):
        for j, x in enumerate(d["initial"][name]):
            out[f"initial.{name}.{j}"] = x
    return out
