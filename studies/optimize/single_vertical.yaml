# Height and position of one vertical baffle standing on the bottom, at 30%
# filling (D = 0.18 m) under resonant roll (8 deg, 3.357 rad/s), with no more
# plate than the paper's case 10 (a 0.024 m plate as tall as the water:
# 0.00432 m^2/m). docs/optimize.md explains every key.
#
#   slosh --threads 1 optimize studies/optimize/single_vertical.yaml --out out/opt/single_vertical
#
# Multi-fidelity. The paper's model (no density diffusion) holds the 0.024 m
# plate at the paper's dx = 0.006 m (case 10 runs 10 s, docs/geometry.md), but
# at coarser dx fluid pouring over the baffle top is driven into the plate and
# the run stops (measured on case 10: dx 0.0088 at t = 1.46 s, dx 0.008 at
# 1.27 s, dx 0.012 with a 0.048 m plate at 1.12 s, dx 0.008 with delta-SPH
# 0.1 at 1.17 s; docs/optimize.md). With both, a plate drawn 4 spacings
# (0.048 m) thick and delta-SPH density diffusion 0.1, case 10 runs the full
# 6 s at dx = 0.012. So:
#   search: dx = 0.012, plates thinner than 4 dx run as 4 dx stand-ins (same
#     height, centre and material as designed), delta = 0.1, 6 s (three
#     excitation periods, three impacts on the right wall), dt 1.75e-4: about
#     18 s of one idle core per design, 24 designs plus the bare tank and
#     cases 10-12 in ~9 min;
#   re-run: the best two, the bare tank and case 10 at the paper's dx = 0.006
#     with the paper's model and the real plate, 6 s: ~9 min each, ~36 min.
# Whether the coarse model ranks the best two as the fine one does is in
# summary.json (fine.order_holds).
optimization: single_vertical
description: "one vertical baffle, height and position, material of case 10 (30% filling, 8 deg, 3.357 rad/s)"
base:
  from: ../paper/table4.yaml   # the paper's case 6: the tank, the water, the roll, probes P1 and P3
  case: case06
resolution:
  dx: 0.012
  fine_dx: 0.006
  rerun_best: 2
  min_layers: 4
# dt 1.75e-4 is Courant 0.30 (c0 dt / h) at dx = 0.012, inside the CFL number
# 0.3 measured safe (docs/performance.md, "Fewer steps"): the hydrostatic and
# off-resonance tests hold at it, and this search at 9e-5 and at 1.75e-4 finds
# the same best design with the same order of the best three (8 designs and
# cases 10-12 each way). It is half the steps of the 9e-5 (Courant 0.15) this
# study used before. The re-runs keep the paper's 5e-5 (Courant 0.17).
time: {end: 6.0, dt: 1.75e-4, cfl: 0.3}
fine_time: {end: 6.0, dt: 5.0e-5}
search_scene:
  physics: {delta: 0.1}
objective:
  # Mean impact peaks of the 10 Hz low-pass filtered histories (docs/peaks.md),
  # each divided by the bare tank's. P1 and P3 are the paper's right-wall
  # probes; both bulkhead forces are in because the roll is antisymmetric and an
  # off-centre baffle could move impacts from the right wall to the left one.
  terms: {P1: 0.2, P3: 0.2, right: 0.2, left: 0.2, bottom: 0.2}
  combine: weighted
  peaks: filtered
design:
  family: vertical
  params:
    height: {min: 0.4, max: 1.6, start: 0.8}   # fraction of D; the budget caps it at 1.0 for this thickness
    x: {min: 0.3, max: 0.9, start: 0.6}        # m from the left wall
  fixed: {thickness: 0.024}                    # the paper's plate stock
constraints:
  material_area: case10        # 0.00432 m^2/m
  wall_clearance: 0.05
  roof_clearance: 0.05
  probe_clearance: 0.02
optimizer:
  algorithm: cobyla
  max_evals: 24
  xtol: 0.01                   # of each range: 0.012 D in height, 6 mm in x
  ftol: 0.002
  initial_step: 0.25
compare:
  study: ../paper/table4.yaml
  cases: [case10, case11, case12]
  fine_cases: [case10]
output:
  keep_runs: fine
