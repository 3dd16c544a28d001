# Stiff and extreme scenes at coarse resolution (docs/stability.md). Each case
# must either complete with the run-health invariants holding, or be stopped
# with a one-line diagnosis: refused at load (a time step over the stability
# limit) or caught by the health check while running. None may write NaN.
#
#   slosh stability --out out/stability            # this file, at dx = 0.02
#   slosh stability --tiny --out out/stability_ci  # dx = 0.04, runs cut to 0.5 s (CI)
#
# Base: the paper's case 1 tank (20% filling, 10 deg at 2.79 rad/s, the first
# natural frequency), coarse. Fixed steps are chosen against the CFL limit
# cfl h / c0 = 0.2 * 1.23 * 0.02 / c0; the runner scales them with dx when
# another spacing is asked for, so every case keeps its Courant number.
# Cases named too_large_dt* are expected to be stopped; the suite fails if
# one completes.
study: stability
description: "stiff and extreme scenes: completed with invariants, or caught"
base:
  tank: {length: 1.2, height: 0.6, wall_layers: 4}
  fluid: {depth: 0.12}
  resolution: {dx: 0.02}
  time: {end: 10.0, dt: 1.6e-4}
  physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8}
  motion: {type: roll, amplitude_deg: 10, omega: 2.79}
  probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
  output: {snapshot_every: 0, probe_every: 1.0e-3}
cases:
  reference: {}
  # stiff equation of state: c0 x3 and x10 with the matching CFL step
  stiff_c0_x3: {physics: {c0: 75}, time: {dt: 5.3e-5, end: 5.0}}
  stiff_c0_x10: {physics: {c0: 250}, time: {dt: 1.6e-5, end: 5.0}}
  # large roll
  roll_20deg: {motion: {amplitude_deg: 20}}
  roll_30deg: {motion: {amplitude_deg: 30}}
  # shallow and nearly full (the liquid hits the roof)
  fill_10pct: {fluid: {depth: 0.06}, motion: {omega: 2.0}}
  fill_90pct: {fluid: {depth: 0.54}, motion: {omega: 4.77}}
  # excitation at twice the first natural frequency
  omega_2x_natural: {motion: {omega: 5.59}}
  # a long run
  long_60s: {time: {end: 60.0}}
  # a baffle at the thinnest thickness the resolution can represent (3h - dx)
  thinnest_baffle: {baffles: [{type: vertical, x: 0.6, height: 0.08, thickness: thinnest}]}
  # time steps past the limit: refused at load (2x the limit) ...
  too_large_dt_refused: {time: {dt: 4.0e-4}}
  # ... and past the real stability limit while passing the load check with
  # a permissive time.cfl = 1 (Courant 0.9): must be caught while running
  too_large_dt_caught: {time: {cfl: 1.0, dt: 9.0e-4}}
