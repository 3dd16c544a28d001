#!/usr/bin/env bash
# Slosh set-up for a fresh Debian 12 machine (run as root).
#   scripts/setup.sh run    install what is missing, build slosh, run the main job: a small baffle
#                           trade-off (studies/optimize/tradeoff_quick.yaml) into out/tradeoff_quick,
#                           and its HTML report
#   scripts/setup.sh test   install what is missing, build slosh and the tests (release), run the
#                           whole suite; a failing test's output is kept in build/release/test-log.txt
#   scripts/setup.sh hardening
#                           the fast tests again under ASan and UBSan (the debug preset), and
#                           every input reader fuzzed with libFuzzer; CI runs it after `test`
# Each part's wall time is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

declare -A took
stamp() { date +%s; }

t0=$(stamp)
packages=(build-essential cmake pkg-config libnlopt-cxx-dev libeigen3-dev libyaml-cpp-dev catch2
          libcli11-dev libfmt-dev nlohmann-json3-dev gnuplot-nox libxml2-utils libboost-math-dev
          libopenmpi-dev openmpi-bin)   # studies over MPI ranks (docs/cluster.md); the tests run mpirun -np 1-4
# The report tests draw and print the trade-off page with headless Chromium.
[[ "${1:-run}" == test ]] && packages+=(chromium)
# The test command also fuzzes every input reader (scripts/fuzz.sh): clang and libFuzzer.
[[ "${1:-run}" == hardening ]] && packages+=(clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${missing[@]}"
fi
took[install]=$(( $(stamp) - t0 ))

mode=${1:-run}
case "$mode" in run|test|hardening) ;; *) echo "usage: $0 run|test|hardening" >&2; exit 2 ;; esac
jobs=$(nproc)
if [[ "$mode" != hardening ]]; then
  t0=$(stamp)
  cmake --preset release >/dev/null
  case "$mode" in
    run) cmake --build --preset release -j "$jobs" --target slosh ;;   # the tests are not needed to run
    *) cmake --build --preset release -j "$jobs" ;;
  esac
  # `slosh` on the PATH, as the README's Use section writes it.
  if [[ -w /usr/local/bin ]]; then
    ln -sf "$root/build/release/app/slosh" /usr/local/bin/slosh
  else
    echo "note: /usr/local/bin is not writable; add $root/build/release/app to PATH to type 'slosh'"
  fi
  took[build]=$(( $(stamp) - t0 ))
fi

t0=$(stamp)
case "$mode" in
  run)
    out=out/tradeoff_quick
    # Two MPI ranks where there are two cores: the trade-off searches its two
    # families side by side (docs/cluster.md), which beats two OpenMP threads
    # within each run at this size (docs/performance.md, issue 32); the
    # answer is the same on any number of ranks.
    if (( jobs >= 2 )) && command -v mpirun >/dev/null; then
      mpi=(mpirun -np 2)
      [[ $(id -u) == 0 ]] && mpi+=(--allow-run-as-root)
      "${mpi[@]}" ./build/release/app/slosh --threads $(( jobs / 2 )) tradeoff studies/optimize/tradeoff_quick.yaml --out "$out"
    else
      ./build/release/app/slosh --threads "$jobs" tradeoff studies/optimize/tradeoff_quick.yaml --out "$out"
    fi
    ./build/release/app/slosh report "$out" --html
    took[run]=$(( $(stamp) - t0 ))
    echo
    echo "the report to open: $root/$out/report/index.html (its pictures and CSV tables beside it)"
    echo "outputs in $root/$out:"
    echo "  front.csv, designs.csv      the front (material against score) and every design, the paper's cases 11, 13 and 19 beside them"
    echo "  recommended/*.yaml          each budget's recommended design as a scene: slosh run FILE --out DIR"
    echo "  journal.jsonl               every run (rerunning the command resumes from it)"
    echo "  runs/                       each run's probes.csv, loads.csv, snapshots/ (ParaView: particles.pvd)"
    echo "validation against the experiment (the paper's case 1, ~6 min): slosh validate --out out/case01"
    ;;
  test)
    # One test at a time: each physics test already uses every core through OpenMP.
    log=$root/build/release/test-log.txt
    if ! ctest --preset release --output-log "$log"; then
      echo "tests failed: each failing test's output is in $log (ctest --preset release --rerun-failed reruns them)" >&2
      exit 1
    fi
    took[tests]=$(( $(stamp) - t0 ))
    ;;
  hardening)
    # The fast tests again under AddressSanitizer and UBSan: the debug preset,
    # everything but the [slow] physics and fault runs (docs/faults.md). Two
    # at a time, waits passive: they are mostly single-threaded.
    cmake --preset debug >/dev/null
    cmake --build --preset debug -j "$jobs"
    log=$root/build/debug/test-log.txt
    if ! OMP_WAIT_POLICY=passive ctest --preset debug -L fast -j "$jobs" --output-log "$log"; then
      echo "sanitizer tests failed: each failing test's output is in $log" >&2
      exit 1
    fi
    took[sanitizers]=$(( $(stamp) - t0 ))
    # Every reader of outside data fuzzed for 20 s from its seeds (docs/fuzzing.md).
    t0=$(stamp)
    bash scripts/fuzz.sh 20
    took[fuzz]=$(( $(stamp) - t0 ))
    ;;
esac
summary="set-up times:"
for k in install build run tests sanitizers fuzz; do [[ -n "${took[$k]:-}" ]] && summary+=" $k ${took[$k]} s,"; done
echo "${summary%,}"
