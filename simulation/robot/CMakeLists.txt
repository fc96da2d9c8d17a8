# Owned by the robot work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_arm_model SRCS arm_model.cc HDRS arm_model.h
  DEPS Eigen3::Eigen PRIVATE_DEPS mqa::urdfdom)
target_compile_definitions(mqa_arm_model PRIVATE MQA_ROBOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mqa_cc_library(NAME mqa_kinematics SRCS kinematics.cc HDRS kinematics.h DEPS mqa_arm_model)
mqa_cc_library(NAME mqa_simbody_arm SRCS simbody_arm.cc HDRS simbody_arm.h
  DEPS mqa_arm_model PRIVATE_DEPS mqa::simbody)
# Simbody 3.7's headers are not valid C++20 for g++ 12 (ambiguous reversed operator==).
set_source_files_properties(simbody_arm.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")

mqa_cc_test(NAME arm_model_test SRCS test/arm_model_test.cc DEPS mqa_arm_model mqa_random)
mqa_cc_test(NAME kinematics_test SRCS test/kinematics_test.cc DEPS mqa_kinematics mqa_random)
mqa_cc_test(NAME simbody_arm_test SRCS test/simbody_arm_test.cc DEPS mqa_simbody_arm mqa_random)

mqa_cc_library(NAME mqa_joint_trajectory SRCS joint_trajectory.cc HDRS joint_trajectory.h
  DEPS Eigen3::Eigen)
mqa_cc_library(NAME mqa_push_planner SRCS push_planner.cc HDRS push_planner.h
  DEPS mqa_kinematics mqa_joint_trajectory mqa_camera_model)
mqa_cc_test(NAME push_planner_test SRCS test/push_planner_test.cc DEPS mqa_push_planner)
mqa_cc_library(NAME mqa_sim_push SRCS sim_push.cc HDRS sim_push.h DEPS mqa_push_planner)
mqa_cc_test(NAME sim_push_test SRCS test/sim_push_test.cc DEPS mqa_sim_push)
mqa_cc_library(NAME mqa_trajectory_playback SRCS trajectory_playback.cc HDRS trajectory_playback.h
  DEPS mqa_simbody_arm mqa_joint_trajectory)
mqa_cc_test(NAME trajectory_playback_test SRCS test/trajectory_playback_test.cc
  DEPS mqa_trajectory_playback mqa_push_planner)

# Wired to the Simbody world and the renderer (declared before this folder).
if(TARGET mqa_world AND TARGET mqa_renderer)
  mqa_cc_library(NAME mqa_world_push SRCS world_push.cc HDRS world_push.h
    DEPS mqa_sim_push mqa_world mqa_renderer)
  mqa_cc_test(NAME world_push_test SRCS test/world_push_test.cc DEPS mqa_world_push)
  mqa_cc_library(NAME mqa_push_command SRCS push_command.cc HDRS push_command.h
    DEPS mqa_world_push mqa_cli11_parse mqa::opencv nlohmann_json::nlohmann_json)
  mqa_cc_binary(NAME mqa-sim-push SRCS push_main.cc DEPS mqa_push_command)
  mqa_cc_test(NAME push_command_test SRCS test/push_command_test.cc DEPS mqa_push_command)
  mqa_cc_library(NAME mqa_push_bench SRCS push_bench.cc HDRS push_bench.h
    DEPS mqa_scene_generator PRIVATE_DEPS mqa_world_push mqa_random)
  mqa_cc_binary(NAME mqa-bench-push SRCS push_bench_main.cc DEPS mqa_push_bench)
endif()
