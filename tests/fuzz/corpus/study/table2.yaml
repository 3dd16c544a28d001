# The paper's Table 2: the tank without baffles under forced roll (spec
# section 5). Filling 30/50/70% of H = 0.6 m -> depth 0.18/0.30/0.42 m.
# Paper's Table 3, mean P3 impact peak at 30% filling (Pa):
#   theta0 4 deg: 630 (omega 2), 1726 (3.357), 878 (5)      -> cases 2, 3, 4
#   theta0 8 deg: 906 (omega 2), 3796 (3.357), 1410 (5)     -> cases 5, 6, 7
# Cases 8 and 9 are the 50% and 70% fillings at their first natural frequency.
#
#   slosh run studies/paper/table2.yaml --case case06 --out out/case06
study: table2
description: "Zhang et al. 2024, Table 2: no baffles, roll amplitude, frequency and filling"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.18}
  resolution: {dx: 0.006}
  time: {end: 10.0, dt: 5.0e-5}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
  motion: {type: roll, amplitude_deg: 4, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  gauges: [{name: G1, x: 0.05}, {name: G2, x: 1.15}]
  output: {snapshot_every: 0.25, formats: [vtp], probe_every: 5.0e-4}
cases:
  case02: {motion: {amplitude_deg: 4, omega: 2.0}}
  case03: {motion: {amplitude_deg: 4, omega: 3.357}}
  case04: {motion: {amplitude_deg: 4, omega: 5.0}}
  case05: {motion: {amplitude_deg: 8, omega: 2.0}}
  case06: {motion: {amplitude_deg: 8, omega: 3.357}}
  case07: {motion: {amplitude_deg: 8, omega: 5.0}}
  case08: {motion: {amplitude_deg: 8, omega: 4.1}, fluid: {depth: 0.30}}
  case09: {motion: {amplitude_deg: 8, omega: 4.53}, fluid: {depth: 0.42}}
