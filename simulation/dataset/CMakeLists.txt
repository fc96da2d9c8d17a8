# Dataset tool: episodes of (question, oracle pushes, frames, ground truth).
mqa_cc_library(NAME mqa_toy_world SRCS toy_world.cc HDRS toy_world.h episode_world.h
  DEPS mqa_oracle mqa_random mqa::opencv)

mqa_cc_test(NAME toy_world_test SRCS test/toy_world_test.cc DEPS mqa_toy_world)
