mqa_cc_library(NAME mqa_random SRCS random.cc HDRS random.h)
mqa_cc_test(NAME random_test SRCS test/random_test.cc DEPS mqa_random)
