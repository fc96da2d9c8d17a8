mqa_cc_library(NAME mqa_log SRCS log.cc HDRS log.h DEPS mqa::spdlog)

mqa_cc_test(NAME log_test SRCS test/log_test.cc DEPS mqa_log)
