"""The content of summary.json (:func:`summarise`): status, steady-state and peak
figures, effort, convergence, and the metrics of each kind of mission."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from auvpf.core import output

__all__ = ["STEADY_FRACTION", "CONVERGED_MARGIN", "summarise"]

STEADY_FRACTION = output.STEADY_FRACTION
"""The steady-state window is the last 40 % of the requested duration."""


CONVERGED_MARGIN = 0.3
"""m: a run has converged when, over the steady window, the vehicle stays within
delta_e + CONVERGED_MARGIN of the path and d_e within delta_e + CONVERGED_MARGIN (d_e
settles near delta_e by design, 13.42): 0.5 m with delta_e = 0.2 m, the tolerance
within which a waypoint counts as visited."""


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
    """The content of summary.json, from a :class:`auvpf.run.simulate.SimResult`.

    Keys:

    * ``mission``, ``status`` (``"ok"``, ``"failed"`` or ``"interrupted"``), ``reason``
      (``""`` when ok),
      ``t_end`` (s, ``result.t_end``: the time of the last saved sample), ``steps``
      (integration steps taken; adaptive methods: accepted steps), ``wall_time_s`` (s,
      ``result.wall_time_s``: the simulation's wall time).
    * ``integration``: ``method`` (``rk4``, ``dopri5`` or ``bs3``), ``steps``,
      ``rejected_steps`` (0 for rk4), ``step_min_s`` and ``step_max_s`` (s, the smallest
      and largest step taken; rk4: the step).
    * ``steady``, ``max_abs_tau``, ``tau_u_peak``, ``peak_times_s``: the running extremes
      of ``result.peaks`` (:func:`auvpf.run.simulate.peak_figures`), kept inside the compiled
      loop over every accepted integration step, not over the saved samples only, so
      they do not depend on ``output_step``:

      - ``steady``: over the states with ``t >= from_t``, where
        ``from_t = t0 + (1 - 0.4) * duration`` (s) is the start of the last 40 % of the
        *requested* duration (a round-off of 1e-9 relative is allowed); a failed run may
        stop before ``from_t``: then every metric below is null. ``d_e_max``, m: max d_e,
        the distance to the virtual vessel (13.11); ``d_e_mean``, m: the time average of
        d_e over the window, by the trapezoidal rule on every step; ``gamma1_abs_max``,
        ``gamma2_abs_max``, rad: max |gamma1|, |gamma2| (13.32); ``phi_abs_max``, rad:
        max |phi|, the roll angle. Besides these, over the *saved samples* of the window
        (:func:`_steady_path_distance`): ``dist_path_max``, ``dist_path_mean``, m, the max
        and mean of the distance from the vehicle to the nearest point of the path
        (trajectory column ``dist_path``); and, against that nearest point p_c of the
        path (:func:`_steady_path_errors`), the depth error z - z_c (m, positive below
        the path) and the heading error psi - chi_c (rad, wrapped to [-pi, pi), chi_c the
        azimuth of the path's tangent at p_c): ``depth_error_abs_max``,
        ``depth_error_mean`` (signed), ``depth_error_rms``, and the same for
        ``heading_error``. These mean the same for every controller.
      - ``max_abs_tau``: max |tau_u| (N), |tau_p| (roll), |tau_q| (pitch), |tau_r| (yaw),
        N m, over the run (null if no state counted), of the inputs that act on the
        plant (after the actuators; without the ``actuators`` key, the commands).
      - ``tau_u_peak``: ``value`` (N), the signed applied tau_u at max |tau_u| (the first
        such state), and ``t`` (s), its time.
      - with the ``actuators`` key only: ``max_abs_tau_cmd``, the same maxima of the
        controller's commands; ``saturation``: per input, ``fraction`` (of the time run,
        t_end - t0, that the input spent at a limit: its command beyond its magnitude
        limits or its rate limit active, auvpf.actuators; each interval between accepted
        integration steps counted by the state at its start), ``longest_s`` (s, the
        longest stretch at a limit) and ``at_end`` (at a limit at the last state).
      - ``peak_times_s``: the time (s) of each maximum: ``tau_u``, ``tau_p``, ``tau_q``,
        ``tau_r`` of ``max_abs_tau``, and ``d_e``, ``gamma1``, ``gamma2``, ``phi`` of
        ``steady``.
    * ``effort``: the control effort of the inputs the plant receives, integrals by the
      trapezoidal rule over every accepted integration step (compiled loop):
      ``energy_J`` = int |tau_u u| dt (J), ``tau_sq_int`` = int tau_i^2 dt per input
      (``tau_u`` N^2 s; ``tau_p``, ``tau_q``, ``tau_r`` N^2 m^2 s) over the run, and
      ``steady``: the same over the steady window with ``power_mean_W`` (W), its energy
      over its span (:func:`auvpf.run.simulate.peak_figures`).
    * ``converged``: true when the run ended ``ok`` and over the steady window
      ``dist_path_max`` and ``d_e_max`` are both at most ``converged_within_m`` =
      delta_e + :data:`CONVERGED_MARGIN` (m); false otherwise (also when the run stopped
      before the window).
    * ``switch_time_s``: when the turn-first manoeuvre of section 13.5 handed over to
      path following (s), null if the run started by following the path (or never
      switched).
    * ``feasibility``: the start conditions evaluated at t0, a list of mappings with
      ``name``, ``equation``, ``value``, ``limit``, ``margin`` and ``holds``.
    * ``guard``: for a failed run, the values involved when the run-time guard stopped
      it (``result.guard``); null otherwise.

    * ``parking`` (parking missions, :func:`auvpf.run.missions.parking_metrics`): at the last
      sample, ``final_position_error`` |eta1 - p_p| (m), ``final_pitch_error``
      theta - theta_p and ``final_heading_error`` psi - psi_p wrapped to (-pi, pi] (rad),
      ``final_roll`` (rad), ``final_speed`` |v1| (m/s) and ``t`` (s).
    * ``waypoints`` (waypoints missions, :func:`auvpf.run.missions.waypoint_metrics`): for each
      waypoint its ``index``, ``closest_approach`` (m) and the time ``t`` (s) of it, sought
      while the virtual vessel is between the neighbouring waypoints; ``in_order``,
      ``final_distance_to_last`` (m), ``end_within_m`` (``waypoints.end_within``, m, null
      when unset) and ``arrived`` (the run ended there, status ok).

    * ``current`` (missions with a ``current``): the ocean current at the vehicle over the
      saved samples (trajectory columns ``current_x``, ``current_y``, ``current_z``):
      ``model``, ``mean`` [north, east, down] (m/s), ``speed_mean`` and ``speed_max``, the
      mean and largest |V_c| (m/s).

    * ``derived`` (values derived by :func:`auvpf.run.currents.derive`): ``disturbance``
      (``applied``, ``current``: envelope, set, ``bounds`` and ``terms``; ``assumed_bound``,
      N and N m) and ``start`` (``attitude``, ``velocity``; docs/controller.md 8.4, 8.5).

    The last three are read with defaults (null, [], null) from results that lack them.
    """
    peaks = result.peaks
    from_t = peaks["steady"]["from_t"]
    steady = {
        **_jsonable(peaks["steady"]),
        **_steady_path_distance(result, from_t),
        **_steady_path_errors(result, from_t),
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
    }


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


def _steady_path_distance(result: Any, from_t: float) -> dict:
    """``dist_path_max`` and ``dist_path_mean`` (m) over the saved samples with
    t >= from_t (a round-off of 1e-9 relative allowed); null when there is none."""
    t = _column(result, "t")
    window = t >= from_t - 1e-9 * max(1.0, abs(from_t))
    dist = _column(result, "dist_path")[window]
    return {
        "dist_path_max": _num(np.max(dist)) if dist.size else None,
        "dist_path_mean": _num(np.mean(dist)) if dist.size else None,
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
