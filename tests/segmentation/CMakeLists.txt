# The segmentation's parts are internal (service/segmentation/src): their tests see that folder.
sov_add_test(ground_test SOURCES ground_test.cpp DEPS sov_segmentation)
target_include_directories(ground_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
sov_add_test(negative_obstacles_test SOURCES negative_obstacles_test.cpp DEPS sov_segmentation)
target_include_directories(negative_obstacles_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
sov_add_test(free_space_test SOURCES free_space_test.cpp DEPS sov_segmentation)
target_include_directories(free_space_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
sov_add_test(sov_obstacles_test SOURCES obstacles_test.cpp DEPS sov_segmentation OpenCV::imgproc)
target_include_directories(sov_obstacles_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
