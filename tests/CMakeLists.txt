# One folder of tests a component; each uses sov_add_test (cmake/SovComponent.cmake).
add_subdirectory(recording)
add_subdirectory(scene)
add_subdirectory(pipeline)
add_subdirectory(fusion)
add_subdirectory(replay)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(belt_protocol)
