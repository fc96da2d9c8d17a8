add_subdirectory(random)
add_subdirectory(config)
add_subdirectory(dds)
add_subdirectory(node)
