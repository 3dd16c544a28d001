# Which baffle family does best under one material budget? Every family of
# docs/optimize.md is searched in turn with the same budget, the same
# excitation as studies/optimize/single_vertical.yaml (30% filling, 8 deg,
# 3.357 rad/s) and the paper's 0.024 m plate. The budget is the paper's case 22
# (three verticals at 0.8 D: 0.0104 m^2/m), which lets every family be built at
# about its paper size; the double T and the double vertical + horizontal of
# the paper (cases 19 and 21) exceed it and must shrink.
#
#   slosh --threads 1 optimize studies/optimize/layouts.yaml --out out/opt/layouts
#
# 64 runs at the search dx (8 per family: enough for COBYLA to build its
# simplex and take a few steps in 2-5 parameters; raise max_evals to search
# each family properly), the bare tank and 7 paper designs beside them (~65 s
# each, ~80 min), and the best 3 again at dx = 0.006 with the bare tank and
# case 22 (~9 min each, ~45 min): about 2 h on one free core (docs/optimize.md).
optimization: layouts
description: "all baffle families under the material of case 22 (30% filling, 8 deg, 3.357 rad/s)"
base:
  from: ../paper/table4.yaml
  case: case06
# The coarse model of studies/optimize/single_vertical.yaml (dx 0.012, plates
# run as 4 dx = 0.048 m stand-ins, delta-SPH 0.1; the re-runs at dx 0.006 with
# the paper's model and plates). A stand-in shelf grows downwards from its top
# surface: one whose stand-in would cover P3 is refused before it is run.
resolution: {dx: 0.012, fine_dx: 0.006, rerun_best: 3, min_layers: 4}
time: {end: 6.0, dt: 9.0e-5}
fine_time: {end: 6.0, dt: 5.0e-5}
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
  - family: horizontal            # shelves on both walls; P3 (0.15 m) must stay clear of the right one
    params: {height: {min: 0.4, max: 1.6, start: 0.6}, length: {min: 0.05, max: 0.3, start: 0.15}}
    fixed: {thickness: 0.024}
    wall: both
  - family: double_T
    params: {height: {min: 0.4, max: 1.6, start: 0.6}, spacing: {min: 0.25, max: 0.8, start: 0.4},
             top_width: {min: 0.03, max: 0.2, start: 0.08}}
    fixed: {centre: 0.6, thickness: 0.024}
  - family: vertical_horizontal
    params: {height: {min: 0.4, max: 1.4, start: 0.8}, horizontal_height: {min: 0.4, max: 1.6, start: 0.6},
             horizontal_length: {min: 0.03, max: 0.15, start: 0.08}}
    fixed: {x: 0.6, thickness: 0.024}
    wall: both
  - family: double_vertical_horizontal
    params: {height: {min: 0.4, max: 1.4, start: 0.6}, spacing: {min: 0.25, max: 0.8, start: 0.4},
             horizontal_height: {min: 0.4, max: 1.6, start: 0.6}, horizontal_length: {min: 0.03, max: 0.12, start: 0.05}}
    fixed: {centre: 0.6, thickness: 0.024}
    wall: both
  - family: triple_vertical
    params: {height: {min: 0.4, max: 1.6, start: 0.8}, spacing: {min: 0.15, max: 0.45, start: 0.3}}
    fixed: {centre: 0.6, thickness: 0.024}
  - family: plates                # a vertical plate on the bottom and a free horizontal plate
    plates: [vertical, horizontal]
    params: {p0_x: {min: 0.3, max: 0.9, start: 0.6}, p0_length: {min: 0.4, max: 1.4, start: 0.8},
             p1_x: {min: 0.06, max: 0.9, start: 0.2}, p1_y: {min: 0.4, max: 1.6, start: 1.2},
             p1_length: {min: 0.05, max: 0.3, start: 0.1}}
    fixed: {p0_y: 0.0, thickness: 0.024}
constraints:
  material_area: case22
  wall_clearance: 0.05
  roof_clearance: 0.05
  bottom_clearance: 0.03
  plate_clearance: 0.05
  probe_clearance: 0.005
optimizer:
  algorithm: cobyla
  max_evals: 64
  xtol: 0.01
  ftol: 0.002
  initial_step: 0.25
compare:
  study: ../paper/table4.yaml
  # The paper's designs at H_b = 0.8 D, one per family.
  cases: [case11, case14, case17, case19, case20, case21, case22]
  fine_cases: [case22]
output:
  keep_runs: fine
