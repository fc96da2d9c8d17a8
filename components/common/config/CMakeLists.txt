mqa_cc_library(NAME mqa_config SRCS config.cc HDRS config.h DEPS yaml-cpp)
mqa_cc_test(NAME config_test SRCS test/config_test.cc DEPS mqa_config)
