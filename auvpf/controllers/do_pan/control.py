"""The adaptive path-following controller, equations (13.41)-(13.61).

Surge loop (13.41)-(13.53)
    u0(t, d_e) = u0* (1 - chi1 exp(-chi2 (t - t0))) exp(-chi3 d_e)          (13.44)
    s' = (a1/d_e) u0 / |p_d'|                                              (13.43)
    u_d = k1 (d_e - delta_e) - (a2 v + a3 w)/a1 + u0 (p_e . p_d')/(d_e |p_d'|)  (13.42)
    u~ = u - u_d                                                           (13.41)
    tau_u = -c1 u~ - theta1^T f1 - sum of three robust tanh terms           (13.48)
    theta1', theta2' by (13.49) with the projection (13.52).

Attitude loop (13.54)-(13.61)
    v2d = J2^-1 (-f_2gamma - K2 eta_2gamma)                                (13.55)
    v2~ = v2 - v2d                                                         (13.54)
    tau_2 = -K3 v2~ - J2^T eta_2gamma - F theta3^ - robust(G, theta4^)      (13.59)
    theta3', theta4' by (13.60) with the projection (13.52).

The chapter leaves F, theta3, G, theta4 unwritten (13.58); they are derived here from
(13.58) by expanding M2 v2d' along the plant and giving every unknown product of
parameters its own estimate. The tables are :data:`THETA_NAMES` /
:func:`theta_nominal` and the regressors are written in :func:`control` next to their
parameters; docs/controller.md lists them in full.

Time derivatives of the virtual controls are exact: the parts that carry no unknown
parameter (the "known" parts of u_d' and v2d') are propagated by the chain rule
(forward mode, written out by hand) along eta1' = J1 v1, eta2' = J2 v2, s' and u0';
the parts through v' and w' (surge loop) and v1' (attitude loop) enter the regressors
through du_d/dv = -a2/a1, du_d/dw = -a3/a1 and dv2d/dv1 = J2^-1 W J1.

Inputs (built only in :func:`auvpf.run.problem.build_problem`):
    gains   the design constants, :class:`Gains`; speed the speed law, :class:`SpeedLaw`,
    bound   omega_M of every estimate (13.52), mu the projection widths,
    x       closed-loop state: eta1, eta2, v1, v2, s, theta1^, theta2^, theta3^, theta4^."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from auvpf.controllers import errors
from auvpf.controllers.do_pan.attitude import attitude_input, attitude_virtual_control, regressors
from auvpf.controllers.do_pan.cone import cone_rate, cone_rate_dot
from auvpf.controllers.do_pan.parameters import N1, N2
from auvpf.controllers.do_pan.surge import surge_input, surge_virtual_control, surge_virtual_control_any
from auvpf.controllers.errors import error_coordinates, error_rates
from auvpf.controllers.interface import (
    AAE,
    AB,
    ACG,
    ADE,
    ADUDV,
    ADUDW,
    AF21,
    AF22,
    AG1,
    AG2,
    APD,
    AQD,
    ARD,
    ASD,
    ATU,
    AU0,
    AUD,
    AUDK,
    AUT,
    AV2DK,
    AVT1,
    AVT2,
    AVT3,
    FOLLOW,
)
from auvpf.controllers.speed import S_CONE, SpeedLaw, distance_to_end, u0_law
from auvpf.layout import (
    X_S,
)

__all__ = ["Gains", "ControlModel", "control"]


class Gains(NamedTuple):
    """The controller's design constants with the chapter's names (the ``gains`` block
    of a mission file); floats, or tuples of three floats for the diagonal matrices."""

    k1: float  # 1/s, surge virtual control gain (13.42)
    delta_e: float  # m, the distance d_e is driven to (13.42)
    c1: float  # kg/s, surge input gain (13.48)
    K2: tuple[float, float, float]  # 1/s, diagonal of K2 (13.55)
    K3: tuple[float, float, float]  # kg m^2/s, diagonal of K3 (13.59)
    epsilon_2: tuple[float, float, float]  # epsilon_21..23 of the robust terms (13.48)
    epsilon_4: tuple[float, float, float]  # epsilon_41..43 of the robust terms (13.59)
    gamma_theta1: float  # adaptation gain of theta1 (13.49)
    gamma_theta2: float  # adaptation gain of theta2 (13.49)
    gamma_theta3: float  # adaptation gain of theta3 (13.60)
    gamma_theta4: float  # adaptation gain of theta4 (13.60)
    robust: float = 1.0  # 1.0: robust terms on; 0.0: off (the certainty-equivalence tests)
    u_approach_max: float = 0.0  # m/s, bound of the approach term of u_d (approach_term); 0: none, 13.42


class ControlModel(NamedTuple):
    """What :func:`control` reads besides the state: its constants, the path and the
    projection (13.52). A bundle of its own, so that the controller receives only the
    arrays it uses (inside the integrators they are borrowed, core.borrowed, and cost no
    reference count)."""

    gains: Gains
    speed: SpeedLaw
    pkind: int  # path kind (auvpf.paths)
    pprm: np.ndarray  # packed path parameters (auvpf.paths)
    bound: np.ndarray  # (NTH,) omega_M of every estimate (13.52)
    mu: np.ndarray  # (NTH,) projection width of every estimate (13.52)


@njit(cache=True, error_model="numpy")
def control(t, x, phase, t0, cm, work, dth, aw=(1.0, 1.0, 1.0, 1.0)):
    """Evaluate the controller at time t (s) and closed-loop state x, in ``phase``
    (FOLLOW: the path-following controller; TURN: section 13.5's manoeuvre, with surge
    off (tau_u = 0), the virtual vessel waiting (s' = 0), theta1 and theta2 frozen, and
    the attitude loop (13.55)-(13.60) turning the vehicle towards p_d(s)).

    The chapter's steps, each its own function: the speed law (:func:`u0_law`) and s'
    (13.43); :func:`surge_virtual_control` (13.41)-(13.47); :func:`surge_input`
    (13.48)-(13.52); :func:`attitude_virtual_control` (13.54)-(13.55); :func:`regressors`
    (13.58); :func:`attitude_input` (13.59)-(13.61).

    Reads from ``cm`` (:class:`ControlModel`) the gains (:class:`Gains`), the speed law
    (:class:`SpeedLaw`, with t0 (s) the start of path following, 13.44), the path and
    the projection bounds and widths (13.52). Writes into ``work``
    (:class:`auvpf.core.records.Work`): e and ed (error record and its rates, see
    :mod:`auvpf.controllers.errors`), F (3 x N3) and G (3 x N4) regressors, aux (virtual controls,
    inputs and diagnostics, indices A*); and dth (the N1+N2+N3+N4 estimate rates of
    13.49 and 13.60). Returns s' (13.43).

    ``aw``: the anti-windup weights w of tau_u, tau_p, tau_q, tau_r (a departure from the
    chapter, docs/controller.md section 9.3; auvpf.actuators.limited.aw_weights; all 1, the
    default, without actuators or remedy): no estimate learns from a loop whose input is
    held at a limit, since its error then reflects the limit, not the parameters.
    theta1^' and theta2^' (13.49) are multiplied by w_u; the attitude loop's updates are
    weighted by :func:`attitude_input`. A weight of 1 changes nothing, bit for bit.
    FOLLOW requires the feasible region (13.40), (13.45): d_e, a_e > 0, a1 > 0,
    |theta| < pi/2; TURN requires d_e, a_e > 0 and |theta| < pi/2.
    """
    gains, sl, pkind, pprm, bound, mu = cm.gains, cm.speed, cm.pkind, cm.pprm, cm.bound, cm.mu
    e, ed, F, G, aux = work.e, work.ed, work.F, work.G, work.aux
    phi, theta, psi = x[3], x[4], x[5]
    u, v, w, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    error_coordinates(x[0], x[1], x[2], phi, theta, psi, x[X_S], pkind, pprm, e)
    de, a1 = e[errors.DE], e[errors.A1]
    sig = e[errors.SIG]
    R = e[errors.RJ : errors.RJ + 9]
    x1, y1, z1 = e[errors.PD + 3], e[errors.PD + 4], e[errors.PD + 5]

    # ---- path speed and s' -------------------------------------------------------
    follow = phase == FOLLOW
    dep, ddep_ds = distance_to_end(x[X_S], e, sl)
    u0, du0_dt, du0_dde, du0_ddep = u0_law(t, t0, de, dep, sl)  # (13.44) or (13.96)
    cone = follow and sl.s_law == S_CONE
    if cone:  # the cone law (docs/controller.md section 4.17)
        rate = cone_rate(t, t0, e, dep, sl)
        sd = rate[0]
    else:
        sd = a1 * u0 / (de * sig) if follow else 0.0  # s' (13.43); the virtual vessel waits in TURN
    # p_e' = p_d' s' - J1 v1 (from 13.10 and 13.1)
    qx = x1 * sd - (R[0] * u + R[1] * v + R[2] * w)
    qy = y1 * sd - (R[3] * u + R[4] * v + R[5] * w)
    qz = z1 * sd - (R[6] * u + R[7] * v + R[8] * w)
    error_rates(e, qx, qy, qz, p, q, r, sd, ed)

    # ---- surge loop (13.41)-(13.52) ------------------------------------------------
    if follow:
        # u0' with d_e's part lumped in (text after 13.47), and d_ep's for (13.96)
        du0 = du0_dt + du0_dde * ed[errors.DDE] + du0_ddep * ddep_ds * sd
        if cone:
            dsd = cone_rate_dot(e, ed, sd, ddep_ds, rate, sl)
            ud, ut, dudv, dudw, udk = surge_virtual_control_any(x, e, ed, sd, dsd, gains)
        else:
            ud, ut, dudv, dudw, udk, dsd = surge_virtual_control(x, e, ed, sd, u0, du0, gains)
        tau_u = surge_input(x, ud, ut, dudv, dudw, udk, gains, bound, mu, dth)
        if aw[0] < 1.0:  # the anti-windup of the surge loop
            for j in range(N1 + N2):
                dth[j] *= aw[0]
    else:
        # TURN (section 13.5): surge off; u_d is undefined there (a1 may be <= 0) and is
        # reported as 0; the surge-loop estimates are frozen.
        ud = ut = udk = dudv = dudw = dsd = 0.0
        tau_u = 0.0
        for j in range(N1 + N2):
            dth[j] = 0.0

    # ---- attitude loop (13.54)-(13.61) ---------------------------------------------
    v2d, v2dk, B, f2g = attitude_virtual_control(x, e, ed, (qx, qy, qz), sd, dsd, gains.K2)
    vt = (p - v2d[0], q - v2d[1], r - v2d[2])  # (13.54)
    # |u| of F's b_j0 |u| u columns: 0 in TURN, as before (the surge loop's |u| is not
    # computed there); kept so that the outputs stay those of earlier versions
    regressors(x, e, v2d, v2dk, B, tau_u, abs(u) if follow else 0.0, F, G)
    attitude_input(x, e, vt, F, G, gains, bound, mu, aux, dth, (aw[1], aw[2], aw[3]))

    aux[AU0], aux[ASD], aux[AUD], aux[AUT] = u0, sd, ud, ut
    aux[APD], aux[AQD], aux[ARD] = v2d
    aux[ATU] = tau_u
    aux[AUDK], aux[ADUDV], aux[ADUDW] = udk, dudv, dudw
    aux[AVT1], aux[AVT2], aux[AVT3] = vt
    aux[AG1], aux[AG2], aux[ADE], aux[AAE] = e[errors.G1], e[errors.G2], de, e[errors.AE]
    aux[ACG] = a1 / de  # cos(gamma) (13.16)
    aux[AF21], aux[AF22] = f2g
    aux[AV2DK], aux[AV2DK + 1], aux[AV2DK + 2] = v2dk
    for i in range(9):
        aux[AB + i] = B[i]
    return sd
