# The learned perception backend: the RGB-D segmenter (libtorch, CPU), its
# training and its detector. torch/torch.h is included only by segmenter.cc,
# segmenter_net.cc and perception_trainer.cc; the headers others include
# (segmenter.h, learned_detector.h, perception_trainer.h) have no torch type.
mqa_cc_library(NAME mqa_frame_dataset SRCS frame_dataset.cc HDRS frame_dataset.h
  DEPS mqa::opencv mqa_detector PRIVATE_DEPS mqa_dataset_format mqa_random nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_segmenter_input SRCS segmenter_input.cc HDRS segmenter_input.h)
mqa_cc_library(NAME mqa_segmenter SRCS segmenter.cc segmenter_net.cc
  HDRS segmenter.h segmenter_io.h segmenter_net.h
  DEPS mqa_instance_grouping mqa_segmenter_input PRIVATE_DEPS mqa::torch nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_learned_detector SRCS learned_detector.cc HDRS learned_detector.h
  DEPS mqa_detector mqa_segmenter mqa_camera_model PRIVATE_DEPS mqa_ground_truth_detector)
mqa_cc_library(NAME mqa_perception_trainer SRCS perception_trainer.cc HDRS perception_trainer.h
  DEPS mqa_frame_dataset
  PRIVATE_DEPS mqa::torch mqa_torch_threads mqa_segmenter mqa_segmenter_input mqa_instance_matching mqa_line_chart
  mqa_random nlohmann_json::nlohmann_json)

mqa_cc_test(NAME segmenter_input_test SRCS test/segmenter_input_test.cc DEPS mqa_segmenter_input)
mqa_cc_test(NAME perception_trainer_test SRCS test/perception_trainer_test.cc
  DEPS mqa_perception_trainer mqa_learned_detector mqa_segmenter mqa::opencv mqa::torch)
