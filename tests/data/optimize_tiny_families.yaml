# Two design spaces searched side by side, small enough for the MPI tests (a
# few seconds a run): the paper's resonant tank at dx 0.03 for 1.0 s, a
# vertical plate and a T, three search runs each, the paper's case 10 and
# case 13 beside them. Its numbers mean nothing physically; the test checks
# that searching the spaces at once over MPI ranks gives the serial answer.
optimization: tiny_families
description: "test optimization: a vertical plate or a T, very coarse"
base:
  from: ../../studies/paper/table4.yaml
  case: case06
resolution: {dx: 0.03, min_layers: 3}
time: {end: 1.0, dt: 2.0e-4}
objective:
  terms: {P1: 0.5, right: 0.5}
  combine: weighted
  peaks: filtered
design:
  - family: vertical
    params: {height: {min: 0.4, max: 1.6, start: 1.0}}
    fixed: {x: 0.6, thickness: 0.024}
  - family: T
    params: {height: {min: 0.4, max: 1.0, start: 0.8}}
    fixed: {x: 0.6, thickness: 0.024, top_width: 0.2}
constraints:
  wall_clearance: 0.05
  roof_clearance: 0.05
  probe_clearance: 0.005
optimizer:
  algorithm: cobyla
  max_evals: 6
  xtol: 0.05
  initial_step: 0.3
compare:
  study: ../../studies/paper/table4.yaml
  cases: [case10, case13]
output:
  keep_runs: none
