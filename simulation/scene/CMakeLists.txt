# Seeded scenes drawn from the catalogue (components/common/catalogue).
mqa_cc_library(NAME mqa_scene_generator SRCS scene_generator.cc HDRS scene_generator.h
  DEPS mqa_catalogue mqa_difficulty)
mqa_cc_test(NAME scene_generator_test SRCS test/scene_generator_test.cc DEPS mqa_scene_generator)
