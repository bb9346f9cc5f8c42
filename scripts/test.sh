#!/usr/bin/env bash
# Builds and runs every test. Usage: scripts/test.sh [PRESET]   (release, the default, or asan)
# Installs missing Debian packages first. Binaries land in build/PRESET/bin, tests in build/PRESET/tests.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
preset=${1:-release}
scripts/setup.sh
jobs=$(nproc)
cmake --preset "$preset" >/dev/null
targets=()  # the io scope (asan-io) builds its tests and the programs they start, not every tool
grep -q '^SOV_TEST_SCOPE:STRING=io$' "build/$preset/CMakeCache.txt" && targets=(--target sov-io-tests)
cmake --build --preset "$preset" -j "$jobs" "${targets[@]}"
ctest --preset "$preset" -j "$jobs" --no-tests=error
