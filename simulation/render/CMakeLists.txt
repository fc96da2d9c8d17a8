# Owned by the render work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_render_image HDRS image.h)
mqa_cc_library(NAME mqa_camera_model SRCS camera_model.cc HDRS camera_model.h
  DEPS mqa_render_image Eigen3::Eigen)
mqa_cc_test(NAME camera_model_test SRCS test/camera_model_test.cc DEPS mqa_camera_model)
mqa_cc_library(NAME mqa_renderer SRCS renderer.cc HDRS renderer.h
  DEPS mqa_camera_model mqa_render_image Eigen3::Eigen
  PRIVATE_DEPS mqa_random mqa::osmesa)
mqa_cc_test(NAME renderer_test SRCS test/renderer_test.cc DEPS mqa_renderer)
mqa_cc_library(NAME mqa_snapshot_command SRCS snapshot_command.cc HDRS snapshot_command.h
  DEPS mqa_renderer mqa_object_geometry
  PRIVATE_DEPS mqa_catalogue mqa_world mqa_ground_truth_calculator mqa_ground_truth_json
    mqa_random mqa_cli11_parse mqa::opencv)
mqa_cc_binary(NAME mqa-snapshot SRCS snapshot_main.cc DEPS mqa_snapshot_command)
mqa_cc_test(NAME snapshot_command_test SRCS test/snapshot_command_test.cc
  DEPS mqa_snapshot_command nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_render_bench SRCS render_bench.cc HDRS render_bench.h DEPS mqa_renderer)
mqa_cc_test(NAME render_bench_test SRCS test/render_bench_test.cc DEPS mqa_render_bench)
# Prints render timings for the preview scenes (a benchmark, not a test).
mqa_cc_binary(NAME mqa-render-bench SRCS render_bench_main.cc
  DEPS mqa_render_bench mqa_snapshot_command mqa_catalogue)
