# The LAUV (configs/vehicles/lauv.yaml) parks at a docking pose (section 13.6.1) from 40 m
# down its approach line, 3 m to the side and 2 m above it, with its actuator limits, in a
# weak current of 0.05 m/s flowing out of the dock (a docking station is laid out to face
# the current: a current across it drifts the parked vehicle sideways, which it cannot
# resist with no sway thrust and idle fins).
name: lauv-dock
kind: parking
vehicle: ../configs/vehicles/lauv.yaml
gains: ../configs/gains/lauv.yaml
parking:
  position: [40.0, 20.0, 8.0]    # m, NED
  attitude: [0.0, 0.0, 0.4]      # rad: level, heading 0.4 rad
initial:                         # p_p - 40 e_p + 3 (-sin 0.4, cos 0.4, 0) - (0, 0, 2), e_p = (cos 0.4, sin 0.4, 0)
  position: [1.989, 7.186, 6.0]
  attitude: [0.0, 0.0, 0.4]
  velocity: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]   # m/s: under way (the fins need flow)
  s: auto
speed:                           # u0 = 1.5 (1 - e^(-0.1 d_ep)) e^(-0.5 d_e) (13.96)
  law: '13.96'
  u0_star: 1.5
  chi1: 0.1
  chi2: 0.5
current:                         # 0.05 m/s toward heading 0.4 + pi: out of the dock
  model: constant
  velocity: [-0.046, -0.0195, 0.0]
disturbance:
  preset: none
  # The bounds the designer allows for (13.9), as in missions/lauv-helix-current.yaml for a
  # 0.05 m/s current at 1 m/s, rounded up.
  assumed_bound: [0.5, 1.5, 0.5, 0.1, 0.5, 1.0]
actuators:                       # as missions/lauv-helix-current.yaml (sources there)
  tau_u: {max: 50.0, time_constant: 0.05}
  tau_p: {max: 1.24, time_constant: 0.2}
  tau_q: {max: 6.22, time_constant: 0.2}
  tau_r: {max: 6.22, time_constant: 0.2}
  scale_with_speed: 1.5            # m/s, as missions/lauv-helix-current.yaml
simulation:
  duration: 150.0
  step: 0.002
  output_step: 0.1
gains_for:                       # the baseline's gains for this vehicle (README, `gains_for`)
  alos_pid: ../configs/gains/alos_pid-lauv.yaml
