# alos_pid constants TUNED for the LAUV (configs/vehicles/lauv.yaml: m55 = m66 = 3.075 kg m^2,
# d55 = d66 = 9.7 N m s/rad, m11 = 19, m22 = m33 = 34 kg; fins of 6.22 N m at 1.5 m/s) at its
# cruise speed U = 1.5 m/s, for missions/lauv-helix-current.yaml (a 25 m helix in a 0.25 m/s
# cross current) and missions/lauv-dock.yaml, which name this file in gains_for. The rules
# are those of configs/gains/alos_pid.yaml; docs/comparison.md gives what they changed.
# With the stand-in's file (MSS's NPS-AUV values) the LAUV never captured the helix:
# - its yaw loop was too slow: the LAUV's own yaw damping d66 = 9.7 is twice the PID's
#   K_d = 2 x 0.8 x 1.0 x 3.075 = 4.9, so the heading closed loop was overdamped (zeta 2.4)
#   with a slow pole pair near 0.1 rad/s (-0.108 +- 0.102j 1/s, the PID's integral
#   included), as slow as the guidance (U/Delta = 0.075 rad/s);
# - the Munk-moment feedforward uses the velocity over the ground (the controller is not
#   told the current), while the plant's Munk moment acts on the velocity through the water:
#   in the 0.25 m/s current it is off by up to |m11 - m22| U V_c = 15 x 1.5 x 0.25 = 5.6 N m,
#   90 % of the fins and 1.8 times the old PID's moment for a 1 rad heading error
#   (3.075 N m), turning with the heading: the vehicle looped (heading error pi), 50.6 m
#   off. A yaw PID 9 times stiffer (omega 3) holds the heading against it
#   (model_feedforward: false was measured too: 0.71 m against 0.30 m with it, on the same
#   guidance);
# - on a helix in a current the crab angle turns with the path (period 105 s), which a
#   crab estimate adapted at gamma = 0.001 cannot follow: the cross-track error is then
#   about Delta_h x the crab angle, 20 m x 0.17 rad = 3.4 m.
# Rules (configs/gains/alos_pid.yaml):
# 1. omega = 3 rad/s in pitch and yaw: stable over the +-15 % plant box (the linearised
#    sway-yaw loop needs omega >= 1.5), and K_p = 3.075 x 9 = 27.7 N m/rad reaches the fins'
#    6.22 N m at 0.22 rad of heading error, which the reference filter keeps it below after
#    the start.
# 2. zeta = 0.8 - 9.7 / (2 x 3 x 3.075) = 0.274: the closed loop's 0.8 with d55, d66.
# 3. Delta_h = Delta_v = 4 m: U/Delta = 0.375 rad/s below the filter's 1 rad/s and the
#    autopilot's 3 rad/s; 4 m is above the LAUV's turning radius at full fin (about 3.3 m: a
#    yaw rate of 0.45 rad/s, where d66 r + d_r2 r^2 = 6.22 N m) and a sixth of the helix's
#    25 m radius. Measured on the helix in the current: 20 m -> 2.8 m, 8 m -> 1.3 m, 4 m ->
#    0.30 m (steady max distance, rules 1, 2, 4 held).
# 4. gamma = U / (2 Delta^2) = 1.5 / 32 = 0.047 rad/(m s) (cross-track loop damped at 0.707).
controller: alos_pid
delta_h: 4.0         # m, rule 3
delta_v: 4.0         # m, rule 3
gamma_h: 0.047       # rad/(m s), rule 4
gamma_v: 0.047       # rad/(m s), rule 4
m_theta_deg: 20.0    # deg, bound M_theta of |alpha_c^|, |beta_c^| (MSS: 20)
mu: 0.05             # projection width (13.52) as a fraction of M_theta, chosen
k_s: 1.0             # 1/s, along-track gain of s' (0.3 and 3 measured: within 2 % of the distance)
filter:              # reference filter, critically damped: between U/Delta = 0.375 and omega = 3 rad/s
  omega_theta: 1.0   # rad/s
  omega_psi: 1.0     # rad/s
pitch:               # rules 1 and 2
  omega: 3.0         # rad/s
  zeta: 0.274        # closed loop 0.8 with d55 = 9.7
yaw:                 # rules 1 and 2
  omega: 3.0         # rad/s
  zeta: 0.274        # closed loop 0.8 with d66 = 9.7
roll:                # PD holding phi = 0 (d44 = 0.3 already damps it), chosen
  omega: 1.0         # rad/s
  zeta: 0.8
surge:               # PI with damping feedforward, chosen
  omega: 0.5         # rad/s: K_p,u = m11 omega, K_i,u = K_p,u omega / 10
model_feedforward: true   # nominal Coriolis and centripetal terms of (13.1) fed forward
