# The planner: core (pure C++: push geometry, the `graph` planner), node (DDS), main.
add_subdirectory(learned)
mqa_cc_library(NAME mqa_push_geometry SRCS core/push_geometry.cc HDRS core/push_geometry.h
  DEPS mqa_scene_graph)
mqa_cc_library(NAME mqa_graph_planner SRCS core/graph_planner.cc HDRS core/graph_planner.h
  DEPS mqa_push_geometry mqa_scene_graph mqa_question)
mqa_cc_test(NAME graph_planner_test SRCS core/test/graph_planner_test.cc DEPS mqa_graph_planner)
mqa_cc_library(NAME mqa_planner_node SRCS planner_node.cc HDRS planner_node.h
  DEPS mqa_graph_planner mqa_node mqa_component_main mqa_scene_graph_wire mqa_learned_planner
  PRIVATE_DEPS mqa_torch_threads mqa_deploy_path mqa_dds_conversions)
mqa_cc_binary(NAME mqa-planner-node SRCS main.cc DEPS mqa_planner_node)
mqa_cc_test(NAME planner_node_test SRCS test/planner_node_test.cc
  DEPS mqa_planner_node mqa_scene_graph_wire mqa_dds_conversions LABELS dds)
