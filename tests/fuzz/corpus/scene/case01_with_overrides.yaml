# The paper's case 1: validation against the NMRI rolling-tank experiment
# (spec section 4). 20% filling, 10 deg roll at 2.79 rad/s (the first natural
# frequency), dx = 0.006 m, fixed dt = 5e-5 s, 10 s.
name: case01
tank: {length: 1.2, height: 0.6, wall_layers: 4}
fluid: {depth: 0.12}
resolution: {dx: 0.006}
time: {end: 10.0, dt: 5.0e-5}
physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
motion: {type: roll, amplitude_deg: 10, omega: 2.79}
probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
gauges: [{name: G1, x: 0.05}, {name: G2, x: 1.15}]
output: {snapshot_every: 0.25, formats: [vtp], probe_every: 5.0e-4}
reference:
  P1: {peaks: [3281.14, 3093.10, 3229.13, 3240.02]}
#--set
motion.omega=4.0
resolution.dx=0.02
baffles=[{type: T, x: 0.6, height: 0.1, top_width: 0.2}]
