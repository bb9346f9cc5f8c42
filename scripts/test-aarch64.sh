#!/usr/bin/env bash
# Cross-builds the tree for aarch64 (preset aarch64) and runs the tests under qemu-aarch64: CTest
# runs each test binary, and gtest discovery lists its tests, through CMAKE_CROSSCOMPILING_EMULATOR.
# Usage: scripts/test-aarch64.sh [CTEST_ARGS...]
#
# The tests that start programs (sov-sim, sovd, sov-belt-sim, the sov-eval-* tools) start them from
# build/aarch64/emulated-bin/, launchers that run bin/<name> under the same emulator
# (cmake/SovComponent.cmake), so no binfmt_misc handler is needed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup-aarch64.sh
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
jobs=$(nproc)
start=$(date +%s)
cmake --preset aarch64 "${launcher[@]}" >/dev/null

# The suites whose emulated run takes minutes a test (docs/aarch64.md, "Left out"): they solve
# calibrations over hundreds of simulated board views or walk the fusion over a long recording. They
# run natively in scripts/test.sh; SOV_AARCH64_ALL=1 runs them here too.
# The GigE Vision tests against arv-fake-gv-camera need the receiver to keep up with its live 15 fps
# stream: emulated, on a loaded machine, it loses frames (incomplete), which the source rightly counts
# as drops and stalls, so the tests' counts fail now and then (all pass on a quiet machine).
slow=(StereoCalibration StereoCalibrationSeeds CalibImuSim CalibImuSimHolds FusionLongRun
      AravisFakeCameraTest)
leave_out=()
[[ ${SOV_AARCH64_ALL:-0} == 1 ]] || leave_out+=("${slow[@]}")
exclude=()
if ((${#leave_out[@]} > 0)); then
  # CTest names: Suite.Test, or Prefix/Suite.Test/Param for parameterised tests.
  patterns=()
  for s in "${leave_out[@]}"; do
    if [[ $s == *.* ]]; then patterns+=("${s//./\\.}(/|$)"); else patterns+=("$s\\."); fi
  done
  exclude=(-E "(^|/)($(IFS='|'; echo "${patterns[*]}"))")
  echo "test-aarch64: left out: ${leave_out[*]}"
fi
cmake --build --preset aarch64 -j "$jobs"
built=$(date +%s)
status=0
ctest --preset aarch64 -j "$jobs" --no-tests=error "${exclude[@]}" "$@" || status=$?
echo "test-aarch64: build $((built - start)) s, tests $(($(date +%s) - built)) s"
exit $status
