# The paper's tank at 30 % filling in an irregular roll whose peak period is
# the first natural period (3.357 rad/s at model scale: 1.8717 s), stated at
# full scale for a Froude scale of 1:40 (peak period 11.84 s), with a
# significant roll amplitude of 4 degrees (JONSWAP, gamma 3.3), ramped in
# over 2 peak periods. 400 s at model scale is 214 peak periods; the run
# itself is at model scale, the design values at full scale (docs/extremes.md).
#
#   slosh study studies/irregular/resonant_roll.yaml --case case06 --replicas 3 --out out/irr
#   slosh extremes out/irr --out out/irr_extremes
#
# The resolution is the searches' coarse 0.012, where a plate must be at least
# 0.0323 m thick (thickness + dx >= 3h): Table 4's 0.024 m plates stand in as
# 0.036 m (3 dx) plates at the same heights and places, so these cases are a
# screen of Table 4's designs, not Table 4's values.
study: resonant_roll
description: "paper's tank, 30 % filling, irregular roll at the first natural period, Hs-equivalent 4 deg, 1:40"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.18}
  resolution: {dx: 0.012}
  time: {end: 400.0, dt: adaptive}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
  motion:
    type: irregular
    dof: roll
    spectrum: {significant_amplitude: 4, peak_period: 11.837, gamma: 3.3}
    scale: 40
    ramp: 2
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  output: {snapshot_every: 0, probe_every: 1.0e-3}
  measurement: {exposure_hours: 3, design_probability: 0.1}
cases:
  case06: {}
  case10: {baffles: [{type: vertical, x: 0.6, height: 0.18, thickness: 0.036}]}
  case13: {baffles: [{type: T, x: 0.6, height: 0.18, top_width: 0.2, thickness: 0.036}]}
  case19: {baffles: [{type: double_T, x: [0.4, 0.8], height: 0.144, top_width: 0.2, thickness: 0.036}]}
