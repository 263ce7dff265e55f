# Point-to-point navigation (section 13.6.2): six waypoints in 3-D with 90 and 135 degree
# turns and depth changes; a lead-in leg from the start to waypoint 0 and corner curves of
# 4 m arcs through every waypoint (passed within 0.11 m; 0.49 m for waypoint 0, 5.2 m from
# the start); the virtual vessel stops at the last waypoint (13.96).
name: waypoints
kind: waypoints
vehicle: ../configs/vehicles/stand-in.yaml
gains: ../configs/gains/stand-in.yaml
waypoints:
  points:                        # m, NED
    - [-100.0, -10.0, 0.0]
    - [50.0, -10.0, 10.0]
    - [50.0, 140.0, 25.0]
    - [-100.0, 140.0, 15.0]
    - [-100.0, 40.0, 5.0]
    - [0.0, 40.0, 20.0]
  radius: 4.0                    # m, arcs of the corner curves (corners: through)
  calm_radius: 10.0              # m, disturbance fades at the last waypoint
initial:
  position: [-105.0, -11.0, -1.0]
  attitude: [0.0, 0.0, 0.1]
  s: auto
speed:                           # u0 = 2 (1 - e^(-0.1 d_ep)) e^(-0.5 d_e), d_ep = path left
  law: '13.96'
  u0_star: 2.0
  chi1: 0.1
  chi2: 0.5
disturbance:
  preset: chapter
simulation:
  duration: 500.0
  step: 0.002
  output_step: 0.1
