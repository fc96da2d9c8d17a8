# QA core (pure C++, no DDS): the question vocabulary, the parser, the answerer, and the
# node's maps bounded by arrival (finished explorations, latest graphs).
mqa_cc_library(NAME mqa_question_vocabulary SRCS question_vocabulary.cc HDRS question_vocabulary.h
  PRIVATE_DEPS mqa_config mqa_catalogue)
mqa_cc_library(NAME mqa_question_parser SRCS question_parser.cc HDRS question_parser.h
  DEPS mqa_question_vocabulary mqa_question)

mqa_cc_test(NAME question_vocabulary_test SRCS test/question_vocabulary_test.cc
  DEPS mqa_question_vocabulary mqa_config mqa_deploy_path)
mqa_cc_test(NAME question_parser_test SRCS test/question_parser_test.cc
  DEPS mqa_question_parser mqa_question_templates mqa_deploy_path)
mqa_cc_library(NAME mqa_answerer SRCS answerer.cc HDRS answerer.h DEPS mqa_scene_graph mqa_question)
mqa_cc_test(NAME answerer_test SRCS test/answerer_test.cc DEPS mqa_answerer)
mqa_cc_library(NAME mqa_recent_map HDRS recent_map.h)
mqa_cc_test(NAME recent_map_test SRCS test/recent_map_test.cc DEPS mqa_recent_map)
