# The simulated arm: the UR5 in Simbody, trajectory playback, and pushes executed in the
# simulated world (the robot model and push planning are components/common/robot).
mqa_cc_library(NAME mqa_simbody_arm SRCS simbody_arm.cc HDRS simbody_arm.h
  DEPS mqa_arm_model PRIVATE_DEPS mqa::simbody)
# Simbody 3.7's headers are not valid C++20 for g++ 12 (ambiguous reversed operator==).
set_source_files_properties(simbody_arm.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")
mqa_cc_test(NAME simbody_arm_test SRCS test/simbody_arm_test.cc DEPS mqa_simbody_arm mqa_random)

mqa_cc_library(NAME mqa_sim_push SRCS sim_push.cc HDRS sim_push.h DEPS mqa_push_planner)
mqa_cc_test(NAME sim_push_test SRCS test/sim_push_test.cc DEPS mqa_sim_push)
mqa_cc_library(NAME mqa_trajectory_playback SRCS trajectory_playback.cc HDRS trajectory_playback.h
  DEPS mqa_simbody_arm mqa_joint_trajectory)
mqa_cc_test(NAME trajectory_playback_test SRCS test/trajectory_playback_test.cc
  DEPS mqa_trajectory_playback mqa_push_planner)

mqa_cc_library(NAME mqa_world_push SRCS world_push.cc HDRS world_push.h
  DEPS mqa_sim_push mqa_world mqa_renderer mqa_simbody_arm mqa_arm_model
  PRIVATE_DEPS mqa_trajectory_playback)
mqa_cc_test(NAME world_push_test SRCS test/world_push_test.cc DEPS mqa_world_push)
mqa_cc_library(NAME mqa_push_bench SRCS push_bench.cc HDRS push_bench.h
  DEPS mqa_scene_generator PRIVATE_DEPS mqa_world_push mqa_random)
