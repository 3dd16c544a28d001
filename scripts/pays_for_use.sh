#!/bin/bash
# What a scene's unused features cost: instruction counts (callgrind, repeatable
# on a loaded machine) of case 1 at dx = 0.02 for 0.3 s, with and without
# motion, probes and gauges, and snapshots. Usage: scripts/pays_for_use.sh [OUTDIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
slosh=${SLOSH:-$root/build/release/app/slosh}
out=${1:-$root/out/pays_for_use}
mkdir -p "$out"
base=(--set resolution.dx=0.02 --set time.dt=1.6e-4 --set time.end=0.3)
declare -A variants=(
  [a_full]="--set output.snapshot_every=0.02"
  [b_no_snapshots]="--set output.snapshot_every=0"
  [c_no_probes_gauges]="--set output.snapshot_every=0 --set probes=[] --set gauges=[] --set reference={}"
  [d_at_rest]="--set output.snapshot_every=0 --set motion.type=none"
)
printf "%-20s %16s %16s %16s %16s %16s\n" variant "Ir total" "wall pressure" "walls placed" "cell sort" "probes+gauges"
for v in $(printf "%s\n" "${!variants[@]}" | sort); do
  rm -rf "$out/$v"
  OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$out/$v.callgrind" \
    "$slosh" --threads 1 run "$root/studies/paper/case01.yaml" "${base[@]}" ${variants[$v]} --out "$out/$v" --no-progress \
    >/dev/null 2>"$out/$v.log"
  ann=$(callgrind_annotate --inclusive=yes "$out/$v.callgrind" 2>/dev/null || true)
  ir() { printf "%s\n" "$ann" | grep -m1 -E "$1" | awk '{gsub(",","",$1); print $1+0}' || true; }
  total=$(ir "PROGRAM TOTALS")
  pp=$(ir 'Solver::probe_pressures'); gg=$(ir 'Solver::gauge_levels')
  printf "%-20s %16s %16s %16s %16s %16s\n" "$v" "$total" "$(ir 'Solver::compute_wall_pressure\(\) \[')" \
    "$(ir 'Solver::place_walls')" "$(ir 'Solver::sort_particles')" "$(( ${pp:-0} + ${gg:-0} ))"
done
