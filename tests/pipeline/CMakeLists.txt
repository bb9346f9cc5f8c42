sov_add_test(pipeline_test SOURCES pipeline_test.cpp DEPS sov_pipeline OpenCV::imgproc)
target_include_directories(pipeline_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
sov_add_test(disparity_stage_test SOURCES disparity_stage_test.cpp DEPS sov_pipeline OpenCV::imgproc)
target_include_directories(disparity_stage_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
