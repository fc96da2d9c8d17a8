# Detector backends by name (ground-truth, learned, plug-ins), above core/ and learned/.
mqa_cc_library(NAME mqa_detector_backends SRCS backend_registry.cc HDRS backend_registry.h
  DEPS mqa_detector PRIVATE_DEPS mqa_torch_threads mqa_ground_truth_detector mqa_learned_detector)
mqa_cc_test(NAME backend_registry_test SRCS test/backend_registry_test.cc
  DEPS mqa_detector_backends)
