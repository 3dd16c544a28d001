#!/usr/bin/env bash
# Fuzz every reader of outside data (docs/fuzzing.md).
#   bash scripts/fuzz.sh [SECONDS]   build the fuzz preset (clang, ASan + UBSan) and run each
#                                    target SECONDS (default 20) from its seed corpus, as many
#                                    targets at a time as there are cores
# A crash, sanitizer report, hang (>10 s an input), allocation over 1 GB or a
# broken reader contract fails the step and names the reproducer file
# (out/fuzz/<target>/crash-*); replay one with build/fuzz/tests/fuzz/fuzz_<target> FILE.
# Where clang cannot build libFuzzer targets, the step says so and exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
if ! command -v clang++ >/dev/null || ! echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long){return 0;}' |
     clang++ -x c++ -fsanitize=fuzzer - -o /tmp/slosh_fuzz_probe.$$ 2>/dev/null; then
  echo "fuzz: SKIPPED: clang++ with libFuzzer not found (Debian packages clang and libclang-rt-14-dev)"
  exit 0
fi
rm -f /tmp/slosh_fuzz_probe.$$
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
# One target: its runs, coverage and result into out/fuzz/<target>/result.txt.
fuzz_one() {
  local bin=$1 t=${1##*/fuzz_}
  local work=out/fuzz/$t
  rm -rf "$work"
  mkdir -p "$work/corpus"
  local log=$work/log.txt result
  # The repository's seeds and the regression inputs of defects found before
  # are read, never written: new inputs go to out/fuzz.
  local dirs=("tests/fuzz/corpus/$t")
  [ -d "tests/fuzz/regressions/$t" ] && dirs+=("tests/fuzz/regressions/$t")
  if ASAN_OPTIONS=detect_leaks=1 "$bin" "$work/corpus" "${dirs[@]}" -dict=tests/fuzz/keys.dict \
       -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
       -artifact_prefix="$work/" >"$log" 2>&1; then
    result=ok
  else
    result="FAILED: $(ls "$work"/crash-* "$work"/timeout-* "$work"/oom-* "$work"/leak-* 2>/dev/null | head -1 || true) (log $log)"
  fi
  local runs cov ft
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+' || echo "?")
  ft=$(grep -oE 'ft: [0-9]+' "$log" | tail -1 | grep -oE '[0-9]+' || echo "?")
  printf '%-14s %10s %8s %8s  %s\n' "$t" "$runs" "$cov" "$ft" "$result" >"$work/result.txt"
  [ "$result" = ok ] || grep -m3 -E 'ERROR|contract broken|runtime error' "$log" >>"$work/result.txt" || true
}

# Each fuzzer is one process on one core: as many at a time as there are cores.
for bin in build/fuzz/tests/fuzz/fuzz_*; do
  while (( $(jobs -rp | wc -l) >= $(nproc) )); do wait -n || true; done
  fuzz_one "$bin" &
done
wait
status=0
printf '%-14s %10s %8s %8s  %s\n' target runs cov ft result
for bin in build/fuzz/tests/fuzz/fuzz_*; do
  t=${bin##*/fuzz_}
  cat "out/fuzz/$t/result.txt"
  grep -q '  ok$' "out/fuzz/$t/result.txt" || status=1
done
exit $status
