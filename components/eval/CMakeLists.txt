# Evaluation: the system's cores in one process over dataset episodes (reads the sim's truth;
# nothing below it may). Front-end: `mqa eval qa` (components/cli).
# Why a closed-loop answer was wrong, judged from the truth (`mqa eval qa`'s error causes).
mqa_cc_library(NAME mqa_answer_errors SRCS answer_errors.cc HDRS answer_errors.h
  DEPS mqa_scene_graph mqa_question mqa_ground_truth)
mqa_cc_test(NAME answer_errors_test SRCS test/answer_errors_test.cc DEPS mqa_answer_errors)
mqa_cc_library(NAME mqa_qa_eval SRCS qa_eval.cc HDRS qa_eval.h
  DEPS mqa_dynamic_graph mqa_question mqa_learned_planner
  PRIVATE_DEPS mqa_answer_errors mqa_instance_matching mqa_torch_threads mqa_detector_backends mqa_graph_planner mqa_answerer mqa_question_parser
  mqa_catalogue mqa_dataset_format mqa_make_episode_world mqa_oracle mqa_answerability
  mqa_question_templates mqa_deploy_path mqa_percentile mqa_graph_picture mqa::opencv
  nlohmann_json::nlohmann_json)
mqa_cc_test(NAME qa_eval_test SRCS test/qa_eval_test.cc
  DEPS mqa_qa_eval mqa_planner_trainer mqa_dataset_generator mqa_question_templates mqa_deploy_path
  nlohmann_json::nlohmann_json)
# `mqa eval graph`: the dynamic graph replayed over a dataset's recorded frames and actions,
# scored against the frames' truth (relations, alignment).
mqa_cc_library(NAME mqa_graph_eval SRCS graph_eval.cc HDRS graph_eval.h
  DEPS mqa_dynamic_graph mqa_scene_graph mqa_relation_forest
  PRIVATE_DEPS mqa_detector_backends mqa_instance_matching
  mqa_deploy_path mqa_dataset_format mqa_graph_db mqa::opencv nlohmann_json::nlohmann_json)
mqa_cc_test(NAME graph_eval_test SRCS test/graph_eval_test.cc
  DEPS mqa_graph_eval mqa_dataset_generator mqa_question_templates mqa_deploy_path)
# `mqa train relations`: relation mode `learned`'s forest on the candidate pairs of datasets.
mqa_cc_library(NAME mqa_relation_training SRCS relation_training.cc HDRS relation_training.h
  DEPS mqa_relation_forest PRIVATE_DEPS mqa_graph_eval mqa_line_chart nlohmann_json::nlohmann_json)
mqa_cc_test(NAME relation_training_test SRCS test/relation_training_test.cc
  DEPS mqa_relation_training mqa_dataset_generator mqa_question_templates mqa_deploy_path)
mqa_cc_library(NAME mqa_results_report SRCS results_report.cc HDRS results_report.h
  DEPS mqa_qa_eval PRIVATE_DEPS mqa::opencv nlohmann_json::nlohmann_json)
mqa_cc_test(NAME results_report_test SRCS test/results_report_test.cc
  DEPS mqa_results_report mqa_dataset_generator mqa_question_templates mqa_deploy_path
  nlohmann_json::nlohmann_json)
# `mqa eval perception`: a detector against the exact truth of a dataset's frames.
mqa_cc_library(NAME mqa_perception_eval SRCS perception_eval.cc HDRS perception_eval.h
  PRIVATE_DEPS mqa_torch_threads mqa_learned_detector mqa_segmenter mqa_frame_dataset mqa_instance_matching
  mqa_detection_picture mqa_dataset_format mqa::opencv nlohmann_json::nlohmann_json)
