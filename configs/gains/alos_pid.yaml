# Constants of the baseline controller alos_pid: 3-D adaptive line-of-sight guidance
# (Fossen and Aguiar, Automatica 163, 2024, 111556; MSS GNC/ALOS3D.m), a reference filter
# of theta_d and psi_d (a continuous form of MSS GNC/LOSobserver.m) and moment-level PID
# autopilots whose gains follow from the nominal vehicle's masses (MSS CRAFT/AUV/SIMnpsauv.m):
# K_p = M_jj omega^2, K_d = 2 zeta omega M_jj, K_i = K_p omega / 10. docs/controller.md,
# section "alos_pid".
#
# TUNED for the stand-in vehicle (configs/vehicles/stand-in.yaml: m55 = m66 = 80 kg m^2,
# d55 = d66 = 50 N m s/rad, m11 = 215, m22 = m33 = 265 kg) at the section 13.7 cruise speed
# U = 5 m/s, ideal actuators, under the chapter's disturbance; the shipped default of
# alos_pid (auvpf park/waypoints --controller alos_pid, and missions without gains_for).
# MSS's NPS-AUV values (Delta 20 m, gamma 0.001, omega 0.6 / 1.0 rad/s) left the helix
# 0.64 m off on the nominal plant and 7.3 m (median) over the +-15 % Monte Carlo. The rules
# (the same in alos_pid-lauv.yaml and alos_pid-remus100.yaml):
# 1. Autopilot bandwidth omega: the nominal feedforward of the Munk moments
#    (m11 - m22) u v and (m33 - m11) u w leaves, on a plant 15 % off, a residual
#    destabilising stiffness (up to 72 kg x 5 m/s = 360 N m per m/s of sway here); the
#    linearised sway-yaw loop with the PID stays stable over the whole +-15 % box only for
#    omega >= 4 rad/s (at omega 1 its worst corner diverges at 2.9 1/s: the Monte Carlo
#    draws that left the helix). omega = 4 rad/s in pitch and yaw.
# 2. Damping ratio: the loop is M_jj e'' + (K_d + d_jj) e' + K_p e, so the vehicle's own
#    damping adds d_jj / (2 omega M_jj) to zeta; zeta = 0.8 - 50 / (2 x 4 x 80) = 0.72 gives
#    the closed loop MSS's 0.8.
# 3. Look-ahead Delta_h against the path: the guidance bandwidth U/Delta_h = 0.5 rad/s
#    stays below the reference filter (1 rad/s) and the autopilot (4 rad/s), and Delta_h =
#    10 m is well inside the helix's radius of 90 m. Delta_v stays 20 m: the parking start is
#    25 m above its approach line, and atan(25/10) = 68 deg of commanded pitch turns the
#    vehicle over (|theta| reached pi/2 at 1.6 s); atan(25/20) = 51 deg does not.
# 4. Crab-angle adaptation: linearised on a straight line, y_e'' + (U/Delta) y_e' +
#    U gamma y_e = 0, damped at zeta = 0.707 by gamma = U / (2 Delta^2): 5/200 = 0.025 and
#    5/800 = 0.00625. The chapter's disturbance is a constant force in the body frame (53 N
#    in sway and heave, crab angles of about 0.07 rad), which the estimates then absorb
#    within a minute instead of the 15 min of gamma = 0.001.
controller: alos_pid
delta_h: 10.0        # m, horizontal look-ahead distance (rule 3; MSS: 20)
delta_v: 20.0        # m, vertical look-ahead distance (rule 3; MSS: 20)
gamma_h: 0.025       # rad/(m s), adaptation gain of beta_c^ (rule 4: U/(2 Delta_h^2); MSS: 0.001)
gamma_v: 0.00625     # rad/(m s), adaptation gain of alpha_c^ (rule 4: U/(2 Delta_v^2); MSS: 0.001)
m_theta_deg: 20.0    # deg, bound M_theta of |alpha_c^|, |beta_c^| (MSS: 20)
mu: 0.05             # projection width (13.52) as a fraction of M_theta, chosen
k_s: 1.0             # 1/s, along-track gain of s' (path-tangential form), chosen
filter:              # reference filter, critically damped: between U/Delta_h = 0.5 and omega = 4 rad/s
  omega_theta: 1.0   # rad/s
  omega_psi: 1.0     # rad/s
pitch:               # rules 1 and 2
  omega: 4.0         # rad/s
  zeta: 0.72         # closed loop 0.8 with d55
yaw:                 # rules 1 and 2
  omega: 4.0         # rad/s
  zeta: 0.72         # closed loop 0.8 with d66
roll:                # PD holding phi = 0, chosen
  omega: 1.0         # rad/s
  zeta: 0.8
surge:               # PI with damping feedforward, chosen
  omega: 0.5         # rad/s: K_p,u = m11 omega, K_i,u = K_p,u omega / 10
model_feedforward: true   # nominal Coriolis and centripetal terms of (13.1) fed forward
