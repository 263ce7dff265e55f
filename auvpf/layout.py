"""The layouts of the saved time series, defined once: the columns of trajectory.csv and
the closed-loop state, the plant's parameter names, and the parameter table of the
estimates (theta1..theta4) whose values fill estimates.csv. Pure data, no imports, so
that the validated layer (:mod:`auvpf.config`), the output layer (:mod:`auvpf.report`)
and the compiled one (:mod:`auvpf.controllers.do_pan.control`, :mod:`auvpf.core`) share them."""

__all__ = [
    "TRAJECTORY_COLUMNS", "MEASURED_COLUMNS", "TRAJECTORY_UNITS", "DRIVE_COLUMNS", "ESTIMATE_GROUPS", "VEHICLE_KEYS",
    "THETA_EXPR",
    "THETA_NAMES",
    "THETA3_SHARED", "THETA3_ROW", "THETA4_ROW", "theta_expr", "N_SHARED", "N_ROW", "N_G_ROW", "X_S", "X_TH",
    "NX",
]  # fmt: skip

TRAJECTORY_COLUMNS = (
    "t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "s",
    "x_d", "y_d", "z_d", "d_e", "gamma1", "gamma2", "u_d", "p_d", "q_d", "r_d",
    "tau_u", "tau_p", "tau_q", "tau_r",
    "tau_Eu", "tau_Ev", "tau_Ew", "tau_Ep", "tau_Eq", "tau_Er", "phase", "segment", "dist_path",
    "current_x", "current_y", "current_z",
    "tau_u_cmd", "tau_p_cmd", "tau_q_cmd", "tau_r_cmd",
)  # fmt: skip
"""Columns of trajectory.csv: SI units and rad; u_d, p_d, q_d, r_d are the virtual
controls (13.42), (13.55) (u_d is 0 in the TURN phase, where it is not defined);
tau_E* are the disturbances actually applied (13.8); phase is 0 (turn, section 13.5)
or 1 (follow); segment is the index of the path segment that holds s (waypoints);
dist_path is the distance from the vehicle to the nearest point of the path, m
(:func:`auvpf.paths.geometry.path_errors`, filled in by :func:`auvpf.run.simulate.run` after the
integration: the compiled loops leave that column zero); current_x, current_y, current_z
are the ocean current V_c at the vehicle (north, east, down, m/s; zeros without a
current; :mod:`auvpf.environment.currents`). tau_u..tau_r
are the inputs that act on the plant (after the actuators, :mod:`auvpf.actuators`),
tau_u_cmd..tau_r_cmd the controller's commands (N, N m); without the ``actuators`` mission
key they are equal."""


DRIVE_COLUMNS = (
    "t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    "rudder", "stern", "rpm", "rudder_cmd", "stern_cmd", "rpm_cmd",
)  # fmt: skip
"""Columns of trajectory.csv of ``auvpf drive`` (open loop): the state (SI units, rad, as
:data:`TRAJECTORY_COLUMNS`), the applied rudder and stern-plane angles (rad) and propeller
speed (rpm), and the schedule's commands within the limits (``*_cmd``)."""


MEASURED_COLUMNS = (
    "x_m", "y_m", "z_m", "phi_m", "theta_m", "psi_m", "u_m", "v_m", "w_m", "p_m", "q_m", "r_m", "dist_path_m",
)  # fmt: skip
"""Columns that trajectory.csv gets after :data:`TRAJECTORY_COLUMNS` in a sampled run (the
``sensing`` mission key): the measured plant state the controller last read (held between
ticks; the same units and frames as x .. r), and dist_path_m, the distance from the
measured position to the nearest point of the path (the distance the vehicle believes),
m."""


_AXES = {"u": "surge", "v": "sway", "w": "heave", "p": "roll", "q": "pitch", "r": "yaw"}
TRAJECTORY_UNITS: dict[str, tuple[str, str]] = {
    "t": ("s", "time"),
    **{k: ("m", f"position eta_1, {k}, earth frame NED") for k in "xyz"},
    "phi": ("rad", "roll angle (eta_2)"),
    "theta": ("rad", "pitch angle (eta_2), positive nose up"),
    "psi": ("rad", "yaw angle (eta_2), from north towards east"),
    **{k: ("m/s", f"{_AXES[k]} velocity (v_1), body frame") for k in "uvw"},
    **{k: ("rad/s", f"{_AXES[k]} rate (v_2), body frame") for k in "pqr"},
    "s": ("rad (helix) or m (line, waypoint chain)", "path parameter of the virtual vessel (13.43)"),
    **{f"{k}_d": ("m", f"{k} of the virtual vessel's point p_d(s), earth frame NED") for k in "xyz"},
    "d_e": ("m", "distance to the virtual vessel (13.11); settles near delta_e by design, not the tracking error"),
    "gamma1": ("rad", "orientation error gamma1 (13.32)"),
    "gamma2": ("rad", "orientation error gamma2 (13.32)"),
    "u_d": ("m/s", "virtual surge velocity (13.42); 0 in the turn phase, where it is not defined"),
    **{f"{k}_d": ("rad/s", f"virtual {_AXES[k]} rate of v_2d (13.55)") for k in "pqr"},
    "tau_u": ("N", "surge force acting on the plant (after the actuators)"),
    **{f"tau_{k}": ("N m", f"{_AXES[k]} moment acting on the plant (after the actuators)") for k in "pqr"},
    **{f"tau_E{k}": ("N", f"applied {_AXES[k]} disturbance force (13.8)") for k in "uvw"},
    **{f"tau_E{k}": ("N m", f"applied {_AXES[k]} disturbance moment (13.8)") for k in "pqr"},
    "phase": ("text", "`turn` (the turn first of section 13.5) or `follow` (path following)"),
    "segment": ("index", "the path segment that holds s (waypoint chains; 0 otherwise)"),
    "dist_path": ("m", "distance from the vehicle to the nearest point of the whole path (the tracking error)"),
    **{f"current_{k}": ("m/s", f"ocean current V_c at the vehicle, {d}; 0 without a current")
       for k, d in zip("xyz", ("north", "east", "down"), strict=True)},
    "tau_u_cmd": ("N", "surge force commanded by the controller (13.48); without actuators equal to tau_u"),
    **{f"tau_{k}_cmd": ("N m", f"{_AXES[k]} moment commanded by the controller (13.59); without actuators equal to "
                               f"tau_{k}") for k in "pqr"},
}  # fmt: skip
"""The unit and the meaning of every column of :data:`TRAJECTORY_COLUMNS` (docs/outputs.md
is generated from it; tests/test_reference.py checks that every column has its entry)."""


VEHICLE_KEYS = (
    "m11", "m22", "m33", "m44", "m55", "m66",
    "d11", "d22", "d33", "d44", "d55", "d66",
    "d_u2", "d_u3", "d_v2", "d_v3", "d_w2", "d_w3",
    "d_p2", "d_p3", "d_q2", "d_q3", "d_r2", "d_r3",
    "restoring_roll", "restoring_pitch",
)  # fmt: skip
"""The plant's constants (13.3)-(13.6) by the chapter's names: the fields of
:class:`auvpf.plants.diagonal.VehicleParams`."""

# --- the parameter table of the estimates (13.51), (13.58) ------------------------------
_ROWS = ("m44", "m55", "m66")
THETA3_SHARED = (
    "m11", "m22", "m33", "m44", "m55", "m66", "d44", "d_p2", "d_p3", "d55", "d_q2", "d_q3",
    "d66", "d_r2", "d_r3", "restoring_roll", "restoring_pitch",
)  # fmt: skip
"""theta3 entries shared by the three rows of M2 (derived from 13.58)."""
THETA3_ROW = (
    "/m11", "*m22/m11", "*m33/m11", "*d11/m11", "*d_u2/m11", "*d_u3/m11",
    "*m33/m22", "*m11/m22", "*d22/m22", "*d_v2/m22", "*d_v3/m22",
    "*m11/m33", "*m22/m33", "*d33/m33", "*d_w2/m33", "*d_w3/m33",
)  # fmt: skip
"""The block of theta3 that row j of M2 owns: m_jj times each of these (derived from 13.58)."""
THETA4_ROW = ("/m11*tau_Eu_max", "/m22*tau_Ev_max", "/m33*tau_Ew_max")
"""The columns of theta4 that row j of M2 owns after its own disturbance bound: m_jj times
each of these (derived from 13.58)."""


def theta_expr(shared=THETA3_SHARED, row=THETA3_ROW, g_row=THETA4_ROW) -> tuple[str, ...]:
    """The parameter table: what each estimate estimates, theta1..theta4 in order, with the
    theta3 and theta4 blocks laid out from ``shared``, ``row`` and ``g_row``."""
    return tuple(
        # theta1 (13.51)
        ["m22", "m33", "d11", "d_u2", "d_u3", "m11", "m11*m33/m22", "m11^2/m22", "m11*d22/m22",
         "m11*d_v2/m22", "m11*d_v3/m22", "m11^2/m33", "m11*m22/m33", "m11*d33/m33",
         "m11*d_w2/m33", "m11*d_w3/m33"]
        # theta2 (13.51)
        + ["tau_Eu_max", "m11/m22*tau_Ev_max", "m11/m33*tau_Ew_max"]
        # theta3 (derived from 13.58): shared entries, then one block per row of M2
        + list(shared)
        + [f"{mj}{tail}" for mj in _ROWS for tail in row]
        # theta4 (derived from 13.58): per row j of M2: tau_E,j+3 max, then m_jj/m_kk tau_Ek max
        + [t for mj, own in zip(_ROWS, ("tau_Ep_max", "tau_Eq_max", "tau_Er_max"), strict=True)
           for t in (own, *(f"{mj}{tail}" for tail in g_row))]
    )  # fmt: skip


THETA_EXPR = theta_expr()
"""What each estimate estimates, in the order of the estimates in the closed-loop state."""
N_SHARED = len(THETA3_SHARED)
"""Columns of the regressor F (13.58) that every row uses: the shared theta3 entries."""
N_ROW = len(THETA3_ROW)
"""Columns of F that row j alone uses: N_SHARED + N_ROW j .. N_SHARED + N_ROW (j + 1)."""
N_G_ROW = 1 + len(THETA4_ROW)
"""Columns of the regressor G (13.58) that row j alone uses: N_G_ROW j .. N_G_ROW (j + 1)."""
ESTIMATE_GROUPS = (16, 3, N_SHARED + 3 * N_ROW, 3 * N_G_ROW)
"""Sizes of theta1^ (13.51), theta2^ (13.51), theta3^ and theta4^ (derived from 13.58),
in the order of the closed-loop state and of estimates.csv (:data:`THETA_NAMES`)."""
THETA_NAMES = tuple(f"theta{g + 1}_{i + 1}" for g, n in enumerate(ESTIMATE_GROUPS) for i in range(n))
"""Column names of the estimates in estimates.csv (after t)."""
assert len(THETA_EXPR) == sum(ESTIMATE_GROUPS) == len(THETA_NAMES)

# --- the closed-loop state x --------------------------------------------------------------
X_S = 12
"""Index of the path parameter s (13.43) in x, after eta1, eta2, v1, v2 (13.1)."""
X_TH = 13
"""Index of the first estimate in x; the estimates follow in the order of THETA_EXPR."""
NX = X_TH + sum(ESTIMATE_GROUPS)
"""Length of the closed-loop state."""
