mqa_cc_library(NAME mqa_dds_topics SRCS topics.cc HDRS topics.h)
mqa_cc_library(NAME mqa_dds_qos SRCS qos_profiles.cc HDRS qos_profiles.h DEPS mqa_dds_topics fastrtps)
mqa_cc_library(NAME mqa_dds_security SRCS security.cc HDRS security.h)
mqa_cc_library(NAME mqa_dds_participant SRCS participant.cc HDRS participant.h
  DEPS mqa_dds_qos mqa_dds_security fastrtps)
mqa_cc_library(NAME mqa_dds HDRS publisher.h subscriber.h DEPS mqa_dds_participant mqa_idl mqa_log)
mqa_cc_library(NAME mqa_dds_conversions SRCS conversions.cc HDRS conversions.h DEPS mqa_idl)
mqa_cc_library(NAME mqa_trajectory_wire SRCS trajectory_wire.cc HDRS trajectory_wire.h
  DEPS mqa_dds_conversions mqa_joint_trajectory mqa_idl)

mqa_cc_test(NAME topics_test SRCS test/topics_test.cc DEPS mqa_dds_topics)
mqa_cc_test(NAME idl_roundtrip_test SRCS test/idl_roundtrip_test.cc DEPS mqa_dds_conversions mqa_idl)
mqa_cc_test(NAME pubsub_test SRCS test/pubsub_test.cc DEPS mqa_dds LABELS dds)
mqa_cc_test(NAME security_files_test SRCS test/security_files_test.cc DEPS mqa_dds_security)
mqa_cc_test(NAME discovery_server_test SRCS test/discovery_server_test.cc DEPS mqa_dds LABELS dds)
mqa_cc_test(NAME xml_profile_test SRCS test/xml_profile_test.cc DEPS mqa_dds LABELS dds)
mqa_cc_library(NAME mqa_scene_graph_wire SRCS scene_graph_wire.cc HDRS scene_graph_wire.h
  DEPS mqa_scene_graph mqa_idl PRIVATE_DEPS mqa_mask_rle)
mqa_cc_test(NAME scene_graph_wire_test SRCS test/scene_graph_wire_test.cc DEPS mqa_scene_graph_wire)
