# Parking (section 13.6.1): from the section 13.7 start to (0, 0, 20) m, heading north,
# level, under the chapter's disturbances, which fade near the parking point.
name: parking
kind: parking
vehicle: ../configs/vehicles/stand-in.yaml
gains: ../configs/gains/stand-in.yaml
parking:
  position: [0.0, 0.0, 20.0]     # m, NED (x_p, y_p, z_p)
  attitude: [0.0, 0.0, 0.0]      # rad (phi_p = 0, theta_p, psi_p)
  calm_radius: 10.0              # m: disturbance x (1 - exp(-(r/10)^4))
initial:
  position: [-145.0, -15.0, -5.0]
  attitude: [0.0, 0.2, 0.5]
  velocity: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  s: auto                        # docs/controller.md, "Starting"
speed:                           # u0 = 2 (1 - e^(-0.1 d_ep)) e^(-0.5 d_e)  (13.96)
  law: '13.96'
  u0_star: 2.0                   # m/s
  chi1: 0.1                      # 1/m
  chi2: 0.5                      # 1/m
disturbance:
  preset: chapter
simulation:
  duration: 300.0                # s
  step: 0.002                    # s: stable with these gains (docs/controller.md, "Integration and step size")
  output_step: 0.1               # s
gains_for:                       # the baseline's gains for this vehicle (README, `gains_for`)
  alos_pid: ../configs/gains/alos_pid.yaml
