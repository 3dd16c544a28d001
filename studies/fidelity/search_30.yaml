# The searches' coarse model (single_vertical.yaml's search fidelity: dx
# 0.012, delta-SPH 0.1, 0.024 m plates run as 0.048 m = 4 dx stand-ins at the
# same heights and centre lines, dt 1.75e-4 s = Courant 0.30 at c0 25, 6 s
# from rest) on six of Table 4's designs at 30 % filling under the resonant
# roll: the bare tank, two vertical plates, a T, shelves at 0.8 D (case 16's at D
# would cover P3 as a 4-dx plate) and the double T.
# Issue 32, items 2 and 3: what c0, what step and what run length the search
# needs (docs/performance.md, "Fewer steps per run"). Each variant is this
# file with --set, three replicas, its own folder:
#
#   slosh --threads 1 study studies/fidelity/search_30.yaml --replicas 3 --parallel-cases 2 --out out/fid/c25
#   ... --set physics.c0=18 --set time.dt=2.4306e-4 --out out/fid/c18   (Courant 0.30 at c0 18)
#   ... --set physics.c0=12 --set time.dt=3.6458e-4 --out out/fid/c12   (Courant 0.30 at c0 12)
#   ... --set time.cfl=0.4 --set time.dt=2.3333e-4 --out out/fid/cfl04  (Courant 0.40 at c0 25)
#   scripts/fidelity_scores.py out/fid/c25 out/fid/c18 out/fid/c12 out/fid/cfl04
#
# and for the run length, 20 periods from rest and after a 3-period ramp:
#
#   ... --case case06 --case case10 --case case13 --case case19 --set time.end=37.44 --out out/fid/long
#   ... (the same) --set motion.ramp=3 --out out/fid/long_ramp
#   scripts/fidelity_scores.py --length out/fid/long out/fid/long_ramp
study: search_30
description: "search fidelity (dx 0.012, delta 0.1, 4-dx plates, Courant 0.30), six Table 4 designs at 30 %, 8 deg at 3.357 rad/s"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.18}
  resolution: {dx: 0.012}
  time: {end: 6.0, dt: 1.75e-4, cfl: 0.3}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8, delta: 0.1}
  motion: {type: roll, amplitude_deg: 8, omega: 3.357}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  output: {snapshot_every: 0, probe_every: 5.0e-4}
cases:
  case06: {}
  case10: {baffles: [{type: vertical, x: 0.6, height: 0.18, thickness: 0.048}]}
  case11: {baffles: [{type: vertical, x: 0.6, height: 0.144, thickness: 0.048}]}
  case13: {baffles: [{type: T, x: 0.6, height: 0.18, top_width: 0.2, thickness: 0.048}]}
  case17: {baffles: [{type: horizontal, y: 0.144, length: 0.15, wall: both, thickness: 0.048}]}
  case19: {baffles: [{type: double_T, x: [0.4, 0.8], height: 0.144, top_width: 0.2, thickness: 0.048}]}
