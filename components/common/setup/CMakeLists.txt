# Ground floor: the benchmark setup every layer shares (bin, camera, push grid; difficulty).
mqa_cc_library(NAME mqa_difficulty SRCS difficulty.cc HDRS difficulty.h)
mqa_cc_library(NAME mqa_setup HDRS setup.h)
mqa_cc_test(NAME difficulty_test SRCS test/difficulty_test.cc DEPS mqa_difficulty)
