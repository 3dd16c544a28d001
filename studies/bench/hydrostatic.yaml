# The tank at rest of the test `solver: a tank at rest settles to hydrostatic
# pressure` (30% filling, dx = 0.015 m, 2 s), as a scene, for the CFL sweep of
# scripts/cfl_sweep.sh (docs/performance.md, "Fewer steps"): the bottom
# probes' mean over 1.5-2 s against rho g D = 1764 Pa.
name: hydrostatic
tank: {length: 1.2, height: 0.6, wall_layers: 4}
fluid: {depth: 0.18}
resolution: {dx: 0.015}
time: {end: 2.0, dt: 1.3284e-4}
physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
motion: {type: none}
probes: [{name: B1, x: 0.3, y: 0.0}, {name: B2, x: 0.6, y: 0.0}, {name: B3, x: 0.9, y: 0.0}]
output: {snapshot_every: 0, probe_every: 1.0e-3}
