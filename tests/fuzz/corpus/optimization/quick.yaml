# The set-up's main job (`bash scripts/setup.sh run`): a small baffle design
# search that answers the tool's question at coarse fidelity in about ten
# minutes on two idle cores. Which of a single vertical baffle and a T, each
# with its height and one more dimension free, takes most load off the walls
# and the bottom of the paper's resonant tank (30% filling, 8 deg,
# 3.357 rad/s) with no more steel than the paper's case 19 (the double T, its
# recommended design: 0.0141 m^2/m)? The paper's case 13 (T at 1.0 D) and
# case 19 are scored beside it, in the same scene at the same fidelity.
#
#   slosh --threads 2 optimize studies/optimize/quick.yaml --out out/quick
#
# Coarse on purpose: the search model of studies/optimize/single_vertical.yaml
# (dx 0.012, plates run as 4 dx = 0.048 m stand-ins, delta-SPH 0.1, 6 s: three
# roll periods from rest, so the start-up transient and the first three
# impacts), 6 designs per family, and no re-run at the paper's dx. The answer
# is a ranking at that fidelity, one run (one sample) per design; the shipped
# single_vertical.yaml and layouts.yaml studies re-run the best designs at
# dx 0.006 (docs/optimize.md).
optimization: quick
description: "vertical or T baffle under the material of the paper's double T (30% filling, 8 deg, 3.357 rad/s), coarse"
base:
  from: ../paper/table4.yaml
  case: case06
resolution: {dx: 0.012, min_layers: 4}
time: {end: 6.0, dt: 9.0e-5}
search_scene:
  physics: {delta: 0.1}
objective:
  terms: {P1: 0.2, P3: 0.2, right: 0.2, left: 0.2, bottom: 0.2}
  combine: weighted
  peaks: filtered
design:
  - family: vertical
    params: {height: {min: 0.4, max: 1.6, start: 1.0}, x: {min: 0.3, max: 0.9, start: 0.6}}
    fixed: {thickness: 0.024}
  - family: T
    params: {height: {min: 0.4, max: 1.6, start: 0.8}, top_width: {min: 0.05, max: 0.4, start: 0.2}}
    fixed: {x: 0.6, thickness: 0.024}
constraints:
  material_area: case19
  wall_clearance: 0.05
  roof_clearance: 0.05
  bottom_clearance: 0.03
  probe_clearance: 0.005
optimizer:
  algorithm: cobyla
  max_evals: 12
  xtol: 0.01
  ftol: 0.002
  initial_step: 0.25
compare:
  study: ../paper/table4.yaml
  cases: [case13, case19]
output:
  keep_runs: all
