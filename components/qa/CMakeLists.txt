# QA service: core libraries (pure C++, no DDS) in core/, the DDS node and its main.
add_subdirectory(core)
mqa_cc_library(NAME mqa_qa_node SRCS qa_node.cc HDRS qa_node.h
  DEPS mqa_question_parser mqa_answerer mqa_recent_map mqa_node mqa_work_queue mqa_component_main
  PRIVATE_DEPS mqa_scene_graph_wire mqa_catalogue mqa_deploy_path)
mqa_cc_binary(NAME mqa-qa-node SRCS main.cc DEPS mqa_qa_node)
mqa_cc_test(NAME qa_node_test SRCS test/qa_node_test.cc DEPS mqa_qa_node mqa_deploy_path LABELS dds)
