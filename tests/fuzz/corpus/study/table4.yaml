# The paper's Table 4: a tank with baffles at 30% filling (D = 0.18 m) under
# resonant roll (8 deg, 3.357 rad/s), baffle thickness d = 0.024 m (spec
# section 6), with case 6 (no baffle) as the reference. H_b is the height of
# a baffle's highest surface: D = 0.18, 0.8D = 0.144, 0.6D = 0.108 m.
# Dimensions the paper's text does not give (top width of a T, length of a
# horizontal plate and whether it is attached to the side walls, spacing of
# double and triple baffles) take the defaults of docs/geometry.md; they are
# written out here so that this file is the whole layout. Each case is drawn
# in docs/geometry.md.
#
#   slosh run studies/paper/table4.yaml --case case10 --out out/case10
#   slosh draw studies/paper/table4.yaml --case case10 --out case10.png
study: table4
description: "Zhang et al. 2024, Table 4: baffles at 30% filling, theta0 = 8 deg, omega = 3.357 rad/s"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.18}
  resolution: {dx: 0.006}
  time: {end: 10.0, dt: 5.0e-5}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  gauges: [{name: G1, x: 0.05}, {name: G2, x: 1.15}]
  output: {snapshot_every: 0.25, formats: [vtp], probe_every: 5.0e-4}
cases:
  # reference: no baffle (Table 2, case 6)
  case06: {}
  # single vertical baffle on the bottom at the centre
  case10: {baffles: [{type: vertical, x: 0.6, height: 0.18, thickness: 0.024}]}
  case11: {baffles: [{type: vertical, x: 0.6, height: 0.144, thickness: 0.024}]}
  case12: {baffles: [{type: vertical, x: 0.6, height: 0.108, thickness: 0.024}]}
  # T: the vertical plate with a horizontal plate on top (top surface at H_b)
  case13: {baffles: [{type: T, x: 0.6, height: 0.18, top_width: 0.2, thickness: 0.024}]}
  case14: {baffles: [{type: T, x: 0.6, height: 0.144, top_width: 0.2, thickness: 0.024}]}
  case15: {baffles: [{type: T, x: 0.6, height: 0.108, top_width: 0.2, thickness: 0.024}]}
  # horizontal: a plate on each side wall, top surface at H_b
  case16: {baffles: [{type: horizontal, y: 0.18, length: 0.15, wall: both, thickness: 0.024}]}
  case17: {baffles: [{type: horizontal, y: 0.144, length: 0.15, wall: both, thickness: 0.024}]}
  case18: {baffles: [{type: horizontal, y: 0.108, length: 0.15, wall: both, thickness: 0.024}]}
  # combined baffles, H_b = 0.8D
  case19: {baffles: [{type: double_T, x: [0.4, 0.8], height: 0.144, top_width: 0.2, thickness: 0.024}]}
  case20:
    baffles:
      - {type: vertical_horizontal, x: 0.6, height: 0.144, horizontal_y: 0.144, horizontal_length: 0.15,
         wall: both, thickness: 0.024}
  case21:
    baffles:
      - {type: double_vertical_horizontal, x: [0.4, 0.8], height: 0.144, horizontal_y: 0.144,
         horizontal_length: 0.15, wall: both, thickness: 0.024}
  case22: {baffles: [{type: triple_vertical, x: [0.3, 0.6, 0.9], height: 0.144, thickness: 0.024}]}
