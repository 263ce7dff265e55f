# alos_pid constants TUNED for the REMUS 100 (configs/vehicles/remus100.yaml: m55 = m66 =
# 8.33 kg m^2, d55 = d66 = 3.0 N m s/rad, m11 = 31.4, m22 = m33 = 66.0 kg; fins of 3.62 N m
# at 1.5 m/s) at U = 1.5 m/s, for missions/remus100-survey.yaml (lanes and 30 m U-turns in
# a 0.1 m/s current), which names this file in gains_for. The rules are those of
# configs/gains/alos_pid.yaml. MSS CRAFT/AUV/SIMremus100.m (3-D ALOS, control flag 4)
# uses Delta_h = Delta_v = 20 m, gamma = 0.001, a pitch PID of omega 0.8 rad/s, zeta 0.8
# (K_p = M_55 omega^2), LOS observer gain K_f = 0.5, and a sliding-mode heading autopilot
# on a Nomoto model (not a PID), on legs of 200-500 m. The stand-in's former file (MSS's
# NPS-AUV values: the same Delta and gamma, yaw PID omega 1.0) left the survey 6 m off:
# 20 m of look-ahead against 30 m turns, a crab estimate that needs 15 min, and a heading
# loop too soft for the diagonal model's Munk moment.
# 1. omega = 3 rad/s in pitch and yaw: stable over the +-15 % plant box (the linearised
#    sway-yaw loop needs omega >= 1.5), and stiff enough to hold the heading in a U-turn
#    where the fins saturate against the Munk moment: at omega = 2 (and 2.5) one draw of the
#    ten of suites/compare.yaml (run 8: m22 7 % above nominal, m66 6 % below) spun out in
#    the second U-turn (117 N m asked of 3.62 N m of fins) and left the lanes for good; at 3
#    all ten held (steady max 0.12-0.20 m). K_p = 8.33 x 9 = 75 N m/rad reaches the fins at
#    0.048 rad of heading error: they do saturate, briefly, in the turns.
# 2. zeta = 0.8 - 3.0 / (2 x 3 x 8.33) = 0.74: the closed loop's 0.8 with d55, d66.
# 3. Delta_h = Delta_v = 5 m: U/Delta = 0.3 rad/s below the filter's 1 rad/s and the
#    autopilot's 3 rad/s, a sixth of the turns' 30 m radius. Measured on the nominal
#    survey (steady max distance): 10 m -> 0.55 m, 8 m -> 0.29 m, 5 m -> 0.13 m.
# 4. gamma = U / (2 Delta^2) = 1.5 / 50 = 0.03 rad/(m s).
# Filter: 1 rad/s, MSS's K_f = 0.5 doubled to stay above U/Delta = 0.3 rad/s.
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
  omega: 3.0         # rad/s
  zeta: 0.74         # closed loop 0.8 with d55 = 3.0
yaw:                 # rules 1 and 2
  omega: 3.0         # rad/s
  zeta: 0.74         # closed loop 0.8 with d66 = 3.0
roll:                # PD holding phi = 0, chosen
  omega: 1.0         # rad/s
  zeta: 0.8
surge:               # PI with damping feedforward, chosen
  omega: 0.5         # rad/s: K_p,u = m11 omega, K_i,u = K_p,u omega / 10
model_feedforward: true   # nominal Coriolis and centripetal terms of (13.1) fed forward
