"""The content of summary.json (:func:`summarise`): status, steady-state and peak
figures, effort, convergence, and the metrics of each kind of mission."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from auvpf.core import output

__all__ = ["STEADY_FRACTION", "CONVERGED_MARGIN", "SUMMARY_KEYS", "INPUT", "summarise"]

STEADY_FRACTION = output.STEADY_FRACTION
"""The steady-state window is the last 40 % of the requested duration."""


CONVERGED_MARGIN = 0.3
"""m: a run has converged when, over the steady window, the vehicle stays within
delta_e + CONVERGED_MARGIN of the path and d_e within delta_e + CONVERGED_MARGIN (d_e
settles near delta_e by design, 13.42): 0.5 m with delta_e = 0.2 m, the tolerance
within which a waypoint counts as visited."""


INPUT = "INPUT"
"""The placeholder of an input's name (tau_u, tau_p, tau_q, tau_r) in :data:`SUMMARY_KEYS`."""

_TAUS = (("tau_u", "N", "N^2 s", "surge force"), ("tau_p", "N m", "N^2 m^2 s", "roll moment"),
         ("tau_q", "N m", "N^2 m^2 s", "pitch moment"), ("tau_r", "N m", "N^2 m^2 s", "yaw moment"))  # fmt: skip
_WINDOW = "over the steady window (t >= steady.from_t)"

SUMMARY_KEYS: tuple[tuple[str, str, str], ...] = (
    ("mission", "text", "the mission's name"),
    ("controller", "text", "the controller that ran: the mission's `controller`, or --controller"),
    ("status", "text", "`ok`, `failed` (a run-time guard stopped the run) or `interrupted` (Ctrl-C, SIGTERM)"),
    ("reason", "text", "why the run failed or stopped; empty when ok"),
    ("t_end", "s", "the time of the last saved sample"),
    ("steps", "count", "integration steps taken (adaptive methods: accepted steps)"),
    ("wall_time_s", "s", "the simulation's wall-clock time"),
    ("integration.method", "text", "the integrator: rk4, dopri5 or bs3"),
    ("integration.steps", "count", "accepted steps"),
    ("integration.rejected_steps", "count", "steps rejected by the error control (0 for rk4)"),
    ("integration.step_min_s", "s", "the smallest step taken (rk4: the step)"),
    ("integration.step_max_s", "s", "the largest step taken (rk4: the step)"),
    ("steady.from_t", "s", "start of the steady window: t0 + 0.6 duration, the last 40 % of the requested duration; "
     "every steady metric is null when the run stopped before it"),
    ("steady.d_e_max", "m", f"max d_e, the distance to the virtual vessel (13.11), {_WINDOW}"),
    ("steady.d_e_mean", "m", f"time average of d_e {_WINDOW} (trapezoidal rule on every step)"),
    ("steady.gamma1_abs_max", "rad", f"max |gamma1| (13.32) {_WINDOW}"),
    ("steady.gamma2_abs_max", "rad", f"max |gamma2| (13.32) {_WINDOW}"),
    ("steady.phi_abs_max", "rad", f"max |phi|, the roll angle, {_WINDOW}"),
    ("steady.dist_path_max", "m", "max distance from the vehicle to the nearest point of the path (trajectory column "
     "dist_path), over the saved samples of the window"),
    ("steady.dist_path_mean", "m", "mean of dist_path over the saved samples of the window"),
    ("steady.depth_error_abs_max", "m", "max |z - z_c|, z_c the depth of the nearest path point, over the saved "
     "samples of the window; positive below the path"),
    ("steady.depth_error_mean", "m", "mean z - z_c (signed: the bias)"),
    ("steady.depth_error_rms", "m", "root mean square of z - z_c"),
    ("steady.heading_error_abs_max", "rad", "max |psi - chi_c|, chi_c the azimuth of the path's tangent at its "
     "nearest point, wrapped to [-pi, pi); a vehicle that crabs in a current holds one by design"),
    ("steady.heading_error_mean", "rad", "mean psi - chi_c (signed)"),
    ("steady.heading_error_rms", "rad", "root mean square of psi - chi_c"),
    ("converged", "true or false", "the run ended ok and, over the steady window, dist_path_max and d_e_max are both "
     "at most converged_within_m"),
    ("converged_within_m", "m", "delta_e + 0.3 m (CONVERGED_MARGIN): d_e settles near delta_e by design (13.42)"),
    *((f"max_abs_tau.{n}", u, f"max |{n}|, the {what} acting on the plant (after the actuators), over the run")
      for n, u, _, what in _TAUS),
    ("tau_u_peak.value", "N", "the signed applied tau_u at max |tau_u| (the first such state)"),
    ("tau_u_peak.t", "s", "the time of tau_u_peak.value"),
    *((f"peak_times_s.{n}", "s", f"the time of max_abs_tau.{n}") for n, *_ in _TAUS),
    *((f"peak_times_s.{n}", "s", f"the time of steady.{n}{'_max' if n == 'd_e' else '_abs_max'}")
      for n in ("d_e", "gamma1", "gamma2", "phi")),
    ("effort.energy_J", "J", "int |tau_u u| dt over the run, u the surge speed (trapezoidal rule on every step)"),
    *((f"effort.tau_sq_int.{n}", sq, f"int {n}^2 dt over the run") for n, _, sq, _ in _TAUS),
    ("effort.steady.energy_J", "J", f"int |tau_u u| dt {_WINDOW}"),
    *((f"effort.steady.tau_sq_int.{n}", sq, f"int {n}^2 dt {_WINDOW}") for n, _, sq, _ in _TAUS),
    ("effort.steady.power_mean_W", "W", "the steady window's energy over its span"),
    *((f"max_abs_tau_cmd.{n}", u, f"max |{n}| commanded by the controller (missions with actuators only)")
      for n, u, _, _ in _TAUS),
    (f"saturation.{INPUT}.fraction", "fraction", "share of the time run, t_end - t0, that the input spent at a limit "
     "(its command beyond its magnitude limits, or its rate limit active); missions with actuators only"),
    (f"saturation.{INPUT}.longest_s", "s", "the longest stretch at a limit"),
    (f"saturation.{INPUT}.at_end", "true or false", "at a limit at the last state"),
    ("switch_time_s", "s", "when the turn first of section 13.5 handed over to path following; null without one"),
    ("feasibility[].name", "text", "a start condition at t0 (auvpf check shows the same table)"),
    ("feasibility[].equation", "text", "its equation in the chapter"),
    ("feasibility[].value", "unit of the row", "its value at t0"),
    ("feasibility[].limit", "unit of the row", "its limit"),
    ("feasibility[].margin", "unit of the row", "how far it is from its limit (positive: holds)"),
    ("feasibility[].holds", "true or false", "whether it holds"),
    ("feasibility[].unit", "text", "the unit of value, limit and margin (1: dimensionless)"),
    ("feasibility[].role", "text", "required, start, proof, warning, or summary for the start rule as a whole"),
    ("guard", "mapping", "for a failed run, the values involved when the run-time guard stopped it; null otherwise"),
    ("guard.code", "integer", "the guard that tripped (auvpf.core.guards.Guard)"),
    ("guard.what", "text", "what it says"),
    ("guard.t", "s", "when"),
    ("guard.COLUMN", "unit of the column", "the trajectory columns d_e, gamma1, gamma2, theta, phi, u, tau_u (and "
     "tau_u_cmd with actuators) at the last state"),
    ("guard.speed", "m/s", "|v_1| at the last state (the speed and rate guards)"),
    ("guard.rate", "rad/s", "|v_2| at the last state (the speed and rate guards)"),
    ("parking.final_position_error", "m", "|eta_1 - p_p| at the last sample (parking missions)"),
    ("parking.final_pitch_error", "rad", "theta - theta_p at the last sample"),
    ("parking.final_heading_error", "rad", "psi - psi_p wrapped to (-pi, pi] at the last sample"),
    ("parking.final_roll", "rad", "phi at the last sample"),
    ("parking.final_speed", "m/s", "|v_1| at the last sample"),
    ("parking.t", "s", "the time of the last sample"),
    ("waypoints.waypoints[].index", "index", "the waypoint (waypoints missions)"),
    ("waypoints.waypoints[].closest_approach", "m", "the vehicle's closest approach to it, over every step while "
     "the virtual vessel is between its neighbours"),
    ("waypoints.waypoints[].t", "s", "the time of the closest approach"),
    ("waypoints.reached_within_m[]", "m", "per waypoint, the distance within which it counts as reached: "
     "delta_e + 0.3 m, plus with corners: cut the depth R (1/cos(a/2) - 1) by which the arc passes inside it"),
    ("waypoints.not_reached[]", "index", "the waypoints whose closest approach is larger"),
    ("waypoints.in_order", "true or false", "every waypoint reached, at increasing times"),
    ("waypoints.final_distance_to_last", "m", "distance to the last waypoint at the last sample"),
    ("waypoints.end_within_m", "m", "waypoints.end_within; null when unset"),
    ("waypoints.arrived", "true or false", "the run ended within end_within_m of the last waypoint"),
    ("current.model", "text", "constant or gauss_markov (missions with a current)"),
    ("current.mean[]", "m/s", "mean current at the vehicle [north, east, down] over the saved samples"),
    ("current.speed_mean", "m/s", "mean |V_c| at the vehicle over the saved samples"),
    ("current.speed_max", "m/s", "largest |V_c| at the vehicle over the saved samples"),
    ("derived.disturbance.assumed_bound[]", "N (u, v, w), N m (p, q, r)",
     "disturbance.assumed_bound: auto in numbers: the applied bound plus the current's (docs/controller.md 8.4)"),
    ("derived.disturbance.applied[]", "N (u, v, w), N m (p, q, r)", "the applied disturbance's own bound"),
    ("derived.disturbance.current", "mapping", "the envelope, the assumed set, the bounds and their terms"),
    ("derived.start", "mapping", "initial.attitude/velocity: auto in numbers (docs/controller.md 8.5)"),
)  # fmt: skip
"""Every key of summary.json: (dotted path, unit, meaning); ``[]`` marks the entries of a
list, :data:`INPUT` an input's name, COLUMN a trajectory column's. docs/outputs.md is generated from
it, and tests/test_reference.py checks it against the summaries of real runs."""


# --------------------------------------------------------------------------- metrics
def _num(x: Any) -> float | None:
    """A JSON-safe float: None for a missing or non-finite value."""
    x = float(x)
    return x if math.isfinite(x) else None


def _jsonable(x: Any) -> Any:
    """``x`` with numpy scalars and arrays as Python values, non-finite floats as None."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in (x.tolist() if isinstance(x, np.ndarray) else x)]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return _num(x)
    if x is None or isinstance(x, str):
        return x
    return str(x)


def summarise(result: Any) -> dict:
    """The content of summary.json, from a :class:`auvpf.run.simulate.SimResult`: the
    keys of :data:`SUMMARY_KEYS`, where each is defined with its unit.

    ``steady``, ``max_abs_tau``, ``tau_u_peak``, ``peak_times_s``, the waypoints' closest
    approaches and ``effort`` are the running extremes and integrals of ``result.peaks``
    (:func:`auvpf.run.simulate.peak_figures`), kept inside the compiled loop over every
    accepted integration step, not over the saved samples only, so they do not depend on
    ``output_step``. ``steady.dist_path_*`` and the depth and heading errors are over the
    saved samples of the window (:func:`_steady_path_distance`,
    :func:`_steady_path_errors`). ``switch_time_s``, ``feasibility`` and ``guard`` are read
    with defaults (null, [], null) from results that lack them.
    A sampled run (the ``sensing`` key) adds :func:`_sensing_metrics`.
    """
    peaks = result.peaks
    from_t = peaks["steady"]["from_t"]
    steady = {
        **_jsonable(peaks["steady"]),
        **_steady_path_distance(result, from_t),
        **_steady_path_errors(result, from_t),
        **_steady_path_distance(result, from_t, "dist_path_m", "dist_path_believed"),
    }
    return {
        "mission": result.mission.name,
        "controller": result.mission.controller,
        "status": result.status,
        "reason": result.reason,
        "t_end": _num(result.t_end),
        "steps": int(result.steps),
        "wall_time_s": _num(result.wall_time_s),
        "integration": _jsonable(dict(result.integration)),
        "steady": steady,
        "converged": _converged(result.status, steady, result.mission.gains.delta_e),
        "converged_within_m": _num(result.mission.gains.delta_e + CONVERGED_MARGIN),
        "max_abs_tau": _jsonable(peaks["max_abs_tau"]),
        "tau_u_peak": _jsonable(peaks["tau_u_peak"]),
        "peak_times_s": _jsonable(peaks["peak_times_s"]),
        "effort": _jsonable(peaks.get("effort")),
        **({k: _jsonable(peaks[k]) for k in ("max_abs_tau_cmd", "saturation") if k in peaks}),
        "switch_time_s": _num(switch) if (switch := getattr(result, "switch_time", None)) is not None else None,
        "feasibility": _jsonable(list(getattr(result, "feasibility", None) or [])),
        "guard": _jsonable(dict(getattr(result, "guard", None) or {})) if result.status == "failed" else None,
        **_kind_metrics(result),
        **_current_metrics(result),
        **({"derived": _jsonable(result.derived)} if getattr(result, "derived", None) else {}),
        **_sensing_metrics(result),
    }


def _sensing_metrics(result: Any) -> dict:
    """``sensing`` of :func:`summarise` (:func:`auvpf.run.simulate.sensing_figures`):
    ``preset``, ``control_rate`` (Hz), ``delay`` (s), ``seed``, and per group
    (``position``, ``attitude``, ``velocity``, ``angular_rate``) its update ``rate`` (Hz;
    null: exact, the truth at every tick), ``updates`` received, ``lost`` and
    ``lost_fraction``. Such a run also has in ``steady``, besides ``dist_path_*``,
    ``dist_path_believed_max`` and ``dist_path_believed_mean`` (m): the same distance
    from the measured position (trajectory column ``dist_path_m``), the distance the
    vehicle believes. Empty for a continuous run."""
    sensing = getattr(result, "sensing", None)
    return {} if sensing is None else {"sensing": _jsonable(sensing)}


def _current_metrics(result: Any) -> dict:
    """``current`` of :func:`summarise`: empty for a run in still water."""
    spec = getattr(result.mission, "current", None)
    if spec is None:
        return {}
    vc = np.stack([_column(result, f"current_{a}") for a in "xyz"], axis=1)
    speed = np.linalg.norm(vc, axis=1)
    return {"current": {
        "model": spec.model,
        "mean": [_num(v) for v in vc.mean(axis=0)] if len(vc) else None,
        "speed_mean": _num(speed.mean()) if len(vc) else None,
        "speed_max": _num(speed.max()) if len(vc) else None,
    }}  # fmt: skip


def _column(result: Any, name: str) -> np.ndarray:
    """The trajectory column ``name`` (a view, no copy)."""
    return result.trajectory[:, list(result.columns).index(name)]


def _steady_path_distance(result: Any, from_t: float, column: str = "dist_path", key: str = "dist_path") -> dict:
    """``dist_path_max`` and ``dist_path_mean`` (m) over the saved samples with
    t >= from_t (a round-off of 1e-9 relative allowed); null when there is none. Of the
    trajectory column ``column`` under the names ``key``_max, ``key``_mean; empty when
    the run has no such column (``dist_path_m``: a sampled run only)."""
    if column not in result.columns:
        return {}
    t = _column(result, "t")
    window = t >= from_t - 1e-9 * max(1.0, abs(from_t))
    dist = _column(result, column)[window]
    return {
        f"{key}_max": _num(np.max(dist)) if dist.size else None,
        f"{key}_mean": _num(np.mean(dist)) if dist.size else None,
    }


def _steady_path_errors(result: Any, from_t: float) -> dict:
    """Over the saved samples with t >= from_t (as :func:`_steady_path_distance`), the
    depth error z - z_c (m) and the heading error psi - chi_c (rad) against the nearest
    path point (:data:`auvpf.run.simulate.PATH_ERROR_COLUMNS`): ``*_abs_max``, ``*_mean``
    (signed: the bias) and ``*_rms``; null when there is no sample (or no such errors)."""
    errors = getattr(result, "path_errors", None)
    names = ("depth_error", "heading_error")
    out: dict = {}
    t = _column(result, "t")
    window = t >= from_t - 1e-9 * max(1.0, abs(from_t))
    for j, name in enumerate(names):
        e = errors[window, j] if errors is not None and len(errors) == len(t) else np.zeros(0)
        some = e.size > 0
        out[f"{name}_abs_max"] = _num(np.max(np.abs(e))) if some else None
        out[f"{name}_mean"] = _num(np.mean(e)) if some else None
        out[f"{name}_rms"] = _num(np.sqrt(np.mean(e * e))) if some else None
    return out


def _converged(status: str, steady: dict, delta_e: float) -> bool:
    """The run converged: it ended ``ok`` and over the steady window both the distance to
    the path (dist_path) and d_e stayed within delta_e + :data:`CONVERGED_MARGIN`."""
    limit = delta_e + CONVERGED_MARGIN
    values = (steady["dist_path_max"], steady["d_e_max"])
    return status == "ok" and all(v is not None and v <= limit for v in values)


def _kind_metrics(result: Any) -> dict:
    kind = getattr(result.mission, "kind", "path_following")
    if kind == "path_following" or not len(result.trajectory):
        return {}
    from auvpf.run import missions

    if kind == "parking":
        return {"parking": _jsonable(missions.parking_metrics(result))}
    return {"waypoints": _jsonable(missions.waypoint_metrics(result))}
