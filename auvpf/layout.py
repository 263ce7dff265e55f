"""The layouts of the saved time series, defined once: the columns of trajectory.csv and
the sizes of the four groups of estimates (theta1..theta4) whose values fill
estimates.csv. Pure data, no imports, so that the validated layer (:mod:`auvpf.config`)
and the compiled one (:mod:`auvpf.controller`, :mod:`auvpf.simulate`) share them."""

__all__ = ["TRAJECTORY_COLUMNS", "ESTIMATE_GROUPS"]

TRAJECTORY_COLUMNS = (
    "t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "s",
    "x_d", "y_d", "z_d", "d_e", "gamma1", "gamma2", "u_d", "p_d", "q_d", "r_d",
    "tau_u", "tau_p", "tau_q", "tau_r",
    "tau_Eu", "tau_Ev", "tau_Ew", "tau_Ep", "tau_Eq", "tau_Er", "phase", "segment", "dist_path",
)  # fmt: skip
"""Columns of trajectory.csv: SI units and rad; u_d, p_d, q_d, r_d are the virtual
controls (13.42), (13.55) (u_d is 0 in the TURN phase, where it is not defined);
tau_E* are the disturbances actually applied (13.8); phase is 0 (turn, section 13.5)
or 1 (follow); segment is the index of the path segment that holds s (waypoints);
dist_path is the distance from the vehicle to the nearest point of the path, m
(:func:`auvpf.paths.path_distance`, filled in by :func:`auvpf.simulate.run` after the
integration: the compiled loops leave that last column zero)."""

ESTIMATE_GROUPS = (16, 3, 65, 12)
"""Sizes of theta1^ (13.51), theta2^ (13.51), theta3^ and theta4^ (derived from 13.58),
in the order of the closed-loop state and of estimates.csv (auvpf.controller.THETA_NAMES)."""
