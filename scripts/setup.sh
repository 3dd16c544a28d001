#!/usr/bin/env bash
# Slosh set-up for a fresh Debian 12 machine (run as root).
#   scripts/setup.sh run    install what is missing, build, run the validation case (paper's case 1)
#   scripts/setup.sh test   install what is missing, build, run the whole test suite
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libnlopt-cxx-dev libeigen3-dev libyaml-cpp-dev catch2
          libcli11-dev libfmt-dev nlohmann-json3-dev gnuplot-nox)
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

jobs=$(nproc)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"

case "${1:-run}" in
  run)
    ./build/release/app/slosh validate --out out/case01 --plot out/case01/p1.png
    ;;
  test)
    # one test at a time: each physics test already uses every core through OpenMP
    ctest --preset release
    ;;
  *)
    echo "usage: $0 run|test" >&2
    exit 2
    ;;
esac
