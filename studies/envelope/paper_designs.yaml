# The paper's tank over its service envelope (issue 31, docs/envelope.md):
# the bare tank (case 6), cases 10, 13 and 19, and the trade-off's
# recommended T at 30 % filling (height 0.9561 D = 0.1721 m, top width 0.1794
# m, tradeoff_paper.yaml under the default filter, docs/tradeoff.md), each at
# fillings of 10, 20, 30, 50 and 70 % under an 8-degree roll at 0.8, 1.0 and
# 1.2 times that filling's first natural frequency (omega_1 = 2.00, 2.79,
# 3.36, 4.10, 4.53 rad/s). Baffle heights are metres above the bottom: the
# same steel at every filling.
#
#   slosh --threads 2 study studies/envelope/paper_designs.yaml --parallel-cases 2 --out out/envelope
#   slosh report out/envelope --html
#
# The searches' coarse model: dx 0.012, delta-SPH 0.1, the 0.024 m plates run
# as 0.048 m (4 dx) stand-ins at the same heights and centre lines (a screen
# of the designs, not the paper's values; docs/optimize.md), dt 1.75e-4 s
# (Courant 0.30). 12 s from rest: 3 to 10 excitation periods, the start-up
# transient included, one run per cell. At 10 % filling (0.06 m, 5 particle
# layers) and 8 degrees the bottom's high side runs dry even in the quasi-
# static tilt (0.6 tan 8 deg = 0.084 m > 0.06 m): the amplitude is kept, and
# that cell is the coarsest. P3 (0.15 m) is above the still water at 10 and
# 20 %, so the envelope's terms are P1 (bottom corner) and the three wall loads.
study: envelope_paper
description: "paper's tank, bare and cases 10, 13, 19 and the trade-off T, fillings 10-70 %, 8 deg at 0.8/1.0/1.2 omega_1"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.18}
  resolution: {dx: 0.012}
  time: {end: 12.0, dt: 1.75e-4, cfl: 0.3}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8, delta: 0.1}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  output: {snapshot_every: 0, probe_every: 5.0e-4}
cases:
  case06: {}
  case10: {baffles: [{type: vertical, x: 0.6, height: 0.18, thickness: 0.048}]}
  case13: {baffles: [{type: T, x: 0.6, height: 0.18, top_width: 0.2, thickness: 0.048}]}
  case19: {baffles: [{type: double_T, x: [0.4, 0.8], height: 0.144, top_width: 0.2, thickness: 0.048}]}
  tradeoff_T: {baffles: [{type: T, x: 0.6, height: 0.1721, top_width: 0.1794, thickness: 0.048}]}
conditions:
  - {name: f10_r0.8, filling: 0.1, motion: {omega_ratio: 0.8}}
  - {name: f10_r1.0, filling: 0.1, motion: {omega_ratio: 1.0}}
  - {name: f10_r1.2, filling: 0.1, motion: {omega_ratio: 1.2}}
  - {name: f20_r0.8, filling: 0.2, motion: {omega_ratio: 0.8}}
  - {name: f20_r1.0, filling: 0.2, motion: {omega_ratio: 1.0}}
  - {name: f20_r1.2, filling: 0.2, motion: {omega_ratio: 1.2}}
  - {name: f30_r0.8, filling: 0.3, motion: {omega_ratio: 0.8}}
  - {name: f30_r1.0, filling: 0.3, motion: {omega_ratio: 1.0}}
  - {name: f30_r1.2, filling: 0.3, motion: {omega_ratio: 1.2}}
  - {name: f50_r0.8, filling: 0.5, motion: {omega_ratio: 0.8}}
  - {name: f50_r1.0, filling: 0.5, motion: {omega_ratio: 1.0}}
  - {name: f50_r1.2, filling: 0.5, motion: {omega_ratio: 1.2}}
  - {name: f70_r0.8, filling: 0.7, motion: {omega_ratio: 0.8}}
  - {name: f70_r1.0, filling: 0.7, motion: {omega_ratio: 1.0}}
  - {name: f70_r1.2, filling: 0.7, motion: {omega_ratio: 1.2}}
envelope:
  bare: case06
  terms: {P1: 1, right: 1, left: 1, bottom: 1}
  combine: weighted
