# Helpers that give every sov target the same language level, warnings and sanitizers.
# No global CMAKE_CXX_FLAGS and no -march=native: the same tree cross-builds for aarch64.

function(sov_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wnon-virtual-dtor -Werror)
  # GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string at -O2/-O3
  # (GCC bug 105329, fixed in GCC 13); it is not a finding in our code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(SOV_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# sov_add_component(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# A static library whose public headers are in include/ and whose internals stay in src/.
function(sov_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  sov_target_defaults(${name})
endfunction()

# sov_add_executable(NAME SOURCES ... [DEPS ...]): a program; binaries land in <build>/bin.
function(sov_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  sov_target_defaults(${name})
  sov_write_emulated_launcher(${name})
endfunction()

# The folder the tests start programs from (SOV_BIN_DIR): bin/ natively; in a cross build with an
# emulator, emulated-bin/, where each program has a launcher that runs bin/<name> under
# CMAKE_CROSSCOMPILING_EMULATOR. A test's child processes then run as they do on the target without
# a binfmt_misc handler for the target's binaries (containers and CI machines rarely have one).
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  set(SOV_TEST_BIN_DIR "${CMAKE_BINARY_DIR}/emulated-bin")
else()
  set(SOV_TEST_BIN_DIR "${CMAKE_BINARY_DIR}/bin")
endif()

# sov_write_emulated_launcher(NAME): in a cross build with an emulator, writes emulated-bin/NAME, a
# shell script that execs the emulator on bin/NAME with the same arguments. exec keeps the process:
# its pid, its signals, its exit status and its file descriptors are the program's own.
function(sov_write_emulated_launcher name)
  if(NOT SOV_TEST_BIN_DIR STREQUAL "${CMAKE_BINARY_DIR}/emulated-bin")
    return()
  endif()
  set(words "")
  foreach(word IN LISTS CMAKE_CROSSCOMPILING_EMULATOR ITEMS "${CMAKE_BINARY_DIR}/bin/${name}")
    string(REPLACE "'" "'\\''" word "${word}")
    string(APPEND words "'${word}' ")
  endforeach()
  set(launcher "${SOV_TEST_BIN_DIR}/${name}")
  file(CONFIGURE OUTPUT "${launcher}" CONTENT "#!/bin/sh\n# Runs the aarch64 program ${name} under emulation (cmake/SovComponent.cmake).\nexec ${words}\"$@\"\n" @ONLY)
  file(CHMOD "${launcher}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                       WORLD_READ WORLD_EXECUTE)
endfunction()

# sov_add_test(NAME SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s]): a GoogleTest binary under CTest.
# Tests that need absent hardware or data call GTEST_SKIP() with a message.
function(sov_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    SOV_SHARED_DATA_DIR="${SOV_SHARED_DATA_DIR}"
    SOV_BIN_DIR="${SOV_TEST_BIN_DIR}"
    SOV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  sov_target_defaults(${name})
  # The test code itself at -O1 in the optimised build: a quarter less compile time for the test
  # binaries (close to half of the tree's compile time); the code under test keeps -O3.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  set_property(GLOBAL APPEND PROPERTY SOV_TEST_TARGETS ${name})
  set(props TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  endif()
  # Discovery runs the binary (under qemu-aarch64 in the cross build, where loading OpenCV's
  # dependencies alone can take longer than the default 5 s on a loaded machine).
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ${props})
endfunction()
