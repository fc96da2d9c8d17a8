add_subdirectory(common)
add_subdirectory(cli)
add_subdirectory(launch)
add_subdirectory(ur_driver)
