sov_add_test(scene_frame_test SOURCES scene_frame_test.cpp DEPS sov_scene)
sov_add_test(scene_file_test SOURCES scene_file_test.cpp DEPS sov_scene)
