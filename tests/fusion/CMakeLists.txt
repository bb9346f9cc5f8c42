sov_add_test(fusion_test SOURCES fusion_test.cpp DEPS sov_fusion OpenCV::imgproc)
target_include_directories(fusion_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
sov_add_test(fusion_long_run_test SOURCES fusion_long_run_test.cpp DEPS sov_fusion sov_pipeline sov_sim TIMEOUT 900)
