# Ground floor: order statistics of measured samples (medians, p90) for every reported figure.
mqa_cc_library(NAME mqa_percentile SRCS percentile.cc HDRS percentile.h)
mqa_cc_test(NAME percentile_test SRCS test/percentile_test.cc DEPS mqa_percentile)
