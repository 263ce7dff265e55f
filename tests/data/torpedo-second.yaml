# A second torpedo AUV for the tests: invented numbers of a plausible 2 m vehicle, not a
# real one, chosen to differ from REMUS 100 everywhere and to take every departure of the
# choices block, a given rigid body (heavier than the spheroid, slightly buoyant), a given
# added-mass matrix with off-diagonal terms, the CG off the centre line and fins off it.
# munk_terms stays `zeroed`: with the whole C_A the hull is unstable (it spirals at 1500
# rpm: r = 0.83 rad/s after 20 s), since in this model the fins give no lift from the flow's
# incidence, only from their angle; tests/test_torpedo_plant.py checks `full` at fixed states.
plant: torpedo
name: second torpedo (test vehicle, invented numbers)
source: tests/data/torpedo-second.yaml (invented for tests/test_torpedo_plant.py)
water:
  density: 1025.0
  gravity: 9.80665
hull:
  length: 2.0
  diameter: 0.22
  planform_area_factor: 0.8
  drag_coefficient: 0.35
  oswald_efficiency: 0.8
mass:
  rigid_body:
    kind: given
    mass: 60.0
    inertia: [0.42, 17.5, 17.8]
  cg: [0.01, 0.002, 0.015]
  cb: [0.012, 0.0, 0.0]
  buoyancy: 590.0
added_mass:
  kind: matrix
  matrix:
    - [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
    - [0.0, 55.0, 0.0, 0.0, 0.0, 2.0]
    - [0.0, 0.0, 56.0, 0.0, -2.1, 0.0]
    - [0.0, 0.0, 0.0, 0.12, 0.0, 0.0]
    - [0.0, 0.0, -2.1, 0.0, 12.5, 0.0]
    - [0.0, 2.0, 0.0, 0.0, 0.0, 12.0]
damping:
  surge_time_constant: 15
  sway_time_constant: 12
  heave_time_constant: 18
  roll_damping_ratio: 0.4
  pitch_damping_ratio: 0.7
  yaw_time_constant: 2
crossflow:
  cd_2d: 1.1
fins:
  rudder:
    area_each: 0.011
    count: 2
    cl_delta: 1.2
    position: [-0.92, 0.0, -0.03]
    limit_deg: 25
    time_constant: 0.2
  stern:
    area_each: 0.012
    count: 2
    cl_delta: 1.5
    position: [-0.95, 0.004, 0.01]
    limit_deg: 20
    time_constant: 0.15
propeller:
  diameter: 0.18
  thrust_deduction: 0.12
  wake_fraction: 0.1
  kt_0: 0.5
  kq_0: 0.08
  j_max: 0.8
  kt_j_max: 0.2
  kq_j_max: 0.035
  limit_rpm: 1800
  time_constant: 0.7
choices:
  roll_torque_factor: 0.3
  advance_speed: water
  crossflow_strips: 30
  crossflow_rule: midpoint
  crossflow_vertical: true
  munk_terms: zeroed
  damping_fade_rate: 2.0
  current_frame: rotation
