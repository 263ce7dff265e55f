"""The speed of the virtual vessel along the path, u0(t, d_e): (13.44) on a path,
(13.96) towards a parking point, and its arrival form at the end of a route; and the
distance left to the end of the path. Shared by both controllers."""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

from auvpf.controllers import errors

__all__ = ["SpeedLaw", "U0_PATH", "U0_PARK", "U0_ARRIVE", "S_CHAPTER", "S_CONE", "u0_law", "distance_to_end"]


class SpeedLaw(NamedTuple):
    """The speed law of the virtual vessel (see U0_PATH) and its constants."""

    kind: int  # U0_PATH (13.44), U0_PARK (13.96) or U0_ARRIVE (13.96 along the path)
    u0_star: float  # m/s, cruise speed u0*
    chi1: float  # 13.44: dimensionless; 13.96: 1/m
    chi2: float  # 13.44: 1/s; 13.96: 1/m
    chi3: float  # 13.44: 1/m; 13.96: unused (0)
    p_p: tuple[float, float, float]  # m, parking point (U0_PARK)
    s_end: float  # path parameter of the final point (U0_ARRIVE)
    s_law: int = 0  # S_CHAPTER: s' of (13.43); S_CONE: the cone law (controllers.do_pan.cone)
    cone_in: float = 1.0  # cos(lambda_in): the cone law is (13.43) while cos(lambda) >= cone_in
    cone_out: float = 0.0  # cos(lambda_out): no wait while cos(lambda) <= cone_out


S_CHAPTER, S_CONE = 0, 1
"""The law of s' in path following (do_pan): (13.43) as printed, or the cone law of
docs/controller.md section 4.17 (:mod:`auvpf.controllers.do_pan.cone`)."""


U0_PATH, U0_PARK, U0_ARRIVE = 0, 1, 2
"""Speed laws of the virtual vessel:
U0_PATH   u0 = u0* (1 - chi1 exp(-chi2 (t - t0))) exp(-chi3 d_e)           (13.44)
U0_PARK   u0 = u0* (1 - exp(-chi1 d_ep)) exp(-chi2 d_e), d_ep = |p_d(s) - p_p|  (13.96)
U0_ARRIVE as U0_PARK with d_ep = max(s_end - s, 0), the path length left (waypoints)."""


@njit(cache=True, error_model="numpy")
def u0_law(t, t0, de, dep, sl):
    """Speed of the virtual vessel u0 (m/s) and its partials du0/dt (m/s^2),
    du0/dd_e (1/s) and du0/dd_ep (1/s), for the law ``sl`` (a :class:`SpeedLaw`);
    t0 (s) is the start of path following (13.44)."""
    ed = math.exp(-sl.chi3 * de) if sl.kind == U0_PATH else math.exp(-sl.chi2 * de)
    if sl.kind == U0_PATH:
        ex = math.exp(-sl.chi2 * (t - t0))
        u0 = sl.u0_star * (1.0 - sl.chi1 * ex) * ed  # (13.44)
        return u0, sl.u0_star * sl.chi1 * sl.chi2 * ex * ed, -sl.chi3 * u0, 0.0
    ep = math.exp(-sl.chi1 * dep)
    u0 = sl.u0_star * (1.0 - ep) * ed  # (13.96)
    return u0, 0.0, -sl.chi2 * u0, sl.u0_star * sl.chi1 * ep * ed


@njit(cache=True, error_model="numpy")
def distance_to_end(s, e, sl):
    """d_ep of (13.96) and its derivative per unit s': for U0_PARK the distance from
    p_d(s) to p_p, for U0_ARRIVE the path parameter left, s_end - s (0 past the end)."""
    if sl.kind == U0_PARK:
        dx = e[errors.PD] - sl.p_p[0]
        dy = e[errors.PD + 1] - sl.p_p[1]
        dz = e[errors.PD + 2] - sl.p_p[2]
        dep = math.sqrt(dx * dx + dy * dy + dz * dz)
        if dep < 1e-12:
            return 0.0, 0.0
        return dep, (dx * e[errors.PD + 3] + dy * e[errors.PD + 4] + dz * e[errors.PD + 5]) / dep
    if sl.kind == U0_ARRIVE:
        left = sl.s_end - s
        return (left, -1.0) if left > 0.0 else (0.0, 0.0)
    return 0.0, 0.0
