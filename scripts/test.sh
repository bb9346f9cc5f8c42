#!/usr/bin/env bash
# Builds and runs every test. Usage: scripts/test.sh [PRESET]   (release, the default, or asan)
# Installs missing Debian packages first. Binaries land in build/PRESET/bin, tests in build/PRESET/tests.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
preset=${1:-release}
scripts/setup.sh
jobs=$(nproc)
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs" --no-tests=error
