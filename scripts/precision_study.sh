#!/bin/bash
# The precision study of issue 18 (docs/performance.md, "Precision study"):
# the pair terms in double (the solver) and in float (SLOSH_PAIR_PRECISION=float:
# inputs rounded to float once, terms in float, sums in double; the scalar
# gather's path), on
#   - the hydrostatic test (`solver: a tank at rest settles`, CFL 0.2 and 0.3),
#   - the off-resonance theory test (`theory: off resonance`, both steps),
#   - case 1 at the paper's dx and step for 10 s: P1's filtered peaks, their
#     four-peak mean, and the run's particle-steps per second at 1 thread.
# Every line is one run (one sample): the case-1 peaks are chaotic, so the
# 8-replica spread of docs/ensembles.md (2780 +- 11 Pa for peak 1) is the
# yardstick for a float-double difference, not zero.
#   scripts/precision_study.sh [OUTDIR]      (default out/precision; ~10 min)
#   SKIP_CASE1=1 scripts/precision_study.sh  (the two tests only, ~1 min)
#   TEST_PRECISIONS= CASE1_PRECISIONS=float scripts/precision_study.sh  (one part)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
slosh=${SLOSH:-slosh}
tests=${SLOSH_TESTS:-$root/build/release/tests/slosh_tests}
out=${1:-$root/out/precision}
mkdir -p "$out"
for prec in ${TEST_PRECISIONS-double float}; do
  env_prec=()
  [ "$prec" = float ] && env_prec=(SLOSH_PAIR_PRECISION=float)
  for t in "solver: a tank at rest settles to hydrostatic pressure" "theory: off resonance*"; do
    env "${env_prec[@]}" OMP_NUM_THREADS=2 "$tests" "$t" -s 2>&1 |
      grep -E "with messages?:" -A2 | grep -E "mean bottom pressure|linear theory|bottom load" |
      sed "s/^ */$prec: /" | sort -u
  done
done
[ "${SKIP_CASE1:-}" = 1 ] && exit 0
for prec in ${CASE1_PRECISIONS-double float}; do
  env_prec=()
  [ "$prec" = float ] && env_prec=(SLOSH_PAIR_PRECISION=float)
  env "${env_prec[@]}" "$slosh" --threads 1 run "$root/studies/paper/case01.yaml" \
    --set output.snapshot_every=0 --out "$out/case01_$prec" --quiet > /dev/null
  python3 - "$out/case01_$prec/summary.json" "$prec" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
p = s["probes"]["P1"]["filtered"]
peaks = [round(x["value"], 1) for x in p["peaks"]]
first4 = peaks[:4]
print(f"{sys.argv[2]}: case 1 P1 filtered peaks {peaks}, peak 1 {first4[0]}, four-peak mean "
      f"{sum(first4) / len(first4):.1f}; {s['steps']} steps, {s['particle_steps_per_second']:.3g} particle-steps/s")
PY
done
