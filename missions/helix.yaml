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
  # Not part of the chapter's case. Adaptive steps of Bogacki-Shampine 3(2). With the
  # printed adaptation gains (diag(10)) on the stand-in vehicle the closed loop is stiff
  # in the 28 m/s start-up transient (eigenvalues near -4e5 1/s at t = 0.2 s) and mildly
  # so later (about -1e3 1/s): fixed-step RK4 diverges at 0.01, 0.005 and 0.002 s and needs
  # 0.0005 s (800 000 steps, 3.2 s), where bs3 takes about 170 000 steps of 3
  # evaluations (0.7 s), small ones only where needed, and is more accurate. method:
  # dopri5 (about 128 000 steps of 6) and method: rk4 with step: 0.0005 also run this
  # case; see docs/controller.md, "Integration and step size".
  method: bs3
  rtol: 1.0e-6          # per-step error tolerances
  atol: 1.0e-6
  output_step: 0.1      # s
gains_for:                       # the baseline's gains for this vehicle (README, `gains_for`)
  alos_pid: ../configs/gains/alos_pid.yaml
