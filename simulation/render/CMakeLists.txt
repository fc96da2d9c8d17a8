# Owned by the render work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_render_image HDRS image.h)
mqa_cc_library(NAME mqa_camera_model SRCS camera_model.cc HDRS camera_model.h
  DEPS mqa_render_image Eigen3::Eigen)
mqa_cc_test(NAME camera_model_test SRCS test/camera_model_test.cc DEPS mqa_camera_model)
mqa_cc_library(NAME mqa_renderer SRCS renderer.cc HDRS renderer.h
  DEPS mqa_camera_model mqa_render_image Eigen3::Eigen
  PRIVATE_DEPS mqa_random mqa::osmesa)
mqa_cc_test(NAME renderer_test SRCS test/renderer_test.cc DEPS mqa_renderer)
