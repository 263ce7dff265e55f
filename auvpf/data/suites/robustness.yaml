# Monte Carlo robustness of the section 13.7 helix case with the chapter's dispersion:
# true plant parameters within +-15 % of nominal (the controller believes nominal),
# disturbance biases and amplitudes within +-15 % with random phases, and a dispersed
# initial pose. Full 400 s runs with the mission's adaptive bs3 steps: 100 runs take
# about 49 s on 2 cores, and all 100 pass. With the projection bounds over the +-15 % box
# (docs/controller.md, section 4.7) every draw keeps its true theta within the bounds; with
# the earlier 1.15 |nominal|, 93 of these 100 draws had at least one outside. The comment
# after each threshold is the value measured over the 100 runs.
#
#     auvpf batch suites/robustness.yaml --workers 2
#
# Not part of CI (suites/ci.yaml runs 12 helix runs). With fixed-step RK4 at 0.0005 s,
# 7 of these 100 runs diverged near t = 7-9 s: a stiff moment of the dive there needs
# steps below 1e-6 s, which the adaptive steps take (docs/controller.md, section 4.12).
# Other seeds can still meet the a_e -> 0 singularity of (13.40) there (1 run in 12 of
# seed 13 in suites/ci.yaml's helix Monte Carlo before its pose dispersion was removed).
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
      - steady.d_e_max <= 0.5            # m, every run; 0.2002 at most
      - p95(steady.d_e_max) <= 0.25      # m; 0.2000
      - p95(steady.gamma1_abs_max) <= 0.2    # rad; 0.0051
      - p95(steady.gamma2_abs_max) <= 0.2    # rad; 0.0059
