# The OSMesa renderer of the simulated camera (the camera model is components/common/camera).
mqa_cc_library(NAME mqa_renderer SRCS renderer.cc HDRS renderer.h
  DEPS mqa_camera_model mqa_render_image mqa_object_geometry Eigen3::Eigen
  PRIVATE_DEPS mqa_random mqa::osmesa)
mqa_cc_test(NAME renderer_test SRCS test/renderer_test.cc DEPS mqa_renderer mqa_catalogue)
mqa_cc_library(NAME mqa_render_bench SRCS render_bench.cc HDRS render_bench.h DEPS mqa_renderer PRIVATE_DEPS mqa_percentile)
mqa_cc_test(NAME render_bench_test SRCS test/render_bench_test.cc DEPS mqa_render_bench)
