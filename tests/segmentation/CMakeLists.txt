# The segmentation's internal parts (service/segmentation/src) on synthetic scenes.
sov_add_test(negative_obstacles_test SOURCES negative_obstacles_test.cpp DEPS sov_segmentation)
target_include_directories(negative_obstacles_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
sov_add_test(free_space_test SOURCES free_space_test.cpp DEPS sov_segmentation)
target_include_directories(free_space_test PRIVATE ${CMAKE_SOURCE_DIR}/service/segmentation/src)
