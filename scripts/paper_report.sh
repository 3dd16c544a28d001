#!/bin/bash
# Summaries of the finished cases of this session's paper runs, and the report
# (docs/paper-reproduction.md is written from it). The runs themselves:
#   slosh study studies/paper/table2.yaml --set resolution.dx=0.012 --set time.dt=1.0e-4 --out out/t2_dx0.012
#   slosh study studies/paper/table4.yaml --set resolution.dx=0.008  --set time.end=6.0 --out out/t4_dx0.008
#   slosh study studies/paper/table4.yaml --set resolution.dx=0.0088 --set time.end=6.0 --out out/t4_dx0.0088
set -euo pipefail
cd "$(dirname "$0")/.."
slosh=${SLOSH:-build/release/app/slosh}
finished() {  # the case folders of $1 that have a summary.json
  for d in "$1"/case*; do [ -f "$d/summary.json" ] && printf -- "--case %s " "$(basename "$d")"; done
}
$slosh --threads 1 study studies/paper/table2.yaml --set resolution.dx=0.012 --set time.dt=1.0e-4 \
  --out out/t2_dx0.012 $(finished out/t2_dx0.012) || true
for dx in 0.008 0.0088; do
  $slosh --threads 1 study studies/paper/table4.yaml --set resolution.dx=$dx --set time.end=6.0 \
    --out out/t4_dx$dx $(finished out/t4_dx$dx) || true
done
$slosh report --table2 out/t2_dx0.012 --table4 out/t4_dx0.008 --table4-coarse out/t4_dx0.0088 --out out/report
