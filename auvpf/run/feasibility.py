"""Feasible starts (sections 13.4 and 13.5): the conditions at t0, s(t0) = 'auto', and
whether the run begins with the turn-first manoeuvre.

Conditions evaluated at t0 (:func:`start_conditions`), each with its value, its limit
and its margin (positive when it holds):

* (13.40) d_e >= d_e*, a_e >= a_e*, |gamma1| < pi/2, |gamma2| < pi/2;
* (13.45) |gamma| < pi/2, gamma = arccos(a1/d_e) (13.16);
* (13.2)  |theta| < pi/2 (J2 is singular there);
* (13.77) sigma2 > 2 k1, delta_e >= d_e* + rho_u/k1, and
          d_e(t0) >= alpha_u/(sigma2/2 - k1) + delta_e - rho_u; with the gains key
          u_approach_max the second with kappa k1 (:func:`approach_slope`,
          docs/controller.md section 4.16);
* (13.93) sqrt(|eta_2gamma|^2 + lambda_max(M2)|v2~|^2 + sum_i |theta~_i|^2/gamma_i)
          + sqrt(2 rho1/sigma1) < arccos(0.5);
* (13.95) a_e(t0) >= a_e^0;
* the start rule used to decide the turn (docs/controller.md): |(phi, gamma1, gamma2)|
  <= delta_0, a1 > 0, a_e >= a_e^0, |theta| < pi/2 - margin.

(13.77) and (13.93) are the proof's sufficient conditions. Their constants are taken
over the box in which every plant parameter lies within (1 -+ spread) times nominal
(``gains.bound_spread``): m11_min = (1 - spread) m11 and d11_min = (1 - spread) d11 in
sigma2 (13.72), lambda_max(M2) = (1 + spread) max(m44, m55, m66) and
lambda_min(D20 + K3) = min_j ((1 - spread) d_jj + k3j) in sigma1 (13.66).

rho1 and rho2 (13.66, 13.72) must bound 1/2 theta~^T Gamma^-1 theta~ for all time.
The projection (13.52) keeps every estimate in |theta^_i| <= omega_M,i + mu_i, and the
premise of 13.52 is |theta_i| <= omega_M,i, so |theta~_i| <= 2 omega_M,i + mu_i at every
t >= t0: :func:`rho_bounds` takes that worst case,
rho = 1/2 sum_i (2 omega_M,i + mu_i)^2/gamma_i + 0.2785 sum_i epsilon_i.
The terms at t0 (V2(t0) in alpha_u of 13.74, the sum in 13.93) need theta~(t0), which the
controller cannot know: they are evaluated as if the nominal vehicle were the truth,
theta~(t0) = nominal - theta^(t0). All are reported, not enforced: a run starts whenever
the start rule holds.

The premise of the projection, reported as two warning rows (:func:`premise_conditions`):
the mission's plant parameters and the bounds of its applied disturbance lie in that box
about ``nominal_vehicle`` and the controller's tau_E^max (13.9), and every true theta_i
lies within its omega_M,i. A plant outside the box is a warning, not a refusal: the run
still starts, without the proof's guarantee."""

from __future__ import annotations

import math

import numpy as np

from auvpf.actuators.limited import A_EX, A_UF, N_ACT_STATES, saturate
from auvpf.config import AXES
from auvpf.controllers import CONTROLLERS
from auvpf.controllers.do_pan.control import Gains
from auvpf.controllers.do_pan.parameters import BOX_KEYS, N1, N2, N3, N4, NTH, TAU_MAX_KEYS, theta_nominal
from auvpf.controllers.interface import AAE, ACG, ADE, AG1, AG2, AUD, AVT1, AVT3, FOLLOW, TURN
from auvpf.core.closed_loop import evaluate
from auvpf.core.guards import ARRIVED, Guard, _guard, start_ok
from auvpf.core.records import Problem
from auvpf.layout import THETA_EXPR, THETA_NAMES, VEHICLE_KEYS, X_S, X_TH

__all__ = [
    "ROLES",
    "approach_slope",
    "start_conditions",
    "rho_bounds",
    "premise_conditions",
    "choose_s",
    "nearest_s",
    "prepare",
    "format_conditions",
    "verdict",
    "start_failure",
]

_TANH_BOUND = 0.2785  # |x| - x tanh(x/eps) <= 0.2785 eps (text after 13.64)


ROLES = {
    "required": "the controller is defined only where it holds: a run stops at once without it",
    "start": "part of the start rule: without it the run turns first, surge off (section 13.5)",
    "proof": "a sufficient condition of the chapter's proof: a run does not need it",
    "warning": "the premise of the projection (13.52), on which the proof's guarantee rests: a run does not need it",
}
"""What a run needs of a condition (its ``role``), as ``auvpf check`` explains it. A
condition with role ``summary`` sums up others (the start rule) and is not a row of the
table; its outcome is the first phase."""


def _cond(name: str, equation: str, value: float | None, limit: float, margin: float | None,
          unit: str = "", role: str | None = None) -> dict:  # fmt: skip
    """One condition: ``value`` against ``limit`` (both in ``unit``), ``margin`` the signed
    distance to the limit; ``role`` a key of :data:`ROLES` (or ``summary``). It holds when
    ``margin`` > 0, or >= 0 for a condition whose relation (the first in ``name``) is
    ``>=`` or ``<=``: a_e(t0) = a_e^0 meets (13.95), as the start rule
    (:func:`auvpf.core.guards.start_ok`) counts it."""
    relation = next((op for op in name.split() if op in ("<", ">", "<=", ">=")), "<")
    closed = relation in ("<=", ">=")
    holds = margin is not None and math.isfinite(margin) and (margin >= 0.0 if closed else margin > 0.0)
    clean = lambda v: None if v is None or not math.isfinite(v) else float(v)  # noqa: E731
    return {"name": name, "equation": equation, "value": clean(value), "limit": clean(limit),
            "margin": clean(margin), "holds": bool(holds), "unit": unit, "role": role}  # fmt: skip


def approach_slope(k1: float, delta_e: float, u_max: float) -> float:
    """kappa of docs/controller.md section 4.16: with the bounded approach term U tanh(k1
    d~_e/U) of u_d (``u_max`` = U > 0, m/s; controller.approach_term), the term is at least
    kappa times the printed k1 d~_e in magnitude for -delta_e <= d~_e < 0, kappa =
    tanh(k1 delta_e/U)/(k1 delta_e/U) <= 1, so (13.75)-(13.77) hold there with kappa k1 in
    place of k1. 1.0 without the bound (U = 0: 13.42 as printed) or when k1 delta_e = 0."""
    if u_max <= 0.0:
        return 1.0
    a = k1 * delta_e / u_max
    return 1.0 if a == 0.0 else math.tanh(a) / a


def _eta_norm(x: np.ndarray, aux: np.ndarray) -> float:
    return math.sqrt(x[3] ** 2 + aux[AG1] ** 2 + aux[AG2] ** 2)


def start_conditions(prob: Problem, mission) -> list[dict]:
    """Every condition of the module docstring at (t0, x0)."""
    x = prob.x0
    _, aux, _ = evaluate(prob, prob.t0, x, phase=FOLLOW)
    gd, g = prob.guards, mission.gains
    de, ae, g1, g2 = aux[ADE], aux[AAE], aux[AG1], aux[AG2]
    cg = aux[ACG]
    half = 0.5 * math.pi
    out = [
        _cond("d_e >= d_e*", "13.40", de, gd.de_star, de - gd.de_star, "m", "required"),
        _cond("a_e >= a_e*", "13.40", ae, gd.ae_star, ae - gd.ae_star, "m", "required"),
        _cond("|gamma1| < pi/2", "13.40", abs(g1), half, half - abs(g1), "rad", "start"),
        _cond("|gamma2| < pi/2", "13.40", abs(g2), half, half - abs(g2), "rad", "start"),
    ]
    gam = math.acos(max(-1.0, min(1.0, cg)))
    out.append(_cond("|gamma| < pi/2", "13.45", gam, half, half - gam, "rad", "start"))
    out.append(_cond("|theta| < pi/2", "13.2", abs(x[4]), half, half - abs(x[4]), "rad", "required"))

    # --- (13.77); theta~(t0) = nominal - theta^(t0), rho2 over the projection's set
    spread = g.bound_spread
    nom = mission.nominal
    err = prob.nominal - x[X_TH : X_TH + NTH]
    w = err**2 / _gammas(prob.gains)
    s12 = float(w[: N1 + N2].sum())
    s34 = float(w[N1 + N2 :].sum())
    rho1, rho2 = rho_bounds(prob, mission)
    k1, delta = prob.gains.k1, prob.gains.delta_e
    sigma2 = min(1.0, 2.0 * (g.c1 + (1 - spread) * nom.d11) / ((1 - spread) * nom.m11))  # (13.72)
    rho_u = math.sqrt(2.0 * rho2 / sigma2)  # (13.74)
    out.append(_cond("sigma2 > 2 k1", "13.77", sigma2, 2 * k1, sigma2 - 2 * k1, "1/s", "proof"))
    kappa = approach_slope(k1, delta, prob.gains.u_approach_max)
    if kappa == 1.0:
        out.append(_cond("delta_e >= d_e* + rho_u/k1 (rho2 over the projection set)", "13.77", delta,
                         gd.de_star + rho_u / k1, delta - gd.de_star - rho_u / k1, "m", "proof"))  # fmt: skip
    else:  # the bounded approach term (docs/controller.md 4.16): slope kappa k1 below delta_e
        need = gd.de_star + rho_u / (kappa * k1)
        out.append(_cond("delta_e >= d_e* + rho_u/(kappa k1) (u_approach_max; rho2 over the projection set)", "13.77",
                         delta, need, delta - need, "m", "proof"))  # fmt: skip
    if cg > 0.0 and sigma2 > 2 * k1:
        ut = x[6] - aux[AUD]
        v2 = 0.5 * nom.m11 * ut * ut + 0.5 * s12  # (13.69)
        alpha_u = math.sqrt(2.0 * v2)  # (13.74)
        need = alpha_u / (0.5 * sigma2 - k1) + delta - rho_u
        out.append(_cond("d_e(t0) >= alpha_u/(sigma2/2 - k1) + delta_e - rho_u", "13.77", de, need, de - need,
                         "m", "proof"))  # fmt: skip
    else:
        out.append(_cond("d_e(t0) >= alpha_u/(sigma2/2 - k1) + delta_e - rho_u", "13.77", de, math.nan, None,
                         "m", "proof"))  # fmt: skip

    # --- (13.93)
    m2max = (1 + spread) * max(nom.m44, nom.m55, nom.m66)
    sigma1 = _sigma1(mission)
    vt = aux[AVT1 : AVT3 + 1]
    eta = _eta_norm(x, aux)
    lhs = math.sqrt(eta**2 + m2max * float(vt @ vt) + s12 + s34) + math.sqrt(2.0 * rho1 / sigma1)
    lim = math.acos(0.5)
    # sqrt(|eta_2gamma|^2 + lambda_max(M2)|v2~|^2 + sum theta~^2/gamma) + sqrt(2 rho1/sigma1)
    out.append(_cond("bound on |eta_2gamma(t)| < arccos(0.5) (rho1 over the projection set)", "13.93", lhs, lim,
                     lim - lhs, "rad", "proof"))  # fmt: skip
    out.append(_cond("a_e(t0) >= a_e^0", "13.95", ae, gd.ae0, ae - gd.ae0, "m", "start"))
    # --- the start rule (section 13.5)
    out.append(
        _cond("|(phi, gamma1, gamma2)| <= delta_0", "13.93, section 13.5", eta, gd.cone, gd.cone - eta, "rad", "start")
    )
    ok = bool(start_ok(x, aux, gd))
    out.append({"name": "start rule: path following may start", "equation": "section 13.5",
                "value": None, "limit": None, "margin": None, "holds": ok, "unit": "", "role": "summary"})  # fmt: skip
    return out + premise_conditions(prob, mission)


def _gammas(gains: Gains) -> np.ndarray:
    """The adaptation gain of every estimate (Gamma_1..Gamma_4 of 13.49, 13.60)."""
    return np.concatenate([
        np.full(N1, gains.gamma_theta1), np.full(N2, gains.gamma_theta2), np.full(N3, gains.gamma_theta3),
        np.full(N4, gains.gamma_theta4),
    ])  # fmt: skip


def _sigma1(mission) -> float:
    """sigma1 of (13.66), 1/s: min(1, 2 lambda_min(K2), 2 lambda_min(D20 + K3)/lambda_max(M2)),
    with the smallest damping and the largest inertia of the box (module docstring)."""
    g, nom, spread = mission.gains, mission.nominal, mission.gains.bound_spread
    m2max = (1 + spread) * max(nom.m44, nom.m55, nom.m66)
    d20k3 = min((1 - spread) * d + k for d, k in zip((nom.d44, nom.d55, nom.d66), g.K3, strict=True))
    return min(1.0, 2.0 * min(g.K2), 2.0 * d20k3 / m2max)


def rho_bounds(prob: Problem, mission) -> tuple[float, float]:
    """(rho1, rho2) of (13.66) and (13.72), in the units of V1 (13.63) and V2 (13.69), from
    the worst case over the set that the projection (13.52) keeps: |theta~_i| <=
    2 omega_M,i + mu_i for all t (module docstring); rho1 over theta3, theta4 and
    epsilon_4, rho2 over theta1, theta2 and epsilon_2."""
    g = mission.gains
    w = (2.0 * prob.bound + prob.mu) ** 2 / _gammas(prob.gains)
    n12 = N1 + N2
    rho1 = 0.5 * float(w[n12:].sum()) + _TANH_BOUND * float(np.sum(g.epsilon_4))  # (13.66)
    rho2 = 0.5 * float(w[:n12].sum()) + _TANH_BOUND * float(np.sum(g.epsilon_2))  # (13.72)
    return rho1, rho2


def _true_box_values(mission) -> tuple[dict[str, float], dict[str, float]]:
    """The constants of controller.BOX_KEYS: (the plant's, with the bounds of the applied
    disturbance; the controller's nominal ones, with its tau_E^max)."""
    axes = mission.disturbance_axes()
    true = {k: float(getattr(mission.vehicle, k)) for k in VEHICLE_KEYS}
    true.update(zip(TAU_MAX_KEYS, (axes[a].bound() for a in AXES), strict=True))
    nominal = {k: float(getattr(mission.nominal, k)) for k in VEHICLE_KEYS}
    nominal.update(zip(TAU_MAX_KEYS, (float(b) for b in mission.disturbance_bound()), strict=True))
    return true, nominal


def premise_conditions(prob: Problem, mission) -> list[dict]:
    """The premise |theta_i| <= omega_M,i of the projection (13.52), for the mission's true
    plant: two warning rows (role "warning", dimensionless values), each naming its worst
    entry. (1) Every constant of the box (plant parameter or disturbance bound) within
    nominal x [1 - spread, 1 + spread]: value max |c/c_nominal - 1|, limit the spread.
    (2) Every true theta_i (the plant's, with the applied disturbance's bounds) within its
    bound: value max |theta_i|/omega_M,i, limit 1. (1) implies (2); (2) can hold without (1)."""
    spread = mission.gains.bound_spread
    true, nominal = _true_box_values(mission)

    def deviation(k: str) -> float:
        if nominal[k] == 0.0:
            return 0.0 if true[k] == 0.0 else math.inf
        return abs(true[k] / nominal[k] - 1.0)

    dev = {k: deviation(k) for k in BOX_KEYS}
    kmax = max(BOX_KEYS, key=lambda k: dev[k])
    theta = np.abs(theta_nominal(true, [true[k] for k in TAU_MAX_KEYS]))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(prob.bound > 0.0, theta / prob.bound, np.where(theta > 0.0, np.inf, 0.0))
    i = int(np.argmax(ratio))
    return [
        {**_cond(f"plant and disturbance bounds within nominal +-{spread:g} "
                 f"({'worst: ' + kmax if dev[kmax] > 0.0 else 'plant = nominal'})", "13.52, premise",
                 dev[kmax], spread, spread - dev[kmax]), "unit": "1", "role": "warning"},
        {**_cond(f"|theta_i| <= omega_M,i for every true theta_i (worst: {THETA_NAMES[i]} = {THETA_EXPR[i]})",
                 "13.52, premise", float(ratio[i]), 1.0, 1.0 - float(ratio[i])), "unit": "1", "role": "warning"},
    ]  # fmt: skip


def choose_s(prob: Problem, mission) -> float:
    """``initial.s: auto`` (section 13.5): among the s of the search window
    (:func:`auvpf.run.missions.search_window`) whose path point lies inside the vehicle's
    feasible cone, |(phi, gamma1, gamma2)| <= delta_0, ahead of it (a1 > 0, 13.45), at a_e >= a_e^0,
    the one nearest the vehicle (smallest d_e, hence the mildest start: u_d = k1 (d_e - delta_e)
    (13.42)). If no point of the window is inside the cone, the s at a_e >= a_e^0 that the
    vehicle heads towards best (smallest |(phi, gamma1, gamma2)|, behind it if need be; of
    points as good, such as those of a line through the vehicle, the farthest): the run
    then turns first. A grid of 401 points,
    refined around the choice."""
    from auvpf.run.missions import mission_path, search_window

    mp = mission_path(mission)
    lo, hi = search_window(mission, mp, prob.x0[0:3])
    x = prob.x0.copy()
    cone = prob.guards.cone

    def measure(s: float) -> tuple[float, float, float]:
        x[X_S] = s
        _, aux, _ = evaluate(prob, prob.t0, x, phase=TURN)
        # a start at all: d_e > d_e* (13.40), a_e >= a_e^0 (13.95); the turn may start there
        if not (aux[ADE] > prob.guards.de_star and aux[AAE] >= prob.guards.ae0):
            return math.inf, math.inf, 0.0
        # path following may start at once only ahead of the vehicle, a1 > 0 (13.45)
        return _eta_norm(x, aux), float(aux[ADE]), float(aux[ACG] > 0.0)

    def pick(grid: np.ndarray) -> float:
        eta, de, ahead = np.array([measure(s) for s in grid]).T
        inside = (eta <= cone) & (ahead > 0.0)
        if inside.any():
            return float(grid[np.flatnonzero(inside)[np.argmin(de[inside])]])
        # the best heading; among points as good (collinear ones), the farthest: room to turn
        best = np.flatnonzero(eta <= eta.min() + 1e-9)
        return float(grid[best[np.argmax(de[best])]])

    grid = np.linspace(lo, hi, 401)
    s0 = pick(grid)
    step = grid[1] - grid[0]
    return pick(np.linspace(max(lo, s0 - step), min(hi, s0 + step), 201))


def nearest_s(mission, position: np.ndarray) -> float:
    """The s of the point of the path nearest ``position`` (m): on the parking approach
    line the vehicle's own coordinate along it, (p - p_p) . e_p; on the other paths the
    nearest of a grid over the search window of :func:`auvpf.run.missions.search_window`
    (which starts at the nearest point of a helix, a line or the waypoint chain)."""
    from auvpf.run.missions import _nearest_s, mission_path, search_window

    mp = mission_path(mission)
    if mission.kind == "parking":
        return float(np.dot(np.asarray(position) - np.asarray(mp.end_point), mp.prm[3:6]))
    lo, hi = search_window(mission, mp, position)
    s0 = _nearest_s(mp.kind, mp.prm, np.asarray(position), lo, hi)
    step = (hi - lo) / 4000
    return _nearest_s(mp.kind, mp.prm, np.asarray(position), max(lo, s0 - step), min(hi, s0 + step))


def prepare(prob: Problem, mission) -> tuple[Problem, list[dict]]:
    """Choose s(t0) (if 'auto') and the first phase; return the problem and the start
    conditions at t0. A controller outside the chapter's region of definition (its
    registry entry's ``chapter`` is false: alos_pid, :mod:`auvpf.controllers.alos_pid`):
    s(t0) = 'auto' is the nearest point of the path in the search window
    (:func:`nearest_s`), the run follows the path from t0 (no section 13.5 turn), and
    the chapter's start conditions do not apply (none)."""
    alos = not CONTROLLERS[mission.controller].chapter
    if mission.initial.s == "auto":
        x0 = prob.x0.copy()
        x0[X_S] = nearest_s(mission, prob.x0[0:3]) if alos else choose_s(prob, mission)
        prob = prob._replace(x0=x0)
    if alos:
        phase = FOLLOW
    else:
        _, aux, _ = evaluate(prob, prob.t0, prob.x0, phase=FOLLOW)
        phase = FOLLOW if start_ok(prob.x0, aux, prob.guards) else TURN
    prob = prob._replace(phase0=phase)
    am = prob.act
    if am.offset >= 0:
        # the actuator states start at the first commands, within their limits: the
        # actuators have been delivering the command before t0 (docs/controller.md, Actuators)
        ev = evaluate(prob, prob.t0, prob.x0, phase=phase)
        x0 = prob.x0.copy()
        x0[am.offset : am.offset + N_ACT_STATES] = saturate(am, ev.tau, float(ev.act[A_UF]))
        prob = prob._replace(x0=x0)
    if am.aw_offset >= 0:
        # the anti-windup filter starts at the saturation measure of t0 (its steady value)
        x0 = prob.x0.copy()
        x0[am.aw_offset : am.aw_offset + N_ACT_STATES] = evaluate(prob, prob.t0, x0, phase=phase).act[A_EX : A_EX + 4]
        prob = prob._replace(x0=x0)
    return prob, [] if alos else start_conditions(prob, mission)


def format_conditions(conditions: list[dict], prob: Problem, mission) -> str:
    """The conditions as a table for ``auvpf check`` (one row per condition, driven by
    the fields of each: equation, name, value, limit, unit, margin, holds, role), what
    each role means, s(t0) and the first phase, then a one-line verdict. ``holds`` reads
    ``-`` where a condition has no limit (it could not be evaluated)."""

    def num(v):
        return "-" if v is None else f"{v:.6g}"

    rows = [("equation", "condition", "value", "limit", "unit", "margin", "holds", "role")]
    table = [c for c in conditions if c.get("role") != "summary"]
    if not CONTROLLERS[mission.controller].chapter:
        chapters = "/".join(k.name for k in CONTROLLERS.values() if k.chapter)
        rows = [(f"controller {mission.controller}: the chapter's start conditions (13.40-13.95) are {chapters}'s and "
                 "do not apply; it follows the path from t0 (docs/controller.md section 10.4)",)]  # fmt: skip
    for c in table:
        holds = "-" if c["limit"] is None else ("yes" if c["holds"] else "no")
        rows.append((c["equation"], c["name"], num(c["value"]), num(c["limit"]), c.get("unit") or "-",
                     num(c["margin"]), holds, c.get("role") or "-"))  # fmt: skip
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip() for r in rows]
    roles = [r for r in ROLES if any(c.get("role") == r for c in table)]
    lines.extend(f"{r}: {ROLES[r]}" for r in roles)
    s0 = prob.x0[X_S]
    how = "auto" if mission.initial.s == "auto" else "given"
    phase = "follow (path following from t0)" if prob.phase0 == FOLLOW else "turn (section 13.5: turn first, surge off)"
    lines.append(f"s(t0) = {s0:.6g} ({how}); first phase: {phase}")
    lines.append(verdict(table, prob))
    return "\n".join(lines)


def verdict(conditions: list[dict], prob: Problem) -> str:
    """One line: whether the run can start, how (path following or the turn first), how
    many of the proof's sufficient conditions hold, and the warnings that do not."""

    def names(cs):
        return ", ".join(f"{c['name']} ({c['equation']})" for c in cs)

    failed = [c for c in conditions if c["limit"] is not None and not c["holds"]]
    required = [c for c in failed if c.get("role") == "required"]
    start = [c for c in failed if c.get("role") == "start"]
    if required:
        head = f"verdict: the run stops at t0 (required, not met: {names(required)})"
    elif prob.phase0 == FOLLOW:
        head = "verdict: the run can start, following the path from t0"
    else:
        head = "verdict: the run can start, turning first (section 13.5" + (
            f"; start rule, not met: {names(start)})" if start else ")"
        )
    out = [head]
    proof = [c for c in conditions if c.get("role") == "proof"]
    unmet = [c for c in proof if c["limit"] is not None and not c["holds"]]
    unknown = [c for c in proof if c["limit"] is None]
    if proof and not unmet and not unknown:
        out.append(f"proof: all {len(proof)} sufficient conditions met")
    elif proof:
        parts = []
        if unmet:
            eqs = ", ".join(dict.fromkeys(c["equation"] for c in unmet))
            parts.append(f"{len(unmet)} of {len(proof)} sufficient conditions not met ({eqs})")
        if unknown:
            parts.append(f"{len(unknown)} not evaluated")
        out.append(f"proof: {', '.join(parts)}; a run does not need them")
    warnings = [c for c in failed if c.get("role") == "warning"]
    if warnings:
        out.append(f"warning, not met: {names(warnings)}; a run does not need it")
    return "; ".join(out)


def start_failure(prob: Problem) -> tuple[int, str] | None:
    """Whether the run would stop at t0: the run-time guard of :mod:`auvpf.run.simulate`
    (13.40, 13.45, 13.2, finite values) on the initial state, in the first phase, after
    s(t0) is chosen (:func:`prepare`). None if the start is inside the region where the
    controller is defined; else (guard code, its reason: auvpf.core.guards.Guard), or (ARRIVED,
    why) for a waypoints mission that would end at once (``waypoints.end_within``)."""
    ev = evaluate(prob, prob.t0, prob.x0)
    u_flow = 0.0 if ev.act is None else float(ev.act[A_UF])  # the fins' flow speed (actuators only)
    code = int(_guard(prob.x0, ev.dx, ev.aux, prob.guards, prob.phase0, u_flow))
    if code == 0:
        return None
    gd = prob.guards
    if code == ARRIVED:
        return code, (f"the vehicle starts within waypoints.end_within = {gd.end_radius:g} m of the last waypoint, "
                      "with s(t0) past the second to last one")  # fmt: skip
    return code, Guard(code).message.format(
        de_star=gd.de_star, ae_star=gd.ae_star, margin=gd.margin, turn_speed=gd.turn_speed
    )
