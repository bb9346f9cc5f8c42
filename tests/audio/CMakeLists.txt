sov_add_test(sov_audio_tests
  SOURCES test_spatial.cpp test_encoding.cpp test_realtime.cpp test_prompts.cpp
  DEPS sov_audio ${CMAKE_DL_LIBS})
