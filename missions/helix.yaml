# The section 13.7 case: follow x_d = -90 cos s, y_d = 90 sin s, z_d = 3 s.
name: helix
kind: path_following
vehicle: ../configs/vehicles/stand-in.yaml
gains: ../configs/gains/section-13.7.yaml
path:
  type: helix
  centre: [0.0, 0.0, 0.0]
  radius: 90.0           # m
  dz_per_rad: 3.0        # m/rad, z down: the helix descends
  start_angle: 3.141592653589793   # rad: p_d(0) = (-90, 0, 0)
  turn: counterclockwise # a = pi - s, so x_d = -90 cos s, y_d = 90 sin s
initial:
  position: [-145.0, -15.0, -5.0]   # m, NED
  attitude: [0.0, 0.2, 0.5]         # rad, (phi, theta, psi)
  velocity: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  s: 0.0
speed:                  # u0 = 5 (1 - 0.8 e^(-2t)) e^(-0.5 d_e)  (13.44)
  u0_star: 5.0          # m/s
  chi1: 0.8
  chi2: 2.0             # 1/s
  chi3: 0.5             # 1/m
disturbance:
  preset: chapter       # tau_E,i = 0.2 m_ii (1 + 0.1 sin(0.2 t)) on every axis
simulation:
  duration: 400.0       # s
  # RK4 step. Not part of the chapter's case. With the printed adaptation gains
  # (diag(10)) on the stand-in vehicle the closed loop is stiff during the 28 m/s
  # start-up transient: fixed-step RK4 diverges at 0.01 s (t = 0.23 s), 0.005 s
  # (t = 0.33 s) and 0.002 s (t = 0.21 s); it converges at 0.001 s and, with margin,
  # at 0.0005 s. See docs/controller.md, "Step size".
  step: 0.0005          # s
  output_step: 0.1      # s
