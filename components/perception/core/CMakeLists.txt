# Perception core: the detector interface, its backends and their registry (pure C++, no DDS).
mqa_cc_library(NAME mqa_detector SRCS detector.cc HDRS detector.h DEPS mqa_scene_graph)
mqa_cc_library(NAME mqa_ground_truth_detector SRCS ground_truth_detector.cc
  HDRS ground_truth_detector.h DEPS mqa_detector mqa_camera_model)
mqa_cc_library(NAME mqa_detector_backends SRCS backend_registry.cc HDRS backend_registry.h
  DEPS mqa_detector PRIVATE_DEPS mqa_ground_truth_detector)

mqa_cc_test(NAME detector_test SRCS test/detector_test.cc DEPS mqa_detector)
mqa_cc_test(NAME ground_truth_detector_test SRCS test/ground_truth_detector_test.cc
  DEPS mqa_ground_truth_detector)
mqa_cc_test(NAME backend_registry_test SRCS test/backend_registry_test.cc
  DEPS mqa_detector_backends)
mqa_cc_library(NAME mqa_frame_joiner SRCS frame_joiner.cc HDRS frame_joiner.h DEPS mqa_detector)
mqa_cc_test(NAME frame_joiner_test SRCS test/frame_joiner_test.cc DEPS mqa_frame_joiner)
