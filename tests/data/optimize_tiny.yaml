# An optimization small enough for the fault tests (a few seconds): the
# paper's resonant tank at dx 0.03 for 1.0 s, one vertical plate, three
# search runs, no fine re-runs. Its numbers mean nothing physically; the
# tests check that kills, full disks and read-only folders leave the study
# resumable and its outputs whole.
optimization: tiny_single
description: "test optimization: one vertical plate, very coarse"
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
constraints:
  wall_clearance: 0.05
  roof_clearance: 0.05
  probe_clearance: 0.005
optimizer:
  algorithm: cobyla
  max_evals: 3
  xtol: 0.05
  initial_step: 0.3
output:
  keep_runs: all
