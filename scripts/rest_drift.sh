#!/bin/bash
# The tank at rest of issue 28 (studies/bench/rest_tank.yaml, 60 s) at each
# dx: 2-s means of every probe and wall load, and each one's largest 2-s-mean
# departure from its own first-second mean over the whole run (docs/solver.md,
# "Shepard filter"). Extra arguments after the dx list go to `slosh run`
# (e.g. --set physics.delta=0.1, --set physics.shepard_form=paper).
#   scripts/rest_drift.sh OUTDIR "0.02 0.015 0.012 0.01 0.006" [--set k=v ...]
# END=20 shortens the runs; THREADS (2) sets the threads.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
slosh=${SLOSH:-slosh}
out=${1:-$root/out/rest_drift}
dxs=${2:-0.02 0.015 0.012 0.01 0.006}
shift 2 || true
end=${END:-60}
tag=$(echo "$*" | tr -c 'A-Za-z0-9.=\n' '_' | sed 's/__*/_/g')
echo "| dx | run | W15 0-2 s | 4-6 | 8-10 | 18-20 | 38-40 | 58-60 | M15 58-60 | W09 0-2 / 58-60 | B 0-2 / 58-60 | right N/m 0-2 / 58-60 | worst 2-s departure from the first second | surface-band clamps |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for dx in $dxs; do
  dir="$out/dx_${dx}${tag:+_$tag}"
  "$slosh" --threads "${THREADS:-2}" run "$root/studies/bench/rest_tank.yaml" --set resolution.dx="$dx" \
    --set time.end="$end" "$@" --out "$dir" --quiet > /dev/null
  python3 - "$dir" "$dx" "${*:-defaults}" "$end" <<'PY'
import csv, json, sys
d, dx, label, end = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
def table(name):
    rows = list(csv.DictReader(open(f"{d}/{name}")))
    return {k: [(float(r["t"]), float(r[k])) for r in rows] for k in rows[0] if k != "t"}
series = table("probes.csv")
series.update({k: v for k, v in table("loads.csv").items() if k in ("left", "right", "bottom")})
def mean(s, a, b):
    v = [p for t, p in s if a < t <= b]
    return sum(v) / len(v) if v else float("nan")
def cell(k, a, b): return f"{mean(series[k], a, b):.0f}"
last = (end - 2, end)
worst = []
for k, s in series.items():
    ref = mean(s, 0, 1)
    dev = max(abs(mean(s, a, a + 2) / ref - 1) for a in range(0, int(end) - 1, 2))
    worst.append((dev, k))
dev, k = max(worst)
# How often the Shepard filter's surface band acted (summary.json; "-" where the scene has no band).
clamps = json.load(open(f"{d}/summary.json"))["health"].get("surface_band_clamps", "-")
win = lambda a, b: f"{a:g}-{b:g}" if b <= end else None
cols = [cell("W15", a, b) if b <= end else "-" for a, b in ((0, 2), (4, 6), (8, 10), (18, 20), (38, 40), (58, 60))]
print(f"| {dx} | {label} | " + " | ".join(cols) +
      f" | {cell('M15', *last)} | {cell('W09', 0, 2)} / {cell('W09', *last)} | {cell('B', 0, 2)} / {cell('B', *last)}"
      f" | {cell('right', 0, 2)} / {cell('right', *last)} | {100 * dev:.2f} % ({k}) | {clamps} |")
PY
done
