"""The surge loop of the chapter's controller (13.41)-(13.53): the virtual surge speed
u_d (13.42) with its exact known rate, the input tau_u (13.48) and the update laws of
theta1, theta2 (13.49) with the projection (13.52)."""

from __future__ import annotations

import math

from numba import njit

from auvpf.controllers import errors
from auvpf.controllers.do_pan.parameters import N1, O1, O2
from auvpf.controllers.projection import proj

__all__ = ["approach_term", "surge_virtual_control", "surge_virtual_control_any", "surge_input"]


@njit(cache=True, error_model="numpy")
def approach_term(de, gains):
    """The approach term of u_d (13.42) and its derivative by d_e (1/s):
    k1 (d_e - delta_e), as printed, when gains.u_approach_max is 0; with a bound U =
    gains.u_approach_max > 0 (m/s), U tanh(k1 (d_e - delta_e)/U), which has the sign of
    d_e - delta_e, grows with it, equals the printed term to first order near d_e =
    delta_e (slope k1 there) and never exceeds U in magnitude (docs/controller.md, 4.16)."""
    if gains.u_approach_max > 0.0:
        big_u = gains.u_approach_max
        th = math.tanh(gains.k1 * (de - gains.delta_e) / big_u)
        return big_u * th, gains.k1 * (1.0 - th * th)
    return gains.k1 * (de - gains.delta_e), gains.k1  # (13.42)


@njit(cache=True, error_model="numpy")
def surge_virtual_control(x, e, ed, sd, u0, du0, gains):
    """The surge virtual control and its rate, (13.41)-(13.47), in FOLLOW:
    u_d = k1 (d_e - delta_e) - (a2 v + a3 w)/a1 + u0 rho/(d_e sigma) (13.42), u~ = u - u_d
    (13.41), du_d/dv = -a2/a1, du_d/dw = -a3/a1, the known part of u_d' (everything but
    (du_d/dv) v' + (du_d/dw) w', 13.47) and s'' along the same direction (for v2d').
    With gains.u_approach_max > 0 the first term is bounded (:func:`approach_term`); d_e
    does not depend on v or w, so du_d/dv and du_d/dw keep their form, and the term's
    rate (d/dd_e) d_e' enters the known part of u_d'.
    ``sd`` = s' (13.43), ``u0`` and its rate ``du0`` (13.44 or 13.96).
    Returns (u_d, u~, du_d/dv, du_d/dw, known u_d', s'')."""
    u, v, w = x[6], x[7], x[8]
    de, a1, a2, a3 = e[errors.DE], e[errors.A1], e[errors.A2], e[errors.A3]
    sig, rho = e[errors.SIG], e[errors.RHO]
    x2, y2, z2 = e[errors.PD + 6], e[errors.PD + 7], e[errors.PD + 8]
    dde = ed[errors.DDE]
    da1, da2, da3 = ed[errors.DA1], ed[errors.DA2], ed[errors.DA3]
    drho = ed[errors.DRHO_P] + (e[errors.XE] * x2 + e[errors.YE] * y2 + e[errors.ZE] * z2) * sd
    dsig = ed[errors.DSIG]
    appr, dappr = approach_term(de, gains)  # k1 (d_e - delta_e) and k1, unless bounded
    lat = a2 * v + a3 * w
    look = u0 * rho / (de * sig)
    ud = appr - lat / a1 + look  # (13.42)
    ut = u - ud  # (13.41)
    dudv = -a2 / a1  # du_d/dv (docs/reading-notes.md, trap 6)
    dudw = -a3 / a1  # du_d/dw
    # known part of u_d': everything but (du_d/dv) v' + (du_d/dw) w'  (13.47)
    dlook = (du0 * rho + u0 * drho) / (de * sig) - look * (dde / de + dsig / sig)
    udk = dappr * dde - ((da2 * v + da3 * w) * a1 - lat * da1) / (a1 * a1) + dlook
    # s'' along the same direction (needed by v2d')
    dsd = (da1 * u0 + a1 * du0) / (de * sig) - sd * (dde / de + dsig / sig)
    return ud, ut, dudv, dudw, udk, dsd


@njit(cache=True, error_model="numpy")
def surge_virtual_control_any(x, e, ed, sd, dsd, gains):
    """:func:`surge_virtual_control` for any law of s' that does not depend on nu (the cone
    law, :mod:`auvpf.controllers.do_pan.cone`): the look-ahead term of (13.42) is written
    rho s'/a1, which is u0 rho/(d_e sigma) for (13.43) and keeps (13.46) for every s'
    (docs/controller.md section 4.17); ``dsd`` = s''. Returns (u_d, u~, du_d/dv, du_d/dw,
    known u_d')."""
    u, v, w = x[6], x[7], x[8]
    de, a1, a2, a3 = e[errors.DE], e[errors.A1], e[errors.A2], e[errors.A3]
    rho = e[errors.RHO]
    x2, y2, z2 = e[errors.PD + 6], e[errors.PD + 7], e[errors.PD + 8]
    dde = ed[errors.DDE]
    da1, da2, da3 = ed[errors.DA1], ed[errors.DA2], ed[errors.DA3]
    drho = ed[errors.DRHO_P] + (e[errors.XE] * x2 + e[errors.YE] * y2 + e[errors.ZE] * z2) * sd
    appr, dappr = approach_term(de, gains)
    lat = a2 * v + a3 * w
    look = rho * sd / a1
    ud = appr - lat / a1 + look  # (13.42) with the look-ahead term of any s'
    ut = u - ud  # (13.41)
    dudv = -a2 / a1
    dudw = -a3 / a1
    dlook = (drho * sd + rho * dsd) / a1 - look * da1 / a1
    udk = dappr * dde - ((da2 * v + da3 * w) * a1 - lat * da1) / (a1 * a1) + dlook
    return ud, ut, dudv, dudw, udk


@njit(cache=True, error_model="numpy")
def surge_input(x, ud, ut, dudv, dudw, udk, gains, bound, mu, dth):
    """The surge input and update laws, (13.48)-(13.52), in FOLLOW: tau_u (N) of (13.48)
    with the regressor f1 (13.50) of theta1 (13.51) and the three robust terms (times
    gains.robust); the rates of theta1^ and theta2^ (13.49) through the projection (13.52)
    into dth[0 : N1 + N2]. Returns tau_u."""
    u, v, w, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    th21, th22, th23 = x[O2], x[O2 + 1], x[O2 + 2]
    rob = gains.robust
    # regressor f1 (13.50), parameters theta1 (13.51)
    au = abs(u)
    th1 = x[O1 : O1 + N1]
    f1 = (
        v * r, -w * q, -ud, -au * ud, -u * u * ud, -udk,
        -dudv * w * p, dudv * u * r, dudv * v, dudv * abs(v) * v, dudv * v * v * v,
        -dudw * u * q, dudw * v * p, dudw * w, dudw * abs(w) * w, dudw * w * w * w,
    )  # fmt: skip
    th1f1 = 0.0
    for j in range(N1):
        th1f1 += th1[j] * f1[j]
    e21, e22, e23 = gains.epsilon_2
    tau_u = (
        -gains.c1 * ut
        - th1f1
        - rob * th21 * math.tanh(ut * th21 / e21)
        - rob * th22 * dudv * math.tanh(dudv * ut * th22 / e22)
        - rob * th23 * dudw * math.tanh(dudw * ut * th23 / e23)
    )  # (13.48)
    # update laws (13.49) with projection (13.52)
    gamma_th1, gamma_th2 = gains.gamma_theta1, gains.gamma_theta2
    for j in range(N1):
        dth[j] = gamma_th1 * proj(ut * f1[j], th1[j], bound[j], mu[j])
    dth[N1] = gamma_th2 * proj(abs(ut), th21, bound[N1], mu[N1])
    dth[N1 + 1] = gamma_th2 * proj(abs(ut * dudv), th22, bound[N1 + 1], mu[N1 + 1])
    dth[N1 + 2] = gamma_th2 * proj(abs(ut * dudw), th23, bound[N1 + 2], mu[N1 + 2])
    return tau_u
