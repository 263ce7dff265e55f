# Sensing preset survey_grade (`sensing: {preset: survey_grade}`): a navigation-grade INS (ring-laser or
# fibre-optic gyros) aided by a navigation-grade DVL, a quartz pressure sensor and USBL
# fixes; the navigation solution is output at the control rate (the INS propagates it
# between fixes). Units SI (m, rad, m/s, rad/s). sigma: white noise of each update; bias:
# standard deviation of a Gauss-Markov bias of time constant bias_tau (constant, drawn
# once per run, when bias_tau is absent). CHOSEN = no published figure found; DERIVED = computed
# from the cited figures as shown.
#
# Sources
# [T13] K. Tang, J. Wang, W. Li, W. Wu, "A Novel INS and Doppler Sensors Calibration Method
#       for Long Range Underwater Vehicle Navigation", Sensors 13(11), 2013
#       (MDPI; its abstract, DOI not checked here): 0.03 deg/h (1 sigma) ring-laser gyros, DVL
#       0.5 % V +- 0.5 cm/s; INS/DVL about 1 permille (river) to 2 permille (sea) of the
#       distance travelled (CEP).
# [SBG] SBG Systems, Apogee Series hardware manual (APOGEEHM.1.5 / Apogee Subsea
#       APOGEESUBSEAHM.1.1), sections 2.3.3-2.3.5
#       (https://manualshive.com/en/manual/sbg-systems/apogee-surface-series/1205146?page=12):
#       roll/pitch 0.005-0.015 deg, heading 0.01-0.06 deg (aided); INS-mode validity
#       thresholds attitude 0.025 deg, heading 0.08 deg.
# [PZ]  Pizzi Instruments, high-precision digital quartz level meter (Paroscientific sensor),
#       (https://pizzi-instruments.it/en/products/high-precision-digital-quartz-level-meter-2):
#       accuracy 0.01 % of full scale.
# [USBL] "Ultra-short baseline acoustic positioning system", Grokipedia (secondary source,
#       https://grokipedia.com/page/Ultra-short_baseline_acoustic_positioning_system):
#       0.06 % to 1-2 % of slant range depending on model; vivu.tv "How accurate is USBL?"
#       (https://vivu.tv/how-accurate-is-usbl/): under 0.1 % of slant range (Drms).
# [HO]  HoloOcean 2.0.1 documentation, DVL sensor
#       (https://byu-holoocean.github.io/holoocean-docs/v2.0.1/sensors/sensors/dvl-sensor.html):
#       example 20 Hz, VelSigma 0.02626 m/s.
position:
  # DERIVED: horizontal drift 0.1 % of distance [T13, river] at 1.5 m/s is 1.5 mm/s; USBL
  # fixes at 1 Hz, 0.1 % of a 100 m slant range = 0.1 m [USBL], bound it: a Gauss-Markov
  # bias with tau = 100 s (CHOSEN: the aiding filter's time constant) and
  # sigma = 0.001 x 1.5 m/s x 100 s = 0.15 m. White part 0.02 m (CHOSEN, under the fix
  # accuracy). z: 0.01 % FS of a 100 m (10 bar) quartz sensor = 0.01 m [PZ].
  sigma: [0.02, 0.02, 0.01]
  bias: [0.15, 0.15, 0.0]
  bias_tau: [100.0, 100.0, 100.0]
attitude:
  # roll, pitch 0.01 deg = 1.7e-4 rad, heading 0.05 deg = 8.7e-4 rad [SBG] (between the
  # aided 0.03 deg and the INS-mode threshold 0.08 deg); all white (CHOSEN split).
  sigma: [1.7e-4, 1.7e-4, 8.7e-4]
velocity:
  # DVL, body frame: 0.5 % V + 0.5 cm/s [T13] at 1.5 m/s = 1.25 cm/s, taken as 0.0125 m/s
  # white (DERIVED); 5 Hz ping rate and 1 % lost pings (CHOSEN; [HO] pings at 20 Hz).
  sigma: 0.0125
  rate: 5.0
  dropout: 0.01
angular_rate:
  # gyros: bias 0.03 deg/h = 1.45e-7 rad/s [T13], constant per run; white noise 1e-5 rad/s
  # at the control rate (CHOSEN: an angle random walk of about 0.01 deg/sqrt(h) sampled at
  # 20 Hz; no published figure found in the sources above).
  sigma: 1.0e-5
  bias: 1.45e-7
