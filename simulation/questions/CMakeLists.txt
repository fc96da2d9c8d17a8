# Generated questions and their truth answers (the program is components/common/questions);
# templates as data (deploy/question_templates.yaml).
mqa_cc_library(NAME mqa_question SRCS question.cc HDRS question.h
  DEPS mqa_question_program Eigen3::Eigen)
mqa_cc_library(NAME mqa_question_templates SRCS question_templates.cc HDRS question_templates.h
  DEPS mqa_question PRIVATE_DEPS yaml-cpp)
mqa_cc_library(NAME mqa_answerability SRCS answerability.cc HDRS answerability.h DEPS mqa_question)
mqa_cc_library(NAME mqa_question_generator SRCS question_generator.cc HDRS question_generator.h
  DEPS mqa_question mqa_question_templates mqa_answerability mqa_random)

mqa_cc_test(NAME question_test SRCS test/question_test.cc DEPS mqa_question)
mqa_cc_test(NAME question_templates_test SRCS test/question_templates_test.cc
  DEPS mqa_question_templates)
mqa_cc_test(NAME answerability_test SRCS test/answerability_test.cc DEPS mqa_answerability)
mqa_cc_test(NAME question_generator_test SRCS test/question_generator_test.cc
  DEPS mqa_question_generator)
