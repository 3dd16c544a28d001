#!/bin/bash
# Summaries of the finished cases of the paper runs, and the reports that
# docs/paper-reproduction.md is written from. The runs themselves (one case
# per process, one thread each; any finished case is reused by scene hash):
#   slosh study studies/paper/table2.yaml --out out/t2_dx0.006                       # the paper's dx and 10 s
#   slosh study studies/paper/table4.yaml --set time.end=6.0 --out out/t4_dx0.006    # the paper's dx, 6 s
#   slosh study studies/paper/table4.yaml --set resolution.dx=0.0089 --set time.dt=7.4e-5 \
#     --set time.end=6.0 --out out/t4_dx0.0089                                       # coarse: ties
# (dt 7.4e-5 keeps the Courant number of dx 0.006 with 5e-5; 0.0089 is the
# coarsest spacing that still gives the 0.024 m plates 2.7 layers.)
set -euo pipefail
cd "$(dirname "$0")/.."
slosh=${SLOSH:-build/release/app/slosh}
finished() {  # the case folders of $1 that have a summary.json
  for d in "$1"/case*; do [ -f "$d/summary.json" ] && printf -- "--case %s " "$(basename "$d")"; done
}
summarise() {  # study folder, then the study's overrides
  local dir=$1 study=$2; shift 2
  local cases; cases=$(finished "$dir")
  [ -n "$cases" ] && $slosh --threads 1 study "$study" "$@" --out "$dir" $cases || true
}
summarise out/t2_dx0.006 studies/paper/table2.yaml
summarise out/t4_dx0.006 studies/paper/table4.yaml --set time.end=6.0
summarise out/t4_dx0.0089 studies/paper/table4.yaml --set resolution.dx=0.0089 --set time.dt=7.4e-5 --set time.end=6.0
# Table 3 at the paper's dx; Table 4 at the paper's dx with the coarse runs for ties
$slosh report --table2 out/t2_dx0.006 --table4 out/t4_dx0.006 --table4-coarse out/t4_dx0.0089 --out out/report
# Table 4 at the coarse dx alone (every case)
$slosh report --table4 out/t4_dx0.0089 --out out/report_coarse
