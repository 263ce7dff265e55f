# Monte Carlo robustness of the section 13.7 helix case with the chapter's dispersion:
# true plant parameters within +-15 % of nominal (the controller believes nominal),
# disturbance biases and amplitudes within +-15 % with random phases, and a dispersed
# initial pose. Full 400 s runs: 100 runs take about 3 minutes on 2 cores.
#
#     auvpf batch suites/robustness.yaml --workers 2
#
# Not part of CI: with the committed controller some runs diverge in the start-up
# transient (near t = 7-9 s), so this suite fails; it is the acceptance test for a more
# robust start-up (section 13.5).
name: robustness
scenarios:
  - name: helix-chapter-dispersion
    mission: ../missions/helix.yaml
    runs: 100
    seed: 2024
    dispersion:
      parameter_spread: 0.15             # section 13.7: true values within +-15 %
      disturbance_amplitude_spread: 0.15
      disturbance_phase: true
      position_sigma: 5.0                # m, per axis
      attitude_sigma: 0.05               # rad, per angle
    expectations:
      - status == ok
      - steady.d_e_max <= 0.5            # m, every run
      - p95(steady.d_e_max) <= 0.25      # m
      - p95(steady.gamma1_abs_max) <= 0.2    # rad
      - p95(steady.gamma2_abs_max) <= 0.2    # rad
