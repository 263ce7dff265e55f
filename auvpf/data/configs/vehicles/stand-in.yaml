# Stand-in vehicle for the chapter's section 13.7 simulation.
#
# The chapter takes its vehicle from section 12.5 of the same book (a 5.56 m vehicle),
# which is not available to us. These values are a STAND-IN, not that vehicle.
# Units: SI. Masses kg, inertias kg m^2, linear damping N s/m (N m s/rad), quadratic
# N s^2/m^2 (N m s^2/rad^2), cubic N s^3/m^3 (N m s^3/rad^3), restoring N m.
name: stand-in
# Masses and inertias, added mass included, and linear damping:
# Pettersen & Egeland, "Time-varying exponential stabilization of the position and
# attitude of an underactuated autonomous underwater vehicle", IEEE TAC 44(1), 1999
# (diagonal AUV model).
m11: 215.0
m22: 265.0
m33: 265.0
m44: 40.0
m55: 80.0
m66: 80.0
d11: 70.0
d22: 100.0
d33: 100.0
d44: 30.0
d55: 50.0
d66: 50.0
# Quadratic damping: the planar values widely reused in the underactuated-vehicle
# literature (surge 100, sway 200, yaw 100), mapped to the vertical plane by symmetry
# (heave = sway, pitch = yaw).
d_u2: 100.0
d_v2: 200.0
d_w2: 200.0
d_q2: 100.0
d_r2: 100.0
# Chosen value (no source): quadratic roll damping.
d_p2: 10.0
# Chosen values (no source): cubic damping. The proof (13.87) needs d_v3, d_w3 > 0.
d_u3: 10.0
d_v3: 20.0
d_w3: 20.0
d_p3: 1.0
d_q3: 10.0
d_r3: 10.0
# Chosen values (no source): weight 1813 N times a 0.02 m metacentric height.
restoring_roll: 36.3    # rho g Nabla GM_T, N m
restoring_pitch: 36.3   # rho g Nabla GM_L, N m
