# Ground floor: the pinhole camera over the bin and the image types (RGB8, depth 32FC1, ids).
mqa_cc_library(NAME mqa_render_image HDRS image.h)
mqa_cc_library(NAME mqa_camera_model SRCS camera_model.cc HDRS camera_model.h
  DEPS mqa_render_image Eigen3::Eigen)
mqa_cc_test(NAME camera_model_test SRCS test/camera_model_test.cc DEPS mqa_camera_model)
