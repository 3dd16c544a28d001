#!/bin/bash
# The hydrostatic tank (studies/bench/hydrostatic.yaml) at fixed steps of 0.9
# of the CFL limit for several CFL numbers: the mean bottom pressure of the
# three probes over t = 1.5-2 s against rho g D (docs/performance.md, "Fewer
# steps"). Usage: scripts/cfl_sweep.sh [OUTDIR] [CFL ...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
slosh=${SLOSH:-slosh}
out=${1:-$root/out/cfl_sweep}; shift || true
cfls=${*:-0.2 0.3 0.339 0.367 0.3833 0.39 0.41 0.43 0.46}
h=$(python3 -c "print(1.23 * 0.015)")
echo "| CFL | Courant c0 dt / h | dt / s | mean bottom pressure / Pa | vs rho g D = 1764 Pa |"
echo "|---|---|---|---|---|"
for c in $cfls; do
  dt=$(python3 -c "print(0.9 * $c * $h / 25.0)")
  "$slosh" --threads 2 run "$root/studies/bench/hydrostatic.yaml" --set time.cfl="$c" --set time.dt="$dt" \
    --out "$out/cfl_$c" --quiet > /dev/null
  python3 - "$out/cfl_$c/probes.csv" "$c" "$dt" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
late = [float(r[k]) for r in rows if 1.5 < float(r["t"]) <= 2.0 for k in ("B1", "B2", "B3")]
m = sum(late) / len(late)
c, dt = float(sys.argv[2]), float(sys.argv[3])
print(f"| {c:g} | {0.9 * c:.3f} | {dt:.4g} | {m:.1f} | {100 * (m / 1764 - 1):+.2f} % |")
PY
done
