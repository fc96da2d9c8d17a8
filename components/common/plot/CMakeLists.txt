# Charts as pictures (OpenCV): training curves, per-step results.
mqa_cc_library(NAME mqa_line_chart SRCS line_chart.cc HDRS line_chart.h PRIVATE_DEPS mqa::opencv)
mqa_cc_test(NAME line_chart_test SRCS test/line_chart_test.cc DEPS mqa_line_chart mqa::opencv)
