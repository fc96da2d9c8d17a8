# The simulation component: core (pure C++: world, renderer, truth, arm), node
# (DDS), main.
mqa_cc_library(NAME mqa_sim_core SRCS core/sim_core.cc HDRS core/sim_core.h
  DEPS mqa_world mqa_renderer mqa_ground_truth_calculator mqa_arm_model mqa_simbody_arm
  mqa_joint_trajectory PRIVATE_DEPS mqa_push_planner mqa_trajectory_playback mqa_world_push)
mqa_cc_test(NAME sim_core_test SRCS core/test/sim_core_test.cc
  DEPS mqa_sim_core mqa_push_planner mqa_world_push)
mqa_cc_library(NAME mqa_sim_node SRCS sim_node.cc HDRS sim_node.h
  DEPS mqa_sim_core mqa_node mqa_work_queue mqa_component_main mqa_dds_conversions
  mqa_trajectory_wire)
mqa_cc_binary(NAME mqa-sim-node SRCS main.cc DEPS mqa_sim_node)
