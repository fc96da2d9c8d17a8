# graph_store component: core library (pure C++, no DDS), the DDS node and its main.
add_subdirectory(core)
mqa_cc_library(NAME mqa_graph_store_node SRCS graph_store_node.cc HDRS graph_store_node.h
  DEPS mqa_dynamic_graph mqa_graph_db mqa_node mqa_work_queue mqa_component_main
  mqa_dds_conversions mqa_idl PRIVATE_DEPS mqa_scene_graph_wire mqa_relation_forest mqa_deploy_path)
mqa_cc_binary(NAME mqa-graph-store-node SRCS main.cc DEPS mqa_graph_store_node)
mqa_cc_test(NAME graph_store_node_test SRCS test/graph_store_node_test.cc
  DEPS mqa_graph_store_node mqa_scene_graph_wire mqa_mask_rle mqa_deploy_path LABELS dds)
