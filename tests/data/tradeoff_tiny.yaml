# A trade-off small enough for the test suite (seconds): the paper's resonant
# tank at dx 0.03 for 1.5 s, two families, two budgets, four runs a budget,
# one fine re-run level at dx 0.024. Numbers from it mean nothing physically;
# the tests check the machinery and the report against its own CSV files.
optimization: tiny
description: "test trade-off: vertical or T under two budgets, very coarse"
base:
  from: ../../studies/paper/table4.yaml
  case: case06
resolution: {dx: 0.03, fine_dx: 0.024, min_layers: 3}
time: {end: 1.5, dt: 2.0e-4}
objective:
  terms: {P1: 0.5, right: 0.5}
  combine: weighted
  peaks: filtered
design:
  - family: vertical
    params: {height: {min: 0.4, max: 1.6, start: 1.0}}
    fixed: {x: 0.6, thickness: 0.024}
  - family: T
    params: {height: {min: 0.4, max: 1.4, start: 0.8}, top_width: {min: 0.05, max: 0.3, start: 0.1}}
    fixed: {x: 0.6, thickness: 0.024}
constraints:
  wall_clearance: 0.05
  roof_clearance: 0.05
  probe_clearance: 0.005
tradeoff:
  material: [case11, case13]
  fine: budgets
optimizer:
  algorithm: cobyla
  max_evals: 4
  xtol: 0.05
  initial_step: 0.3
compare:
  study: ../../studies/paper/table4.yaml
  cases: [case11, case13]
  fine_cases: [case13]
output:
  keep_runs: all
