# Owned by the world work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_world SRCS world.cc HDRS world.h
  DEPS mqa_catalogue mqa_scene_generator mqa_physics_world PRIVATE_DEPS nlohmann_json::nlohmann_json)
mqa_cc_binary(NAME mqa-sim-determinism-helper SRCS test/determinism_helper.cc DEPS mqa_world)
mqa_cc_test(NAME world_test SRCS test/world_test.cc DEPS mqa_world)
add_dependencies(world_test mqa-sim-determinism-helper)

mqa_cc_library(NAME mqa_bench_sim_command SRCS bench_sim_command.cc HDRS bench_sim_command.h
  PRIVATE_DEPS mqa_world mqa_cli11_parse nlohmann_json::nlohmann_json)
# Render and push-step figures come from simulation/render and simulation/robot, which are
# declared after this folder: link them by name when their sources are there.
if(EXISTS ${CMAKE_SOURCE_DIR}/simulation/render/render_bench.h)
  target_link_libraries(mqa_bench_sim_command PRIVATE mqa_render_bench)
  target_compile_definitions(mqa_bench_sim_command PRIVATE MQA_HAVE_RENDER_BENCH=1)
endif()
if(EXISTS ${CMAKE_SOURCE_DIR}/simulation/robot/push_bench.h)
  target_link_libraries(mqa_bench_sim_command PRIVATE mqa_push_bench)
  target_compile_definitions(mqa_bench_sim_command PRIVATE MQA_HAVE_PUSH_BENCH=1)
endif()
mqa_cc_binary(NAME mqa-bench-sim SRCS bench_sim_main.cc DEPS mqa_bench_sim_command)
mqa_cc_test(NAME bench_sim_command_test SRCS test/bench_sim_command_test.cc
  DEPS mqa_bench_sim_command nlohmann_json::nlohmann_json)
