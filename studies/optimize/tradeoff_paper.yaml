# The trade-off an engineer takes to a design review: for each amount of
# steel between the paper's case 11 (one vertical plate of 0.8 D, 0.00346
# m^2/m) and case 22 (three of them, 0.0104 m^2/m), how much load the best
# single vertical, T or double T baffle takes off the walls and the bottom of
# the paper's resonant tank (30% filling, 8 deg, 3.357 rad/s), and where the
# paper's own designs (cases 10-22 but 16, whose 4 dx stand-in shelf would
# cover probe P3 at the search dx) fall against that front.
#
#   slosh --threads 2 tradeoff studies/optimize/tradeoff_paper.yaml --out out/tradeoff_paper
#   slosh report out/tradeoff_paper --html
#
# Search fidelity as the shipped optimization studies (dx 0.012, plates run as
# 4 dx stand-ins, delta-SPH 0.1, 6 s from rest: the start-up and the first
# three impacts), 12 runs per budget shared by the families, each
# budget's search starting from the best design of each family the smaller
# budgets found, one run
# (one sample) per design. The recommended design of each budget, the bare
# tank and the paper's recommended double T (case 19) are re-run at dx 0.008
# (plates 3 layers thick as designed, 0.024 m); the report says whether the
# front held. Measured on 2 idle cores: 21.2 min under `mpirun -np 2 slosh
# --threads 1` (2026-12-24), 25.4 min as one process of 2 threads
# (2026-12-23; docs/tradeoff.md).
optimization: tradeoff_paper
description: "vertical, T or double T baffle: material against load (30% filling, 8 deg, 3.357 rad/s)"
base:
  from: ../paper/table4.yaml
  case: case06
resolution: {dx: 0.012, fine_dx: 0.008, min_layers: 4}
time: {end: 6.0, dt: 9.0e-5}
fine_time: {end: 6.0, dt: 6.5e-5}
search_scene:
  physics: {delta: 0.1}
objective:
  terms: {P1: 0.2, P3: 0.2, right: 0.2, left: 0.2, bottom: 0.2}
  combine: weighted
  peaks: filtered
design:
  - family: vertical
    params: {height: {min: 0.4, max: 1.6, start: 0.8}, x: {min: 0.3, max: 0.9, start: 0.6}}
    fixed: {thickness: 0.024}
  - family: T
    params: {height: {min: 0.4, max: 1.6, start: 0.6}, top_width: {min: 0.05, max: 0.4, start: 0.08}}
    fixed: {x: 0.6, thickness: 0.024}
  - family: double_T
    params: {height: {min: 0.3, max: 1.4, start: 0.5}, spacing: {min: 0.25, max: 0.8, start: 0.4},
             top_width: {min: 0.03, max: 0.2, start: 0.05}}
    fixed: {centre: 0.6, thickness: 0.024}
constraints:
  wall_clearance: 0.05
  roof_clearance: 0.05
  bottom_clearance: 0.03
  plate_clearance: 0.05
  probe_clearance: 0.005
tradeoff:
  material: {from: case11, to: case22, points: 4}
  fine: budgets
optimizer:
  algorithm: cobyla
  max_evals: 12
  xtol: 0.01
  ftol: 0.002
  initial_step: 0.25
compare:
  study: ../paper/table4.yaml
  cases: [case10, case11, case12, case13, case14, case15, case17, case18, case19, case20, case21, case22]
  fine_cases: [case19]
output:
  keep_runs: fine
