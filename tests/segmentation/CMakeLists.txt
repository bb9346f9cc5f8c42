# The segmentation's parts on synthetic segmentation sets; the tests reach the component's
# internal headers (service/segmentation/src).
sov_add_test(sov_obstacles_test SOURCES obstacles_test.cpp DEPS sov_segmentation OpenCV::imgproc)
target_include_directories(sov_obstacles_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
