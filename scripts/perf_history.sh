#!/bin/bash
# The before/after table of docs/performance.md ("Every kept change"): rebuild
# each commit that made a kept performance change from its own sources, then
#   - time it: its own case01.yaml for 0.05 s (1,000 steps) at 1 and 2
#     threads, the builds alternated, ROUNDS rounds (stop other work first:
#     this machine's timings are only comparable when it is idle);
#   - count its instructions under callgrind (case 1 at dx 0.02 for 0.3 s,
#     1 thread, no snapshots: scripts/pays_for_use.sh's set-up).
# ef5e08c does not build as committed (studies/src/run.cpp reads two Scene
# fields that arrive one commit later); its peak settings line is patched to
# the defaults, which touches only post-processing.
# WORKLOAD=sloshing times `slosh bench --warm 2.0 --steps 400` instead (case 1
# from its sloshing state at t = 2 s, both thread counts per call; the table
# of the second performance step, issue 18).
#   scripts/perf_history.sh [WORKDIR]      (default /tmp/perfhist)
#   COMMITS="c1ca5a2 532d4aa f025df1 f76256e 9857db9" WORKLOAD=sloshing scripts/perf_history.sh
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-/tmp/perfhist}
rounds=${ROUNDS:-3}
commits=${COMMITS:-"751faa1 70620b6 ef5e08c f3f64e3 6a8ea94 c463e9e a6cb1bf 7d55393 26726b7 59b7cf0"}
mkdir -p "$work/bin"
for c in $commits; do
  [ -x "$work/bin/slosh_$c" ] && continue
  src=$work/src_$c
  rm -rf "$src"; mkdir -p "$src"
  git -C "$repo" archive "$c" | tar -x -C "$src"
  if [ "$c" = ef5e08c ]; then
    sed -i 's/return {scene.peak_filter_hz, scene.peak_min_rise};/return {};/' "$src/studies/src/run.cpp"
  fi
  (cd "$src" && cmake --preset release -DBUILD_TESTING=OFF > "$work/build_$c.log" 2>&1 &&
    cmake --build --preset release -j2 --target slosh >> "$work/build_$c.log" 2>&1)
  cp "$src/build/release/app/slosh" "$work/bin/slosh_$c"
  echo "built $c"
done
[ "${BUILD_ONLY:-}" = 1 ] && exit 0
: > "$work/wall.txt"
for r in $(seq "$rounds"); do
  for c in $commits; do
    if [ "${WORKLOAD:-}" = sloshing ]; then
      "$work/bin/slosh_$c" bench --warm 2.0 --steps 400 --repeat 1 > "$work/w.log" 2>&1
      for t in 1 2; do
        echo "$r $c $t $(awk -v t=$t '$1 == "case01*" && $2 == t {print $4}' "$work/w.log")" >> "$work/wall.txt"
      done
      continue
    fi
    for t in 1 2; do
      OMP_WAIT_POLICY=active "$work/bin/slosh_$c" --threads $t run "$work/src_$c/studies/paper/case01.yaml" \
        --set time.end=0.05 --set output.snapshot_every=0 --out "$work/w_${c}_$t" --no-progress > "$work/w.log" 2>&1
      echo "$r $c $t $(grep -o '([0-9.e+]* particle-steps/s' "$work/w.log" | tr -d '(' | cut -d' ' -f1)" >> "$work/wall.txt"
    done
  done
done
for c in $commits; do
  OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$work/cg_$c.out" \
    "$work/bin/slosh_$c" --threads 1 run "$work/src_$c/studies/paper/case01.yaml" \
    --set resolution.dx=0.02 --set time.dt=1.6e-4 --set time.end=0.3 --set output.snapshot_every=0 \
    --out "$work/run_$c" --no-progress > /dev/null 2> "$work/cg_$c.log"
  echo "$c $(callgrind_annotate "$work/cg_$c.out" 2>/dev/null | grep -m1 'PROGRAM TOTALS')"
done
# Medians of the timings: round, commit, threads, particle-steps/s
python3 - "$work/wall.txt" <<'PY'
import sys, statistics
rows = {}
for line in open(sys.argv[1]):
    r, c, t, v = line.split()
    rows.setdefault(c, {}).setdefault(t, []).append(float(v))
for c, d in rows.items():
    print(c, "1 thread %.3g" % statistics.median(d["1"]), "2 threads %.3g" % statistics.median(d["2"]))
PY
