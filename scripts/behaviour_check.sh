#!/usr/bin/env bash
# Behaviour check for refactoring: runs the same short scenes with a given
# slosh binary and, given a second folder, compares every history and the
# optimizer's outputs with it bit for bit.
#
#   scripts/behaviour_check.sh SLOSH OUT_DIR [BASELINE_DIR]
#
# What runs (each a deterministic function of the scene: the solver is
# bitwise repeatable at any thread count):
#   case01  the paper's case 1 at its dx 0.006, first 1.0 s
#   case11  the paper's case 11 (0.144 m vertical plate) at dx 0.006, 2.0 s
#           (the solid guard acts on it: summary.json's guard moves)
#   opt     the shipped single-vertical optimization at a tiny budget
#           (dx 0.02, 1 s, 3 designs, fine re-runs at dx 0.015, 1 s)
# Compared: probes.csv, gauges.csv, loads.csv (cmp); the journal with the
# wall-clock fields (seconds, finished) removed; best.yaml and summary.csv
# (cmp).
set -euo pipefail
slosh=$(realpath "$1")
out=$2
base=${3:-}
cd "$(dirname "$0")/.."
mkdir -p "$out"

"$slosh" --threads 2 run studies/paper/case01.yaml --out "$out/case01" --set time.end=1.0 --no-progress
"$slosh" --threads 2 run studies/paper/table4.yaml --case case11 --out "$out/case11" --set time.end=2.0 --no-progress
rm -rf "$out/opt"
"$slosh" --threads 1 optimize studies/optimize/single_vertical.yaml --out "$out/opt" \
  --set optimizer.max_evals=3 --set resolution.dx=0.02 --set time.end=1 --set time.dt=1.5e-4 \
  --set resolution.fine_dx=0.015 --set fine_time.end=1 --set fine_time.dt=1e-4 >"$out/opt.log" 2>&1

# The journal without its wall-clock fields, one record a line, sorted.
strip_journal() {
  python3 - "$1" <<'EOF'
import json, sys
for line in open(sys.argv[1]):
    line = line.strip()
    if not line:
        continue
    r = json.loads(line)
    def strip(o):
        if isinstance(o, dict):
            return {k: strip(v) for k, v in o.items() if k not in ("seconds", "finished")}
        if isinstance(o, list):
            return [strip(v) for v in o]
        return o
    print(json.dumps(strip(r), sort_keys=True))
EOF
}
strip_journal "$out/opt/journal.jsonl" | sort >"$out/opt_journal.stripped"

[[ -z "$base" ]] && { echo "behaviour_check: outputs in $out"; exit 0; }
fail=0
for c in case01 case11; do
  for f in probes.csv gauges.csv loads.csv; do
    if cmp -s "$out/$c/$f" "$base/$c/$f"; then echo "same      $c/$f"; else echo "DIFFERENT $c/$f"; fail=1; fi
  done
done
for f in opt_journal.stripped opt/best.yaml opt/summary.csv; do
  if cmp -s "$out/$f" "$base/$f"; then echo "same      $f"; else echo "DIFFERENT $f"; fail=1; fi
done
exit $fail
