"""The cone law of the path parameter s (a departure from (13.43), docs/controller.md
section 4.17): the virtual vessel waits for the vehicle as (13.43) with (13.44) or (13.96)
asks while the error vector p_e lies inside a cone about the path tangent, and stops
waiting where p_e turns away from the tangent, so that the line of sight cannot swing
through the path normal while the vehicle crosses the path.

    u0n = u0 without its wait factor W   (13.44: u0* (1 - chi1 e^(-chi2 (t - t0))), W = e^(-chi3 d_e);
                                          13.96: u0* (1 - e^(-chi1 d_ep)),        W = e^(-chi2 d_e))
    c = cos(lambda) = (p_e . p_d')/(d_e |p_d'|),  x = (cos lambda_in - c)/(cos lambda_in - cos lambda_out)
    w = 6 x^5 - 15 x^4 + 10 x^3 on [0, 1] (0 below, 1 above)
    b = 1 - (1 - w)(1 - W a1/d_e),   s' = u0n b / |p_d'|

s' depends on (t, eta1, eta2, s) only, not on nu, so du_d/du = 0 and B (13.58) keep their
form; s'' is exact along the plant (:func:`cone_rate_dot`)."""

from __future__ import annotations

import math

from numba import njit

from auvpf.controllers import errors
from auvpf.controllers.speed import U0_PATH

__all__ = ["smoothstep", "cone_rate", "cone_rate_dot"]


@njit(cache=True, error_model="numpy")
def smoothstep(x):
    """A C2 step from 0 (x <= 0) to 1 (x >= 1), 6x^5 - 15x^4 + 10x^3, and its slope."""
    if x <= 0.0:
        return 0.0, 0.0
    if x >= 1.0:
        return 1.0, 0.0
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0), 30.0 * x * x * (x - 1.0) * (x - 1.0)


@njit(cache=True, error_model="numpy")
def cone_rate(t, t0, e, dep, sl):
    """s' of the cone law (module docstring), 1/s per unit of s, for the speed law ``sl``
    (:class:`auvpf.controllers.speed.SpeedLaw`, its cone_in and cone_out the cosines of the
    cone's angles), t0 (s) the start of path following and dep (m) d_ep of (13.96).
    Returns (s', u0n, du0n/dt, du0n/dd_ep, W, dW/dd_e, cos(gamma), w, dw/dx)."""
    de, a1, sig, rho = e[errors.DE], e[errors.A1], e[errors.SIG], e[errors.RHO]
    if sl.kind == U0_PATH:
        ex = math.exp(-sl.chi2 * (t - t0))
        u0n = sl.u0_star * (1.0 - sl.chi1 * ex)
        du0n_dt, du0n_ddep = sl.u0_star * sl.chi1 * sl.chi2 * ex, 0.0
        wf = math.exp(-sl.chi3 * de)
        dwf = -sl.chi3 * wf
    else:
        ep = math.exp(-sl.chi1 * dep)
        u0n = sl.u0_star * (1.0 - ep)
        du0n_dt, du0n_ddep = 0.0, sl.u0_star * sl.chi1 * ep
        wf = math.exp(-sl.chi2 * de)
        dwf = -sl.chi2 * wf
    cg = a1 / de
    cl = rho / (de * sig)
    w, dw = smoothstep((sl.cone_in - cl) / (sl.cone_in - sl.cone_out))
    b = 1.0 - (1.0 - w) * (1.0 - wf * cg)
    return u0n * b / sig, u0n, du0n_dt, du0n_ddep, wf, dwf, cg, w, dw


@njit(cache=True, error_model="numpy")
def cone_rate_dot(e, ed, sd, ddep_ds, rate, sl):
    """s'' of the cone law along the current state, exact (no v1' enters s'): ``ed`` are
    the error rates along this s' = ``sd``, ``ddep_ds`` the derivative of d_ep per unit s,
    ``rate`` the tuple returned by :func:`cone_rate`."""
    _, u0n, du0n_dt, du0n_ddep, wf, dwf, cg, w, dw = rate
    de, sig, rho = e[errors.DE], e[errors.SIG], e[errors.RHO]
    dde, da1, dsig = ed[errors.DDE], ed[errors.DA1], ed[errors.DSIG]
    drho = ed[errors.DRHO_P] + (e[errors.XE] * e[errors.PD + 6] + e[errors.YE] * e[errors.PD + 7]
                                + e[errors.ZE] * e[errors.PD + 8]) * sd  # fmt: skip
    cl = rho / (de * sig)
    dcl = drho / (de * sig) - cl * (dde / de + dsig / sig)
    dwdt = -dw * dcl / (sl.cone_in - sl.cone_out)
    dcg = (da1 - cg * dde) / de
    b = 1.0 - (1.0 - w) * (1.0 - wf * cg)
    db = dwdt * (1.0 - wf * cg) + (1.0 - w) * (dwf * dde * cg + wf * dcg)
    du0n = du0n_dt + du0n_ddep * ddep_ds * sd
    return (du0n * b + u0n * db) / sig - sd * dsig / sig
