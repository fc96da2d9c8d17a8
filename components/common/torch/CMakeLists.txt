# Process-wide libtorch settings (threads, allocator) shared by every learned model.
mqa_cc_library(NAME mqa_torch_threads SRCS torch_threads.cc HDRS torch_threads.h
  PRIVATE_DEPS mqa::torch)
mqa_cc_test(NAME torch_threads_test SRCS test/torch_threads_test.cc
  DEPS mqa_torch_threads mqa::torch)
