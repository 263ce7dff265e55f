# The section 13.7 case, but starting with the vehicle facing straight away from the
# helix (psi = 0.5 + pi): no s(t0) is feasible, so the vehicle first turns with surge
# off (section 13.5) and then follows the helix.
name: helix-turn-first
kind: path_following
vehicle: ../configs/vehicles/stand-in.yaml
gains: ../configs/gains/section-13.7.yaml
path:
  type: helix
  centre: [0.0, 0.0, 0.0]
  radius: 90.0
  dz_per_rad: 3.0
  start_angle: 3.141592653589793
  turn: counterclockwise
initial:
  position: [-145.0, -15.0, -5.0]
  attitude: [0.0, 0.0, 3.641592653589793]   # rad: psi = 0.5 + pi
  s: auto
speed:
  u0_star: 5.0
  chi1: 0.8
  chi2: 2.0
  chi3: 0.5
disturbance:
  preset: chapter
simulation:
  duration: 400.0
  method: bs3           # adaptive steps, as missions/helix.yaml
  rtol: 1.0e-6
  atol: 1.0e-6
  output_step: 0.1
