# The scaling benchmark's largest tank (issue 18's 2-thread speed-up target):
# case 1's tank and filling at dx = 0.000387 m, 999,226 particles (961,930
# fluid), the step 0.9 of the CFL limit; `slosh bench --scaling` builds the
# same tank. Timed from rest:
#
#   slosh bench --scene studies/bench/tank_1e6.yaml --steps 30 --repeat 3
name: tank_1e6
tank: {length: 1.2, height: 0.6, wall_layers: 4}
fluid: {depth: 0.12}
resolution: {dx: 0.0003867542293867539}
time: {end: 10.0, dt: 3.4249e-6}
physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
motion: {type: roll, amplitude_deg: 10, omega: 2.79}
output: {snapshot_every: 0, probe_every: 5.0e-4}
