# The service-envelope trade-off (issue 31, docs/envelope.md): which single
# vertical or T baffle, under the steel of the paper's case 11 and of its case
# 19, takes most load off the walls and the bottom of the paper's tank over
# the fillings it sails at, each rolled 8 degrees at its own first natural
# frequency, weighted by an operational profile. Heights are metres above the
# bottom (design.heights: metres): one plate at every filling.
#
#   mpirun --allow-run-as-root -np 2 slosh --threads 1 tradeoff studies/optimize/tradeoff_envelope.yaml --out out/tradeoff_envelope
#   slosh report out/tradeoff_envelope --html
#
# The profile (the share of service time at each filling; illustrative, state
# your own): 10 % 0.15, 20 % 0.20, 30 % 0.25, 50 % 0.25, 70 % 0.15. The
# objective leaves out P3 (0.15 m above the bottom is dry at rest at 10 and
# 20 %): P1 (the bottom corner) and the three wall loads, equally weighted.
# The search model of studies/optimize/tradeoff_quick.yaml (dx 0.012, 0.048 m
# stand-in plates, delta-SPH 0.1) at dt 1.75e-4 (Courant 0.30), 10 s from
# rest (3 to 7 periods: the start-up transient is in), one run per design and
# condition, 5 designs per family and budget, no fine re-run.
optimization: tradeoff_envelope
description: "vertical or T baffle under case 11's and case 19's steel over fillings 10-70 % at resonance, 8 deg, weighted by an operational profile, coarse"
base:
  from: ../paper/table4.yaml
  case: case06
resolution: {dx: 0.012, min_layers: 4}
time: {end: 10.0, dt: 1.75e-4, cfl: 0.3}
search_scene:
  physics: {delta: 0.1}
conditions:
  - {name: f10, filling: 0.1, motion: {omega_ratio: 1.0}, weight: 0.15}
  - {name: f20, filling: 0.2, motion: {omega_ratio: 1.0}, weight: 0.20}
  - {name: f30, filling: 0.3, motion: {omega_ratio: 1.0}, weight: 0.25}
  - {name: f50, filling: 0.5, motion: {omega_ratio: 1.0}, weight: 0.25}
  - {name: f70, filling: 0.7, motion: {omega_ratio: 1.0}, weight: 0.15}
objective:
  terms: {P1: 0.25, right: 0.25, left: 0.25, bottom: 0.25}
  combine: weighted
  peaks: filtered
design:
  - family: vertical
    heights: metres
    params: {height: {min: 0.06, max: 0.30, start: 0.144}, x: {min: 0.3, max: 0.9, start: 0.6}}
    fixed: {thickness: 0.024}
  - family: T
    heights: metres
    params: {height: {min: 0.06, max: 0.30, start: 0.108}, top_width: {min: 0.05, max: 0.4, start: 0.08}}
    fixed: {x: 0.6, thickness: 0.024}
constraints:
  wall_clearance: 0.05
  roof_clearance: 0.05
  bottom_clearance: 0.03
  probe_clearance: 0.005
tradeoff:
  material: [case11, case19]
optimizer:
  algorithm: cobyla
  max_evals: 5
  xtol: 0.01
  ftol: 0.002
  initial_step: 0.25
compare:
  study: ../paper/table4.yaml
  cases: [case11, case13, case19]
output:
  keep_runs: none
