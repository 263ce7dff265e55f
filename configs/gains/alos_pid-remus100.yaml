# alos_pid constants TUNED for the REMUS 100 (configs/vehicles/remus100.yaml: m55 = m66 =
# 8.33 kg m^2, d55 = d66 = 3.0 N m s/rad, m11 = 31.4, m22 = m33 = 66.0 kg; fins of 3.62 N m
# at 1.5 m/s) at U = 1.5 m/s, for missions/remus100-survey.yaml (lanes and 30 m U-turns in
# a 0.1 m/s current), which names this file in gains_for. The rules are those of
# configs/gains/alos_pid.yaml. MSS CRAFT/AUV/SIMremus100.m (3-D ALOS, control flag 4)
# uses Delta_h = Delta_v = 20 m, gamma = 0.001, a pitch PID of omega 0.8 rad/s, zeta 0.8
# (K_p = M_55 omega^2), LOS observer gain K_f = 0.5, and a sliding-mode heading autopilot
# on a Nomoto model (not a PID), on legs of 200-500 m. Here they left the survey 6 m off
# (10 m with the pitch at 0.8): 20 m of look-ahead against 30 m turns, a crab estimate
# that needs 15 min, and a heading loop too soft for the diagonal model's Munk moment.
# 1. omega = 2 rad/s in pitch and yaw: stable over the +-15 % plant box (needs >= 1.5), and
#    K_p = 8.33 x 4 = 33 N m/rad meets the fins' 3.62 N m at 0.11 rad of heading error: the
#    most this vehicle's fins allow (3 rad/s would saturate at 0.05 rad).
# 2. zeta = 0.8 - 3.0 / (2 x 2 x 8.33) = 0.71: the closed loop's 0.8 with d55, d66.
# 3. Delta_h = Delta_v = 5 m: U/Delta = 0.3 rad/s below the filter's 1 rad/s and the
#    autopilot's 2 rad/s, a sixth of the turns' 30 m radius. Measured on the survey: 8 m ->
#    3.5 m steady max, 5 m -> 3.2 m, both set by the drift after the stop (below).
# 4. gamma = U / (2 Delta^2) = 1.5 / 50 = 0.03 rad/(m s).
# Filter: 1 rad/s, MSS's K_f = 0.5 doubled to stay above U/Delta.
controller: alos_pid
delta_h: 5.0         # m, rule 3 (MSS SIMremus100.m: 20)
delta_v: 5.0         # m, rule 3 (MSS: 20)
gamma_h: 0.03        # rad/(m s), rule 4 (MSS: 0.001)
gamma_v: 0.03        # rad/(m s), rule 4 (MSS: 0.001)
m_theta_deg: 20.0    # deg, bound M_theta of |alpha_c^|, |beta_c^| (MSS: 20)
mu: 0.05             # projection width (13.52) as a fraction of M_theta, chosen
k_s: 1.0             # 1/s, along-track gain of s', chosen
filter:              # reference filter, critically damped
  omega_theta: 1.0   # rad/s
  omega_psi: 1.0     # rad/s
pitch:               # rules 1 and 2 (MSS SIMremus100.m: omega 0.8, zeta 0.8)
  omega: 2.0         # rad/s
  zeta: 0.71         # closed loop 0.8 with d55 = 3.0
yaw:                 # rules 1 and 2
  omega: 2.0         # rad/s
  zeta: 0.71         # closed loop 0.8 with d66 = 3.0
roll:                # PD holding phi = 0, chosen
  omega: 1.0         # rad/s
  zeta: 0.8
surge:               # PI with damping feedforward, chosen
  omega: 0.5         # rad/s: K_p,u = m11 omega, K_i,u = K_p,u omega / 10
model_feedforward: true   # nominal Coriolis and centripetal terms of (13.1) fed forward
