# A tank at rest (issue 28; docs/solver.md, "Shepard filter"): 1.2 m x 0.6 m
# at 30% filling (D = 0.18 m), no motion, 60 s, at the paper's fixed step.
# Probes at y = 0.15 m (3 cm under the calm surface, where the paper's P3
# sits; hydrostatic rho g (D - y) = 294 Pa) on the right wall and mid-tank,
# at mid-depth on the right wall (882 Pa), and on the bottom mid-tank
# (1764 Pa). scripts/rest_drift.sh runs it at each dx and prints the 2-s
# means of every probe and wall load.
name: rest_tank
tank: {length: 1.2, height: 0.6, wall_layers: 4}
fluid: {depth: 0.18}
resolution: {dx: 0.02}
time: {end: 60.0, dt: 5.0e-5}
physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
motion: {type: none}
probes:
  - {name: W15, x: 1.2, y: 0.15}
  - {name: M15, x: 0.6, y: 0.15}
  - {name: W09, x: 1.2, y: 0.09}
  - {name: B, x: 0.6, y: 0.0}
output: {snapshot_every: 0, probe_every: 1.0e-2}
