#!/usr/bin/env bash
# Cross-builds the tree for aarch64 (preset aarch64) and runs the tests under qemu-aarch64: CTest
# runs each test binary, and gtest discovery lists its tests, through CMAKE_CROSSCOMPILING_EMULATOR.
# Usage: scripts/test-aarch64.sh [CTEST_ARGS...]
#
# Without binfmt_misc (no qemu-aarch64 handler registered, as in most containers) a test binary's
# child processes, which are aarch64 programs of bin/ (sov-sim, sovd, sov-belt-sim, the sov-eval-*
# tools), cannot be executed by the host's shell: the suites that spawn them are left out then.
# docs/aarch64.md lists them and says why.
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

# The suites (Suite) and single tests (Suite.Test) that start programs of bin/ (see above).
spawning=(SimCli SimRecording SimScenarios SovdReplay SovdReplayBadRecording SovdReplayKitti
          SovdReplayReconstruction SovDataset SovEvalScene SovEvalFootprint SovEvalTrajectory
          AudioSpatial BeltEndToEnd BeltSimCli BeltSimPty BeltSimWithSerialTransport SerialBeltSimTest
          SovdRun ImuSimCli FieldCheck.CommandJudgesARotatedRigRecording
          StereoCalibrationRefusal.TooFewUsableViewsIsRefusedSayingWhatToAdd)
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
targets=()
if [[ ! -e /proc/sys/fs/binfmt_misc/qemu-aarch64 ]]; then
  leave_out+=("${spawning[@]}")
  echo "test-aarch64: no binfmt_misc handler for aarch64: leaving out the suites ${spawning[*]}"
  # Nothing runs the programs then: only the test binaries (tests/<name>) are built.
  mapfile -t targets < <(sed -n 's/^build \(tests\/[^/: ]*\): CXX_EXECUTABLE_LINKER.*/\1/p' build/aarch64/build.ninja)
fi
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
cmake --build --preset aarch64 -j "$jobs" ${targets[@]+--target "${targets[@]}"}
built=$(date +%s)
status=0
ctest --preset aarch64 -j "$jobs" --no-tests=error "${exclude[@]}" "$@" || status=$?
echo "test-aarch64: build $((built - start)) s, tests $(($(date +%s) - built)) s"
exit $status
