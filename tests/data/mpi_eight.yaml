# The eight cases of tests/test_mpi.cpp run 4 times longer: the study of the
# MPI speed-up measurement in docs/cluster.md (about 22 s serially at one thread).
study: eight
base:
  tank: {length: 0.6, height: 0.4}
  fluid: {depth: 0.12}
  resolution: {dx: 0.03}
  time: {end: 9.6, dt: 2.5e-4}
  motion: {type: roll, amplitude_deg: 8, omega: 8.0}
  probes: [{name: P1, x: 0.57, y: 0.0}, {name: P3, x: 0.6, y: 0.06}]
  output: {probe_every: 0.005}
cases:
  a: {}
  b: {motion: {amplitude_deg: 4}}
  c: {baffles: [{type: vertical, x: 0.3, height: 0.09, thickness: 0.09}]}
  d: {time: {end: 14.4}}
  e: {resolution: {dx: 0.02}, time: {dt: 1.5e-4}}
  f: {motion: {omega: 6.0}}
  g: {fluid: {depth: 0.16}}
  h: {motion: {amplitude_deg: 6}, time: {end: 4.8}}
