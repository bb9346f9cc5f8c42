sov_add_test(sov_audio_tests
  SOURCES test_spatial.cpp test_encoding.cpp test_realtime.cpp test_prompts.cpp
  DEPS sov_audio sov_recording ${CMAKE_DL_LIBS})
target_include_directories(sov_audio_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(sov_audio_tests sov-audio-render)
