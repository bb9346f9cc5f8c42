add_subdirectory(eval)
add_subdirectory(datasets)
add_subdirectory(sim)
add_subdirectory(tools)
