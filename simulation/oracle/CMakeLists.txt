# The least-action-steps oracle (see oracle.h).
mqa_cc_library(NAME mqa_oracle_footprint SRCS footprint.cc HDRS footprint.h DEPS Eigen3::Eigen)
mqa_cc_library(NAME mqa_oracle SRCS oracle.cc HDRS oracle.h
  DEPS mqa_oracle_footprint mqa_answerability)

mqa_cc_test(NAME footprint_test SRCS test/footprint_test.cc DEPS mqa_oracle_footprint)
mqa_cc_test(NAME oracle_test SRCS test/oracle_test.cc DEPS mqa_oracle mqa_toy_world)
