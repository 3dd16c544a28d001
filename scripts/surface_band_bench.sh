#!/bin/bash
# What the Shepard filter's surface band costs (docs/performance.md): case 1
# benched with the band on (the default) and off, alternated 3 rounds.
#   scripts/surface_band_bench.sh [ROUNDS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
slosh=${SLOSH:-$root/build/release/app/slosh}
off=$(mktemp --suffix=.yaml)
trap 'rm -f "$off"' EXIT
sed 's/shepard_every: 20, g: 9.8}/shepard_every: 20, g: 9.8, shepard_surface_limit: false}/' \
  "$root/studies/paper/case01.yaml" > "$off"
grep -q shepard_surface_limit "$off" || { echo "surface_band_bench: could not switch the band off in case01.yaml" >&2; exit 1; }
for r in $(seq "${1:-3}"); do
  for v in on off; do
    scene="$root/studies/paper/case01.yaml"; [ "$v" = off ] && scene=$off
    "$slosh" bench --scene "$scene" --steps 300 --repeat 3 --threads-list 2 | grep '^case01' | sed "s/^/band $v, round $r: /"
  done
done
