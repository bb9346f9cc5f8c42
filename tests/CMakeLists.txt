# One folder of tests a component; each uses sov_add_test (cmake/SovComponent.cmake).
#
# SOV_TEST_SCOPE=io (the asan-io preset, CI's sanitizer run) builds only the suites of the code that
# takes input from outside (files, devices, serial and USB peers, the technician) and runs threads:
# the image-processing suites (egomotion, pipeline, fusion, segmentation, eval, sim, calib) run in the
# release run (and scripts/test-aarch64.sh), and under `scripts/test.sh asan` (scope all) by hand. The daemon's suites
# (tests/daemon, which run the whole sovd binary) are not in it yet: they have not been run under the
# sanitizers.
set(SOV_TEST_SCOPE "all" CACHE STRING "all: every test suite; io: the input-handling suites only")
set_property(CACHE SOV_TEST_SCOPE PROPERTY STRINGS all io)
set(SOV_IO_TEST_DIRS audio belt_firmware belt_link belt_output belt_protocol belt_sim camera config console gpio imu recording replay scene)

function(sov_add_test_dir dir)
  if(SOV_TEST_SCOPE STREQUAL "all" OR dir IN_LIST SOV_IO_TEST_DIRS)
    add_subdirectory(${dir})
  endif()
endfunction()

sov_add_test_dir(config)
sov_add_test_dir(console)
sov_add_test_dir(recording)
sov_add_test_dir(scene)
sov_add_test_dir(egomotion)
sov_add_test_dir(pipeline)
sov_add_test_dir(audio)
sov_add_test_dir(fusion)
sov_add_test_dir(segmentation)
sov_add_test_dir(replay)
sov_add_test_dir(eval)
sov_add_test_dir(sim)
sov_add_test_dir(calib)
sov_add_test_dir(calib_imu)
sov_add_test_dir(belt_protocol)
sov_add_test_dir(belt_firmware)
sov_add_test_dir(belt_link)
sov_add_test_dir(belt_sim)
sov_add_test_dir(belt_output)
sov_add_test_dir(belt_bench)
sov_add_test_dir(gpio)
sov_add_test_dir(camera)
sov_add_test_dir(imu)
sov_add_test_dir(daemon)

# sov-io-tests (what scripts/test.sh builds for the io scope): its test binaries and the programs of
# bin/ that they start, not the tools no io test runs (calibration, evaluation, benchmarks, viewer).
if(SOV_TEST_SCOPE STREQUAL "io")
  get_property(sov_test_targets GLOBAL PROPERTY SOV_TEST_TARGETS)
  add_custom_target(sov-io-tests)
  add_dependencies(sov-io-tests ${sov_test_targets} sovd sov-sim sov-imu-sim sov-belt-sim sov-belt-play
                   sov-audio-render)
endif()
