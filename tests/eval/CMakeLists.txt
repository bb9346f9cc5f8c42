sov_add_test(disparity_metrics_test SOURCES disparity_metrics_test.cpp DEPS sov_eval)
sov_add_test(scene_metrics_test SOURCES scene_metrics_test.cpp DEPS sov_eval)
# The sov-eval-scene CLI on tiny simulated recordings.
sov_add_test(sov_eval_scene_test SOURCES sov_eval_scene_test.cpp DEPS sov_scene sov_recording TIMEOUT 300)
target_include_directories(sov_eval_scene_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(sov_eval_scene_test sov-eval-scene sov-sim)
# Footprint metrics on hand-made grids and planes, and sov-eval-footprint on a synthetic recording.
sov_add_test(footprint_metrics_test
  SOURCES footprint_metrics_test.cpp footprint_tool_test.cpp
  DEPS sov_eval sov_recording OpenCV::imgproc)
target_include_directories(footprint_metrics_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(footprint_metrics_test sov-eval-footprint)
