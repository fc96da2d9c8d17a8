# The simulated world: a seeded scene settled by the physics, saved and restored.
mqa_cc_library(NAME mqa_world SRCS world.cc HDRS world.h
  DEPS mqa_catalogue mqa_scene_generator mqa_physics_world
  PRIVATE_DEPS mqa_pose_json nlohmann_json::nlohmann_json)
mqa_cc_binary(NAME mqa-sim-determinism-helper SRCS test/determinism_helper.cc DEPS mqa_world)
mqa_cc_test(NAME world_test SRCS test/world_test.cc DEPS mqa_world)
add_dependencies(world_test mqa-sim-determinism-helper)
