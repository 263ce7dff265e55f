# A lawnmower survey by the REMUS 100 (configs/vehicles/remus100.yaml) at a constant depth
# of 15 m: three 150 m lanes 60 m apart, joined by U-turns of radius 30 m (two cut corners
# each), at 1.5 m/s through the water, with its actuator limits, in a Gauss-Markov current
# of about 0.1 m/s flowing north-east that the controller is not told about. The virtual
# vessel stops at the last waypoint (13.96), and the run ends when the vehicle comes within
# 1 m of it (waypoints.end_within: the survey is over), at t = 373.8 s. A torpedo vehicle
# cannot hold station there in a current (no sway or heave thrust, fins idle at rest):
# runs that went on past the arrival failed in the Monte Carlo of suites/ci.yaml at
# t = 375.2-375.4 s (the turn of section 13.5 stalled, guard 12). A faster stop (chi1 =
# 0.5 or 1 1/m) meets the guard d_e >= d_e* of (13.40) instead: the propeller (14 N, 1 s
# lag) cannot brake the vehicle as fast as the virtual vessel stops.
name: remus100-survey
kind: waypoints
vehicle: ../configs/vehicles/remus100.yaml
gains: ../configs/gains/remus100.yaml
waypoints:
  points:                        # m, NED: lanes along north, at 15 m depth
    - [0.0, 0.0, 15.0]
    - [150.0, 0.0, 15.0]
    - [150.0, 60.0, 15.0]
    - [0.0, 60.0, 15.0]
    - [0.0, 120.0, 15.0]
    - [150.0, 120.0, 15.0]
  # 30 m: a U-turn at 1.5 m/s (yaw rate 0.05 rad/s) asks the fins for about 2.2 N m against
  # the diagonal model's Munk moment (m11 - m22) u v, 60 % of their 3.6 N m; at 15 m the
  # turn asked more than the fins give and the run stalled in a turn of section 13.5.
  radius: 30.0
  corners: cut
  end_within: 1.0                # m: the run ends within 1 m of the last waypoint, the survey done (CHOSEN: the
                                 # dispersed runs of suites/ci.yaml stall 0.60-0.68 m from it; see the top of the file)
initial:
  # 30 m before the first lane, on its line, crabbing into the current's mean (0.1 m/s
  # toward 0.8 rad) as a vehicle under way would: heading asin(-0.0717/1.5) = -0.0478 rad,
  # 1.5 m/s through the water along the body axis, so 1.5680 m/s over the ground along the
  # lane, (u, v) = 1.5680 (cos, -sin)(-0.0478) in the body frame.
  position: [-30.0, 0.0, 15.0]
  attitude: [0.0, 0.0, -0.0478]
  velocity: [1.5662, 0.0750, 0.0, 0.0, 0.0, 0.0]
  s: auto
speed:                           # u0 = 1.65 (1 - e^(-0.3 d_ep)) e^(-0.5 d_e) (13.96): 1.49 m/s at d_e = delta_e = 0.2 m
  law: '13.96'
  u0_star: 1.65
  chi1: 0.3                      # 1/m: the virtual vessel slows in the last 10 m
  chi2: 0.5
current:
  # Gauss-Markov speed and direction relaxing toward their means (auvpf.currents):
  # speed 0.1 m/s (standard deviation 0.005 sqrt(60/2) = 0.027 m/s), within 0.02-0.2 m/s;
  # flowing toward azimuth 0.8 rad (north-east, across the lanes), standard deviation
  # 0.02 sqrt(120/2) = 0.15 rad, within 0.3-1.3 rad. Chosen values. With a mean of 0.2 m/s
  # the run stalls: the diagonal model's Munk moment (m11 - m22) u_r v_r in the U-turns
  # (34.6 kg x 1.5 m/s x 0.1 m/s = 5.2 N m at a relative sway of 0.1 m/s) outgrows the
  # fins' 3.6 N m; Prestero's full model has N_uv = -24.0 kg/m, with the fins' and the
  # hull's lift, where the diagonal one keeps only the added-mass part, -34.6 kg/m.
  model: gauss_markov
  speed: {mean: 0.1, time_constant: 60.0, noise: 0.005, limits: [0.02, 0.2]}
  azimuth: {mean: 0.8, time_constant: 120.0, noise: 0.02, limits: [0.3, 1.3]}
  seed: 7
disturbance:
  # The propeller's torque on the hull, Prestero's K_prop = -0.543 N m at the cruise speed
  # (as transcribed in REMUS.m, see the vehicle file): a constant roll moment.
  axes: {p: {bias: -0.543}}
  # The bounds the designer allows for (13.9): what the current, at its largest 0.2 m/s,
  # can add to the damping at the cruise speed U0 = 1.5 m/s (Vc = 0.2 m/s, the vehicle's
  # values): surge d11 Vc + d_u2 (2 U0 Vc + Vc^2) = 1.35 N; sway d22 Vc + d_v2 Vc^2 = 13.8 N;
  # roll the propeller torque with a margin, 0.6 N m; heave and pitch small allowances;
  # yaw CHOSEN 1 N m: the Munk-moment bound |m11 - m22| U0 Vc = 10.4 N m is 2.9 times
  # what the fins give, and with it tau_r is at a limit 10 % of the time (2.9 % with 1 N m)
  # for the same distance to the path (0.061 m); in a steady crab the relative flow is
  # along the body and the Munk moment vanishes.
  assumed_bound: [1.35, 13.8, 1.0, 0.6, 1.0, 1.0]
actuators:
  # Propeller: CHOSEN max 14 N, the drag of this model at the REMUS 100's top speed of
  #   2.5 m/s (PythonVehicleSimulator remus100.py and MSS remus100.m: 2.5 m/s at 1525 rpm):
  #   1.62 x 2.5^2 + 1.5705 x 2.5 = 14.05 N; astern the same; lag 1.0 s, the propeller time
  #   constant T_n of remus100.py.
  # Fins: Prestero's fin moments M_uuds = N_uudr = -6.15 kg/rad (moment per u^2 and per rad
  #   of the stern-plane pair or the rudder pair); largest angle 15 deg (remus100.py
  #   deltaMax_r, deltaMax_s; MSS remus100.m uses 20 deg); fin time constant 0.1 s
  #   (remus100.py T_delta). At U_REF = 1.5 m/s: 6.15 x 1.5^2 x 0.2618 = 3.62 N m.
  # Roll: the REMUS 100 has no roll actuator. ASSUMED: its two stern planes deflected
  #   differentially, each giving half of Prestero's Z_uuds = -9.64 kg/rad at a CHOSEN arm
  #   of 0.1 m (the hull radius 0.095 m): 2 x 4.82 x 0.1 x 1.5^2 x 0.2618 = 0.568 N m, just
  #   above the propeller torque. With tau_p near zero (max 0.001 N m) the survey still
  #   converges and the roll settles where the restoring moment W z_G sin(phi) balances the
  #   propeller torque, asin(0.543/5.86) = 0.093 rad (README, "Your vehicle in a current").
  tau_u: {max: 14.0, time_constant: 1.0}      # N
  tau_p: {max: 0.568, time_constant: 0.1}     # N m at 1.5 m/s (assumed, see above)
  tau_q: {max: 3.62, time_constant: 0.1}      # N m at 1.5 m/s
  tau_r: {max: 3.62, time_constant: 0.1}      # N m at 1.5 m/s
  scale_with_speed: 1.5                       # m/s: fin moments scale with (u_r/1.5)^2, u_r the surge speed through the water
simulation:
  duration: 420.0                # s: the arrival comes at 373.8 s (376.3 s at most in suites/ci.yaml); the steady window is the last 40 %
  step: 0.005                    # s, RK4 (the fastest lag is 0.1 s)
  output_step: 0.1
gains_for:                       # the baseline's gains for this vehicle (README, `gains_for`)
  alos_pid: ../configs/gains/alos_pid-remus100.yaml
