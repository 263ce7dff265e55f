# Sensing preset low_cost (`sensing: {preset: low_cost}`): a MEMS AHRS, a small DVL, a piezo-resistive
# depth sensor and dead reckoning corrected by occasional acoustic fixes; output at the
# control rate. Units SI. Conventions and labels (CHOSEN, DERIVED) as in survey_grade.yaml.
#
# Sources
# [MTI] Movella, MTi-300 AHRS datasheet, May 2023
#       (https://cdn.shopify.com/s/files/1/0716/3048/7831/files/MTi-300.pdf): roll/pitch
#       0.2 deg RMS, heading 1 deg RMS; gyro noise density 0.01 deg/s/sqrt(Hz), in-run bias
#       stability 10 deg/h.
# [NAV] Moog Crossbow NAV440 datasheet rev B: heading < 1.0 deg rms (magnetic), attitude
#       < 0.4 deg, gyro in-run bias stability < 10 deg/h
#       (https://github.com/nvs-vocabs/L22/files/5294586/Moog_Crossbow_NAV440_Datasheet_revB.pdf).
# [AS]  Microsoft AirSim, AirLib/include/sensors/imu/ImuSimpleParams.hpp (MPU-6000 after
#       D. R. Greenheck, Marquette University thesis, 2009): gyro bias stability 4.6 deg/h
#       with a correlation time of 500 s, angle random walk 0.30 deg/sqrt(h).
# [K14] L. Kang, L. Ye, K. Song, "A Fast in-Motion Alignment Algorithm for DVL Aided SINS",
#       Mathematical Problems in Engineering 2014, 593692
#       (https://www.hindawi.com/journals/mpe/2014/593692/): final position error 1.5 % of
#       the voyage distance.
# [B30] Blue Robotics, Bar30 pressure sensor (MS5837-30BA)
#       (https://github.com/bluerobotics/bar30-pressure-sensor): 2 mm depth resolution,
#       absolute accuracy +-50 mbar (0-6 bar).
# [HO]  HoloOcean 2.0.1 DVL example: 20 Hz, VelSigma 0.02626 m/s
#       (https://byu-holoocean.github.io/holoocean-docs/v2.0.1/sensors/sensors/dvl-sensor.html).
# [CER] Cerulean Sonar, ROV Locator accuracy test at 110 m slant range
#       (https://docs.ceruleansonar.com/c/v/rov-locator/fundamentals-useful-to-system-designers/accuracy-expectations/accuracy-test-110-meter-slant-range):
#       about +-2 deg of bearing and 0.5 m of range error (a low-cost USBL).
position:
  # DERIVED: drift 1.5 % of distance [K14] at 1.5 m/s = 2.25 cm/s, bounded by low-cost
  # acoustic fixes (+-2 deg at 100 m is about 3.5 m [CER]): Gauss-Markov bias with
  # tau = 100 s (CHOSEN) and sigma = 0.015 x 1.5 x 100 = 2.25 m, taken as 2.0 m. White
  # 0.1 m (CHOSEN). z: 2 mm resolution [B30] -> white 0.01 m (CHOSEN above the resolution);
  # offset: the +-50 mbar accuracy (0.5 m) is mostly zeroed at the surface; a constant
  # 0.05 m is kept (CHOSEN).
  sigma: [0.1, 0.1, 0.01]
  bias: [2.0, 2.0, 0.05]
  bias_tau: [100.0, 100.0, null]   # null: constant, drawn once per run (z)
attitude:
  # DERIVED from [MTI] (and [NAV] of the same order): total RMS roll/pitch 0.2 deg =
  # 3.5e-3 rad, heading 1 deg = 0.0175 rad, split into white 1e-3 / 1e-3 / 3e-3 rad and a
  # Gauss-Markov bias sqrt(total^2 - white^2) = 3.3e-3 / 3.3e-3 / 0.017 rad with tau = 60 s
  # (CHOSEN: the AHRS filter's time constant).
  sigma: [1.0e-3, 1.0e-3, 3.0e-3]
  bias: [3.3e-3, 3.3e-3, 0.017]
  bias_tau: 60.0
velocity:
  # DVL: sigma 0.026 m/s [HO]; 5 Hz and 5 % lost pings (CHOSEN, the issue's example).
  sigma: 0.026
  rate: 5.0
  dropout: 0.05
angular_rate:
  # DERIVED: noise density 0.01 deg/s/sqrt(Hz) [MTI] averaged over 1/20 s:
  # 0.01 x sqrt(20) = 0.045 deg/s = 7.8e-4 rad/s at 20 Hz. Bias: 10 deg/h = 4.8e-5 rad/s
  # [MTI], Gauss-Markov with tau = 500 s [AS].
  sigma: 7.8e-4
  bias: 4.8e-5
  bias_tau: 500.0
