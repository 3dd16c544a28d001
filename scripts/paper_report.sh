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
  true
}
summarise() {  # study folder, then the study's overrides
  local dir=$1 study=$2; shift 2
  local cases; cases=$(finished "$dir")
  if [ -n "$cases" ]; then $slosh --threads 1 study "$study" "$@" --out "$dir" $cases || true; fi
}
summarise out/t2_dx0.006 studies/paper/table2.yaml
summarise out/t4_dx0.006 studies/paper/table4.yaml --set time.end=6.0
summarise out/t4_dx0.0089 studies/paper/table4.yaml --set resolution.dx=0.0089 --set time.dt=7.4e-5 --set time.end=6.0
# Table 3 at the paper's dx; Table 4 at the paper's dx with the coarse runs for ties
$slosh report --table2 out/t2_dx0.006 --table4 out/t4_dx0.006 --table4-coarse out/t4_dx0.0089 --out out/report
# Table 4 at the coarse dx alone (every case)
$slosh report --table4 out/t4_dx0.0089 --out out/report_coarse
# docs/paper-reproduction.md: the hand-written part, then both reports, with
# their figures copied under docs/img/.
mkdir -p docs/img/report docs/img/report_coarse
rm -f docs/img/report/*.png docs/img/report_coarse/*.png
cp out/report/*.png docs/img/report/ 2>/dev/null || true
cp out/report_coarse/*.png docs/img/report_coarse/ 2>/dev/null || true
{
  cat docs/paper-reproduction.intro.md
  echo
  echo "# Report at the paper's dx (Table 3; Table 4 with the coarse runs for ties)"
  echo
  sed -e 's|](\([a-z0-9_]*\.png\))|](img/report/\1)|g' -e '1{/^# /d}' out/report/report.md
  echo
  echo "# Table 4 at dx = 0.0089, every case"
  echo
  sed -n '/^## Baffles (Table 4)/,$p' out/report_coarse/report.md | sed -e 's|](\([a-z0-9_]*\.png\))|](img/report_coarse/\1)|g'
} > docs/paper-reproduction.md
echo "docs/paper-reproduction.md written"
