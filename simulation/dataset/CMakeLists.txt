# Dataset tool: episodes of (question, oracle pushes, frames, ground truth). FORMAT.md.
mqa_cc_library(NAME mqa_episode_world HDRS episode_world.h
  DEPS mqa_oracle mqa_difficulty mqa::opencv)
mqa_cc_library(NAME mqa_toy_world SRCS toy_world.cc HDRS toy_world.h
  DEPS mqa_episode_world mqa_oracle mqa_random mqa::opencv)
mqa_cc_library(NAME mqa_sim_episode_world SRCS sim_episode_world.cc HDRS sim_episode_world.h
  DEPS mqa_episode_world mqa_world mqa_renderer mqa_ground_truth_calculator mqa_world_push
    mqa_oracle_footprint mqa::opencv)
mqa_cc_library(NAME mqa_make_episode_world SRCS make_episode_world.cc HDRS make_episode_world.h
  DEPS mqa_episode_world PRIVATE_DEPS mqa_toy_world mqa_sim_episode_world)
mqa_cc_library(NAME mqa_dataset_format SRCS dataset_format.cc HDRS dataset_format.h
  DEPS mqa_episode_world mqa_question mqa_ground_truth_json nlohmann_json::nlohmann_json
  PRIVATE_DEPS mqa_random)
mqa_cc_library(NAME mqa_dataset_generator SRCS dataset_generator.cc HDRS dataset_generator.h
  DEPS mqa_dataset_format mqa_question_generator mqa_oracle PRIVATE_DEPS mqa_make_episode_world)
mqa_cc_library(NAME mqa_dataset_stats SRCS dataset_stats.cc HDRS dataset_stats.h
  DEPS mqa_dataset_format mqa_oracle_footprint mqa_question_generator PRIVATE_DEPS mqa_percentile)

mqa_cc_test(NAME toy_world_test SRCS test/toy_world_test.cc DEPS mqa_toy_world)
mqa_cc_test(NAME dataset_format_test SRCS test/dataset_format_test.cc DEPS mqa_dataset_format)
mqa_cc_test(NAME sim_episode_world_test SRCS test/sim_episode_world_test.cc
  DEPS mqa_sim_episode_world mqa_make_episode_world)
