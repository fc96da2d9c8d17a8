# Perception core: the detector interface, the ground-truth backend, bottom-up
# instance grouping and instance matching (pure C++, no DDS, no torch).
mqa_cc_library(NAME mqa_detector SRCS detector.cc HDRS detector.h DEPS mqa_scene_graph)
mqa_cc_library(NAME mqa_ground_truth_detector SRCS ground_truth_detector.cc
  HDRS ground_truth_detector.h DEPS mqa_detector mqa_camera_model)
mqa_cc_library(NAME mqa_frame_joiner SRCS frame_joiner.cc HDRS frame_joiner.h DEPS mqa_detector)
mqa_cc_library(NAME mqa_instance_grouping SRCS instance_grouping.cc HDRS instance_grouping.h
  DEPS mqa_scene_graph)
mqa_cc_library(NAME mqa_instance_matching SRCS instance_matching.cc HDRS instance_matching.h
  DEPS mqa_scene_graph)

mqa_cc_test(NAME detector_test SRCS test/detector_test.cc DEPS mqa_detector)
mqa_cc_test(NAME ground_truth_detector_test SRCS test/ground_truth_detector_test.cc
  DEPS mqa_ground_truth_detector)
mqa_cc_test(NAME frame_joiner_test SRCS test/frame_joiner_test.cc DEPS mqa_frame_joiner)
mqa_cc_test(NAME instance_grouping_test SRCS test/instance_grouping_test.cc
  DEPS mqa_instance_grouping)
mqa_cc_test(NAME instance_matching_test SRCS test/instance_matching_test.cc
  DEPS mqa_instance_matching)
mqa_cc_library(NAME mqa_detection_picture SRCS detection_picture.cc HDRS detection_picture.h
  DEPS mqa_scene_graph mqa::opencv)
