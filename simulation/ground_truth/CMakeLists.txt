# Owned by the ground_truth work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_ground_truth SRCS ground_truth.cc HDRS ground_truth.h
  DEPS mqa_relation Eigen3::Eigen)
mqa_cc_library(NAME mqa_ground_truth_calculator SRCS ground_truth_calculator.cc
  HDRS ground_truth_calculator.h
  DEPS mqa_ground_truth mqa_renderer mqa_object_geometry Eigen3::Eigen)
mqa_cc_test(NAME ground_truth_calculator_test SRCS test/ground_truth_calculator_test.cc
  DEPS mqa_ground_truth_calculator)
mqa_cc_library(NAME mqa_ground_truth_json SRCS ground_truth_json.cc HDRS ground_truth_json.h
  DEPS mqa_ground_truth nlohmann_json::nlohmann_json PRIVATE_DEPS mqa_pose_json)
