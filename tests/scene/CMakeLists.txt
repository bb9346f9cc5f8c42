sov_add_test(scene_frame_test SOURCES scene_frame_test.cpp DEPS sov_scene)
