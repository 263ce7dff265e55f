# The head-to-head of issue 14: the chapter's adaptive backstepping controller (do_pan)
# beside the baseline of 3-D adaptive line-of-sight guidance with PID autopilots
# (alos_pid), on the same vehicle, mission and sea, each with a Monte Carlo whose run i
# draws the same plant (and current) for both controllers (same seed, same dispersion).
# docs/comparison.md gives the measured table and what it shows. Not part of CI:
#
#     auvpf batch suites/compare.yaml --workers 2
#
# A scenario switches the controller with overrides {controller: alos_pid}: each mission
# names the alos_pid gains tuned for its vehicle in its key gains_for
# (configs/gains/alos_pid.yaml, alos_pid-lauv.yaml, alos_pid-remus100.yaml). The
# expectations hold what was measured, with a margin.
name: compare
scenarios:
  # --- the section 13.7 helix on the stand-in vehicle --------------------------------
  - name: helix-do_pan
    mission: ../missions/helix.yaml
    runs: 20
    seed: 14
    dispersion: {parameter_spread: 0.15}     # section 13.7: true plant within +-15 % of nominal
    expectations:
      - fraction(status == ok) >= 0.85       # measured 18/20 = 0.9 ok (2 draws stop on a guard in the start-up dive)
      - fraction(steady.dist_path_max <= 0.05) >= 0.85   # m; measured 18/20 (every draw that ended ok; at most 0.0301)
  - name: helix-alos_pid
    mission: ../missions/helix.yaml
    overrides: {controller: alos_pid}
    runs: 20
    seed: 14
    dispersion: {parameter_spread: 0.15}
    expectations:
      - fraction(status == ok) >= 0.95       # measured 20/20 ok (with MSS's NPS-AUV gains 17/20)
      - steady.dist_path_max <= 0.25         # m, every run; measured at most 0.169
      - p95(steady.dist_path_max) <= 0.2     # m; measured p95 0.147, median 0.119

  # --- the LAUV helix in a 0.25 m/s cross current, with its actuator limits -----------
  - name: lauv-current-do_pan
    mission: ../missions/lauv-helix-current.yaml
    runs: 10
    seed: 14
    dispersion: {parameter_spread: 0.15, current_speed_spread: 0.2, current_direction_spread: 0.5}
    expectations:
      - status == ok
      - p95(steady.dist_path_max) <= 0.08    # m; measured p95 0.0528, max 0.0549
  - name: lauv-current-alos_pid
    mission: ../missions/lauv-helix-current.yaml
    overrides: {controller: alos_pid}
    runs: 10
    seed: 14
    dispersion: {parameter_spread: 0.15, current_speed_spread: 0.2, current_direction_spread: 0.5}
    expectations:
      - status == ok
      - steady.dist_path_max <= 0.5          # m, every run; measured at most 0.372 (MSS's gains: 50.6 median)
      - p95(steady.dist_path_max) <= 0.45    # m; measured p95 0.369, median 0.302

  # --- a waypoint survey: the REMUS 100 lawnmower in a Gauss-Markov current ------------
  - name: survey-do_pan
    mission: ../missions/remus100-survey.yaml
    runs: 10
    seed: 14
    dispersion: {parameter_spread: 0.15}
    expectations:
      - status == ok
      - waypoints.in_order == true
      - p95(steady.dist_path_max) <= 0.05    # m; measured p95 0.0275, max 0.0277
  - name: survey-alos_pid
    mission: ../missions/remus100-survey.yaml
    overrides: {controller: alos_pid}
    runs: 10
    seed: 14
    dispersion: {parameter_spread: 0.15}
    expectations:
      - status == ok
      - waypoints.in_order == true
      - steady.dist_path_max <= 0.3          # m, every run; measured at most 0.204 (MSS's gains: 6.35 median)
      - p95(steady.dist_path_max) <= 0.25    # m; measured p95 0.196, median 0.169

  # --- a +-15 % off-nominal plant: the helix with every mass and inertia 15 % above, -----
  # every damping coefficient 15 % below what the controller believes (the stand-in), the
  # corner of section 13.7's box that is hardest to stop; the Monte Carlo disperses the
  # disturbances and the start instead of the plant
  - name: off-nominal-do_pan
    mission: ../missions/helix.yaml
    overrides: &off_nominal
      nominal_vehicle: ../configs/vehicles/stand-in.yaml
      vehicle: {m11: 247.25, m22: 304.75, m33: 304.75, m44: 46.0, m55: 92.0, m66: 92.0,
                d11: 59.5, d22: 85.0, d33: 85.0, d44: 25.5, d55: 42.5, d66: 42.5,
                d_u2: 85.0, d_v2: 170.0, d_w2: 170.0, d_p2: 8.5, d_q2: 85.0, d_r2: 85.0,
                d_u3: 8.5, d_v3: 17.0, d_w3: 17.0, d_p3: 0.85, d_q3: 8.5, d_r3: 8.5}
    runs: 10
    seed: 14
    dispersion: &off_nominal_mc {parameter_spread: 0.0, disturbance_amplitude_spread: 0.15, disturbance_phase: true,
                                 position_sigma: 2.0, attitude_sigma: 0.05}
    expectations:
      - status == ok
      - p95(steady.dist_path_max) <= 0.05    # m; measured p95 0.0347, max 0.0348
  - name: off-nominal-alos_pid
    mission: ../missions/helix.yaml
    overrides:
      <<: *off_nominal
      controller: alos_pid
    runs: 10
    seed: 14
    dispersion: *off_nominal_mc
    expectations:
      - status == ok
      - steady.dist_path_max <= 0.25         # m, every run; measured at most 0.175 (MSS's gains: 9.59 median)
      - p95(steady.dist_path_max) <= 0.2     # m; measured p95 0.167, median 0.131
