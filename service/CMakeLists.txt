add_subdirectory(common)
add_subdirectory(recording)
add_subdirectory(scene)
