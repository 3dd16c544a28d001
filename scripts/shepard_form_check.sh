#!/bin/bash
# The hydrostatic Shepard form against the build before it (docs/performance.md,
# "What the hydrostatic Shepard form costs"):
#  1. the paper's form of the new build reproduces the old build bit for bit
#     (case 1, and case 13 with delta 0.1, 0.5 s each: probes, loads, gauges);
#  2. slosh bench, the two builds alternated: case 1 sloshing (two rounds), and
#     the search-fidelity bare tank (case 6 at dx 0.012, delta 0.1; one round).
#   OLD=path/to/old/slosh NEW=path/to/new/slosh scripts/shepard_form_check.sh [OUTDIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
old=${OLD:?set OLD to the slosh built before the change}
new=${NEW:-$root/build/release/app/slosh}
o=${1:-$root/out/shepard_form_check}
mkdir -p "$o"
cd "$root"
for b in old new; do
  S=$old; extra=()
  [[ $b == new ]] && { S=$new; extra=(--set physics.shepard_form=paper); }
  "$S" --threads 2 run studies/paper/case01.yaml --set time.end=0.5 --set output.snapshot_every=0 "${extra[@]}" \
    --out "$o/case01_$b" --quiet > /dev/null
  "$S" --threads 2 run studies/paper/table4.yaml --case case13 --set time.end=0.5 --set output.snapshot_every=0 \
    --set physics.delta=0.1 "${extra[@]}" --out "$o/case13_delta_$b" --quiet > /dev/null
done
for c in case01 case13_delta; do
  for f in probes.csv loads.csv gauges.csv; do
    cmp -s "$o/${c}_old/$f" "$o/${c}_new/$f" && echo "$c $f same" || echo "$c $f DIFFER"
  done
done
search="$o/search_case06.yaml"
cat > "$search" <<'YAML'
name: search_case06
tank: {length: 1.2, height: 0.6, wall_layers: 4}
fluid: {depth: 0.18}
resolution: {dx: 0.012}
time: {end: 6.0, dt: 9.0e-5}
physics: {rho0: 1000, c0: 25, gamma: 7, alpha: 0.03, shepard_every: 20, g: 9.8, delta: 0.1}
motion: {type: roll, amplitude_deg: 8, omega: 3.357}
probes: [{name: P1, x: 1.17, y: 0.0}, {name: P3, x: 1.2, y: 0.15}]
output: {snapshot_every: 0, probe_every: 5.0e-4}
YAML
for round in 1 2; do
  for b in old new; do
    S=$old; [[ $b == new ]] && S=$new
    echo "== $b, case 1 sloshing, round $round"
    "$S" bench --warm 2.0 --threads-list 1 2 --repeat 3 | grep '^case01\*  '
  done
done
for b in old new; do
  S=$old; [[ $b == new ]] && S=$new
  echo "== $b, search-fidelity bare tank"
  "$S" bench --scene "$search" --warm 2.0 --threads-list 1 2 --repeat 3 | grep '^case01\*  '
done
