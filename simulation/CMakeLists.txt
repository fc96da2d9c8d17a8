# The simulated world and what is computed from its truth. Folders in dependency order:
# each may include the ground floor (components/common, not dds/ or node/) and the folders
# listed before it (CONTRIBUTING.md, "Layers"; tests/include_layers_test checks it).
add_subdirectory(scene)
add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(ground_truth)
add_subdirectory(world)
add_subdirectory(robot)
add_subdirectory(questions)
add_subdirectory(oracle)
add_subdirectory(dataset)
