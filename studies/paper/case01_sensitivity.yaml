# Case 1 settled (issue 15, docs/validation.md "Case 1: what the experiment can
# be compared with"): the paper's set-up run long enough to see its periodic
# state, and the sensitivity of peak 1 to what the paper does not state.
#
#   slosh --threads 1 study studies/paper/case01_sensitivity.yaml --out out/case01_sens
#
# Every case is studies/paper/case01.yaml (dx 0.006, dt 5e-5, roll 10 deg at
# 2.79 rad/s about the tank centre, impulsive start from rest) with sensor
# probes beside the point probe P1 (docs/peaks.md, "Sensors"):
#   P1_d5, P1_d10     sensing faces of 5 and 10 mm centred on P1
#   P1_r2k            P1 as an integrating sensor sampled at 2 kHz (the mean
#                     over each 0.5 ms output interval, not a point sample)
#   P1_d10_r2k        both
# long:          24 s (10.7 periods): every period's P1 peak, the periodic state
# bottom_centre: the roll about the bottom centre [0.6, 0] instead of the tank centre
# phase180:      theta = -10 sin(omega t): the first half-roll the other way
# ramp2:         the roll ramped in over 2 periods (motion.ramp) instead of impulsively
study: case01_sensitivity
description: "case 1: 24 s, sensors, and peak 1 against roll centre, start phase and ramp"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.12}
  resolution: {dx: 0.006}
  time: {end: 10.0, dt: 5.0e-5}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
  motion: {type: roll, amplitude_deg: 10, omega: 2.79}
  probes:
    - {name: P1, x: 1.17, y: 0.0}
    - {name: P1_d5, x: 1.17, y: 0.0, diameter: 0.005}
    - {name: P1_d10, x: 1.17, y: 0.0, diameter: 0.01}
    - {name: P1_r2k, x: 1.17, y: 0.0, rate_hz: 2000}
    - {name: P1_d10_r2k, x: 1.17, y: 0.0, diameter: 0.01, rate_hz: 2000}
    - {name: P3, x: 1.2, y: 0.15}
  gauges: [{name: G1, x: 0.05}, {name: G2, x: 1.15}]
  output: {snapshot_every: 0, probe_every: 5.0e-4}
  reference:
    P1: {peaks: [3281.14, 3093.10, 3229.13, 3240.02]}
cases:
  long: {time: {end: 24.0}}
  bottom_centre: {motion: {centre: [0.6, 0.0]}}
  phase180: {motion: {phase_deg: 180}}
  ramp2: {motion: {ramp: 2}}
