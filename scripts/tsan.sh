#!/usr/bin/env bash
# ThreadSanitizer over the code that starts threads of its own: the MPI
# pump of rank 0 (cluster::farm: its dispatcher, its local slot, and the
# client threads of concurrently(), which several searches share), and the
# cases a study runs side by side (--parallel-cases).
#
#   scripts/tsan.sh [CTEST_REGEX]     default: the MPI tests and the study run two cases at a time
#
# The build is the tsan preset (build/tsan). The tests run slosh at one
# OpenMP thread per process (--threads 1, and OMP_NUM_THREADS=1 from the
# test preset): libgomp is not built with TSan, and its barriers would be
# reported as races in the solver's loops. Open MPI, PMIx and libevent are
# not built with TSan either; their progress threads synchronise with
# primitives TSan cannot see, and every plugin reported races on its own
# memory through the pthread interceptors. ignore_noninstrumented_modules=1
# (the test preset's TSAN_OPTIONS) drops what those libraries do through the
# interceptors; every access of slosh's own code is still checked. A report
# stops the process (halt_on_error, exit code 66) and fails its test; the
# reports are in the test's output.
set -euo pipefail
cd "$(dirname "$0")/.."
regex=${1:-"^mpi: |^study: a study killed mid-case"}
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$(nproc)"
ctest --preset tsan -R "$regex" --output-on-failure
