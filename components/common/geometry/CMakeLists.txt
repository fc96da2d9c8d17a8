# Ground floor: geometry codecs (the one JSON spelling of a pose).
mqa_cc_library(NAME mqa_pose_json SRCS pose_json.cc HDRS pose_json.h
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
mqa_cc_test(NAME pose_json_test SRCS test/pose_json_test.cc DEPS mqa_pose_json)
