# The time-to-solution comparison against DualSPHysics v5.0 (issue 18,
# docs/performance.md "Time to solution against DualSPHysics"): the SPHERIC
# sloshing tank (benchmark 10's 0.9 x 0.508 m tank, low filling, 0.093 m of
# water) rolled 4 deg about the centre of its bottom, dx = 0.003 m, 0.2 s,
# the adaptive step. DualSPHysics' CPU solver took 22.6-24.8 s for it on this
# kind of machine (2 threads, 12,107 particles, 4,456 steps).
#
# c0 is DualSPHysics' own for this tank (coefsound 20 x sqrt(g x 0.093 m)):
# the same equation of state it solves. time.cfl 0.3 is the CFL number measured
# safe (docs/performance.md, "Fewer steps"); the solver's defaults are c0 25
# and CFL 0.2. scripts/time_to_solution.py times all four combinations.
#
#   slosh --threads 2 run studies/bench/dsph_tank.yaml --out out/dsph --quiet
name: dsph_tank
tank: {length: 0.9, height: 0.508, wall_layers: 4}
fluid: {depth: 0.093}
resolution: {dx: 0.003}
time: {end: 0.2, dt: adaptive, cfl: 0.3}
physics: {rho0: 1000, c0: 19.09, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
# benchmark 10's roll period, 1.919 s
motion: {type: roll, amplitude_deg: 4, omega: 3.274, centre: [0.45, 0.0]}
probes: [{name: P1, x: 0.0, y: 0.02}, {name: P2, x: 0.9, y: 0.02}]
gauges: [{name: G1, x: 0.05}, {name: G2, x: 0.85}]
output: {snapshot_every: 0, probe_every: 1.0e-3}
