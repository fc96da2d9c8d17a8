# The learned planner (issue 12): the paper's imitation learner. Only planner_model.cc includes
# torch; everything else is plain C++.
mqa_cc_library(NAME mqa_planner_episodes SRCS episode_reader.cc HDRS episode_reader.h
  DEPS mqa::opencv PRIVATE_DEPS nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_planner_vocabulary SRCS vocabulary.cc HDRS vocabulary.h)
mqa_cc_library(NAME mqa_imitation_metrics SRCS imitation_metrics.cc HDRS imitation_metrics.h
  DEPS mqa_planner_episodes)
mqa_cc_library(NAME mqa_planner_model SRCS planner_model.cc HDRS planner_model.h
  DEPS mqa_planner_episodes mqa_planner_vocabulary
  PRIVATE_DEPS mqa::torch nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_planner_eval SRCS planner_eval.cc HDRS planner_eval.h
  DEPS mqa_planner_model mqa_imitation_metrics PRIVATE_DEPS nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_planner_trainer SRCS planner_trainer.cc HDRS planner_trainer.h
  DEPS mqa_planner_model PRIVATE_DEPS mqa_torch_threads mqa_planner_eval mqa_random mqa::opencv
  nlohmann_json::nlohmann_json)

mqa_cc_test(NAME planner_episodes_test SRCS test/episode_reader_test.cc
  DEPS mqa_planner_episodes mqa_planner_vocabulary mqa_imitation_metrics mqa_dataset_generator mqa_question_templates
    mqa_deploy_path)
mqa_cc_test(NAME planner_model_test SRCS test/planner_model_test.cc
  DEPS mqa_planner_model mqa_planner_trainer mqa_planner_eval mqa_learned_planner mqa_push_geometry
    mqa_torch_threads
    nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_learned_planner SRCS learned_planner.cc HDRS learned_planner.h
  DEPS mqa_planner_model mqa_scene_graph mqa::opencv PRIVATE_DEPS mqa_push_geometry)
