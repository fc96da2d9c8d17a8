# Perception: core (detector interface and backends, pure C++), the DDS node and its main.
add_subdirectory(core)
add_subdirectory(learned)
add_subdirectory(backends)
mqa_cc_library(NAME mqa_perception_node SRCS perception_node.cc HDRS perception_node.h
  DEPS mqa_detector mqa_frame_joiner mqa_node mqa_work_queue mqa_component_main mqa_idl
  PRIVATE_DEPS mqa_detector_backends mqa_segmenter mqa_dds_conversions mqa_mask_rle mqa_deploy_path)
mqa_cc_binary(NAME mqa-perception-node SRCS main.cc DEPS mqa_perception_node)
mqa_cc_test(NAME perception_node_test SRCS test/perception_node_test.cc
  DEPS mqa_perception_node mqa_mask_rle mqa_dds_conversions mqa_perception_trainer mqa::opencv
  LABELS dds)
if(MQA_BUILD_TESTS)
  add_dependencies(perception_node_test mqa-perception-node)
endif()
