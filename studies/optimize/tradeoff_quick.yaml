# The set-up's main job (`bash scripts/setup.sh run`): a small trade-off that
# answers the tool's question at coarse fidelity in about two minutes on two
# idle cores (125 s, 2026-12-24). Under the steel of the paper's case 11 (one vertical plate of
# 0.8 D) and of its case 19 (the double T, its recommended design), which
# single vertical or T baffle takes most load off the walls and the bottom of
# the paper's resonant tank (30% filling, 8 deg, 3.357 rad/s), and how much
# does the extra steel buy? The paper's cases 11, 13 (T at 1.0 D) and 19 are
# scored beside them, in the same scene at the same fidelity.
#
#   mpirun -np 2 slosh --threads 1 tradeoff studies/optimize/tradeoff_quick.yaml --out out/tradeoff_quick
#   (or slosh --threads 2 tradeoff ...: the same answer, docs/cluster.md; slower)
#   slosh report out/tradeoff_quick --html
#
# Coarse on purpose: the search model of the shipped studies (dx 0.012, plates
# run as 4 dx = 0.048 m stand-ins, delta-SPH 0.1, 6 s: three roll periods from
# rest, so the start-up transient and the first impacts), 6 runs per budget,
# one run (one sample) per design, and no re-run at a finer dx, so no
# resolution error is measured. studies/optimize/tradeoff_paper.yaml is the
# full version (docs/tradeoff.md).
optimization: tradeoff_quick
description: "vertical or T baffle under case 11's and case 19's steel (30% filling, 8 deg, 3.357 rad/s), coarse"
base:
  from: ../paper/table4.yaml
  case: case06
resolution: {dx: 0.012, min_layers: 4}
# dt 1.75e-4 s is Courant 0.30 at dx 0.012, the step of single_vertical.yaml's
# search (CFL 0.3 measured safe, docs/performance.md, "Fewer steps"); it was
# 9e-5 (Courant 0.15) until 2026-12-24. Half the steps, the same
# recommendations, scores 0.010-0.016 higher (docs/tradeoff.md).
time: {end: 6.0, dt: 1.75e-4, cfl: 0.3}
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
constraints:
  wall_clearance: 0.05
  roof_clearance: 0.05
  bottom_clearance: 0.03
  probe_clearance: 0.005
tradeoff:
  material: [case11, case19]
optimizer:
  algorithm: cobyla
  max_evals: 6
  xtol: 0.01
  ftol: 0.002
  initial_step: 0.25
compare:
  study: ../paper/table4.yaml
  cases: [case11, case13, case19]
output:
  keep_runs: all
