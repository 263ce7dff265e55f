# The LAUV (configs/vehicles/lauv.yaml) on a helix it can follow at its cruise speed, with
# its actuator limits, in a constant cross current of 0.25 m/s that the controller is not
# told about (it sees the current only through its effect on the vehicle).
name: lauv-helix-current
kind: path_following
vehicle: ../configs/vehicles/lauv.yaml
gains: ../configs/gains/lauv.yaml
path:                    # radius 25 m: at 1.5 m/s a yaw rate of 0.06 rad/s, descending 0.5 m/rad
  type: helix
  centre: [0.0, 0.0, 10.0]
  radius: 25.0
  dz_per_rad: 0.5
  start_angle: 3.141592653589793   # p_d(0) = (-25, 0, 10)
  turn: clockwise
initial:                 # 8 m outside the helix, cruising at 1.5 m/s (the fins need flow)
  position: [-33.0, -5.0, 8.0]
  attitude: [0.0, 0.0, -0.3]
  velocity: [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
  s: auto
speed:                   # u0 = 1.65 (1 - 0.5 e^(-0.5 t)) e^(-0.5 d_e) (13.44): 1.49 m/s at d_e = 0.2 m
  u0_star: 1.65
  chi1: 0.5
  chi2: 0.5
  chi3: 0.5
current:                 # flowing east at 0.25 m/s, across the helix's axis
  model: constant
  velocity: [0.0, 0.25, 0.0]
disturbance:
  preset: none
  # The bounds the designer allows for (13.9): what the 0.25 m/s current can add to the
  # damping at the cruise speed U0 = 1.5 m/s (Vc = 0.25 m/s, the vehicle's values):
  # surge d11 Vc + d_u2 (2 U0 Vc + Vc^2) = 2.55 N; sway d22 Vc + d_v2 Vc^2 = 10.75 N; yaw the
  # Munk moment |m11 - m22| U0 Vc = 5.6 N m; heave, roll, pitch small allowances. Without
  # them (bounds 0) the run ends ok but not converged: d_e reaches 0.74 m.
  assumed_bound: [2.55, 10.75, 1.0, 0.1, 1.0, 5.6]
actuators:
  # Thruster: uuv_simulator lauv_description/urdf/snippets.xacro (thrustMax 50 N, thrustMin
  #   -50 N; first-order dynamics, timeConstant 0.05 s, taken here as the lag of the thrust).
  # Fins: four, each moved on its own (fins 0-3 of urdf/actuators.xacro, at x = -0.4 m,
  #   0.04 m off the axis); lift L = 0.5 rho S C_L alpha U^2 with rho 1028, area 0.0064 m^2,
  #   C_L = 3.0 (snippets.xacro): 9.869 N/rad at 1 m/s; fin time constant 0.2 s (snippets.xacro).
  #   The model's joint limits are +-90 deg; CHOSEN: +-0.35 rad (20 deg), within which the
  #   linear lift law holds. At U_REF = 1.5 m/s: 9.869 x 0.35 x 1.5^2 = 7.77 N a fin; pitch and
  #   yaw by a pair at 0.4 m: 2 x 7.77 x 0.4 = 6.22 N m; roll by all four, deflected
  #   differentially, at 0.04 m: 4 x 7.77 x 0.04 = 1.24 N m (each limit with the other axes idle).
  tau_u: {max: 50.0, time_constant: 0.05}     # N, min -50 N
  tau_p: {max: 1.24, time_constant: 0.2}      # N m at 1.5 m/s
  tau_q: {max: 6.22, time_constant: 0.2}      # N m at 1.5 m/s
  tau_r: {max: 6.22, time_constant: 0.2}      # N m at 1.5 m/s
  scale_with_speed: 1.5                       # m/s: fin moments scale with (u_r/1.5)^2, u_r the surge speed through the water
simulation:
  duration: 200.0        # s: two and a half turns
  step: 0.002            # s, RK4
  output_step: 0.1
gains_for:                       # the baseline's gains for this vehicle (README, `gains_for`)
  alos_pid: ../configs/gains/alos_pid-lauv.yaml
