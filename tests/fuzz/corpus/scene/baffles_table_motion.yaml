name: seed
tank: {length: 1.2, height: 0.6}
fluid: {depth: 0.18}
resolution: {dx: 0.02}
time: {end: 1.0, dt: adaptive}
motion: {type: roll, amplitude_deg: 8, omega: 3.357, ramp: 0}
baffles:
  - {type: vertical, x: 0.6, height: 0.144, thickness: 0.024}
  - {type: horizontal, y: 0.1, length: 0.15, wall: both, thickness: 0.024}
  - {type: double_T, x: [0.4, 0.8], height: 0.1, top_width: 0.1}
probes: [{name: P1, x: 1.17, y: 0.0}]
physics: {delta: 0.1, c0: 25}
output: {probe_every: 0.01, snapshot_every: 0.5, formats: [vtp, csv]}
reference: {P1: {peaks: [1000, 900]}}
