# The `mqa` command line: one binary, every subcommand's front-end (libraries below expose
# functions, never a command line; CONTRIBUTING.md, "Layers").

# The CLI11 front-ends' one parse step (header only; CLI11 is header only too).
mqa_cc_library(NAME mqa_cli11_parse HDRS cli11_parse.h)
mqa_cc_library(NAME mqa_mailbox HDRS mailbox.h DEPS Threads::Threads)
mqa_cc_library(NAME mqa_wall_clock HDRS wall_clock.h)
mqa_cc_library(NAME mqa_episode_replies HDRS episode_replies.h DEPS mqa_idl Threads::Threads)
mqa_cc_library(NAME mqa_wire_format SRCS wire_format.cc HDRS wire_format.h
  DEPS mqa_idl nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_typed_echo SRCS typed_echo.cc HDRS typed_echo.h DEPS mqa_dds mqa_wire_format)
mqa_cc_library(NAME mqa_topic_command SRCS topic_command.cc HDRS topic_command.h
  DEPS mqa_typed_echo mqa_cli11_parse mqa_signals)
mqa_cc_library(NAME mqa_ask_command SRCS ask_command.cc HDRS ask_command.h
  DEPS mqa_dds mqa_wire_format mqa_cli11_parse mqa_mailbox mqa_wall_clock
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_graph_command SRCS graph_command.cc HDRS graph_command.h
  DEPS mqa_dds mqa_wire_format mqa_mailbox
  PRIVATE_DEPS mqa_scene_graph_wire mqa_graph_db mqa_graph_picture mqa_deploy_path yaml-cpp
  mqa::opencv)
mqa_cc_library(NAME mqa_bench_graph_command SRCS bench_graph_command.cc HDRS bench_graph_command.h
  shipped_relations.h PRIVATE_DEPS mqa_graph_eval mqa_relation_forest mqa_percentile
  mqa_deploy_path nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_episode_command SRCS episode_command.cc HDRS episode_command.h
  DEPS mqa_dds mqa_wire_format mqa_cli11_parse mqa_mailbox)
mqa_cc_library(NAME mqa_bench_dds_command SRCS bench_dds_command.cc HDRS bench_dds_command.h
  DEPS mqa_dds mqa_cli11_parse nlohmann_json::nlohmann_json
  PRIVATE_DEPS mqa_percentile)
# `mqa bench episode`: question -> answer over DDS, and where the time goes (bench_timeline.h).
mqa_cc_library(NAME mqa_bench_timeline SRCS bench_timeline.cc HDRS bench_timeline.h)
mqa_cc_test(NAME bench_timeline_test SRCS test/bench_timeline_test.cc DEPS mqa_bench_timeline)
# `mqa launch FILE` as a child process, for the commands that need the whole system.
mqa_cc_library(NAME mqa_launched_system SRCS launched_system.cc HDRS launched_system.h
  PRIVATE_DEPS mqa_launch_file)
mqa_cc_library(NAME mqa_bench_episode_command SRCS bench_episode_command.cc
  HDRS bench_episode_command.h
  DEPS mqa_dds mqa_cli11_parse
  PRIVATE_DEPS mqa_bench_timeline mqa_percentile mqa_launched_system mqa_wall_clock mqa_episode_replies
  nlohmann_json::nlohmann_json)
# `mqa eval qa --over-dds`: a dataset's episodes through the launched components.
mqa_cc_library(NAME mqa_qa_eval_over_dds SRCS qa_eval_over_dds.cc HDRS qa_eval_over_dds.h
  DEPS mqa_qa_eval
  PRIVATE_DEPS mqa_dds mqa_launched_system mqa_episode_replies)

# `mqa parse`: the QA service's question parser (components/qa/core), no DDS.
mqa_cc_library(NAME mqa_parse_command SRCS parse_command.cc HDRS parse_command.h
  DEPS mqa_question_parser mqa_cli11_parse mqa_deploy_path mqa_catalogue nlohmann_json::nlohmann_json)

mqa_cc_library(NAME mqa_eval_command SRCS eval_command.cc HDRS eval_command.h shipped_relations.h
  PRIVATE_DEPS mqa_qa_eval mqa_qa_eval_over_dds mqa_results_report mqa_graph_eval
  mqa_eval_planner_command mqa_relation_forest mqa_deploy_path)
mqa_cc_library(NAME mqa_watch_command SRCS watch_command.cc HDRS watch_command.h
  PRIVATE_DEPS mqa_dds mqa_scene_graph_wire mqa_graph_picture mqa_signals mqa::opencv)
mqa_cc_binary(NAME mqa SRCS main.cc
  DEPS mqa_topic_command mqa_ask_command mqa_episode_command mqa_bench_dds_command
  mqa_parse_command mqa_eval_command mqa_graph_command mqa_bench_graph_command mqa_watch_command)
target_link_libraries(mqa PRIVATE mqa_launch_command mqa_snapshot_command mqa_push_command
  mqa_bench_sim_command mqa_dataset_command mqa_bench_episode_command)

# The simulation's front-ends: `mqa sim snapshot|push`, `mqa bench sim`, `mqa dataset`.
mqa_cc_library(NAME mqa_snapshot_command SRCS snapshot_command.cc HDRS snapshot_command.h
  DEPS mqa_renderer mqa_object_geometry
  PRIVATE_DEPS mqa_catalogue mqa_world mqa_ground_truth_calculator mqa_ground_truth_json mqa_pose_json
    mqa_random mqa_cli11_parse mqa::opencv)
mqa_cc_test(NAME snapshot_command_test SRCS test/snapshot_command_test.cc
  DEPS mqa_snapshot_command nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_push_command SRCS push_command.cc HDRS push_command.h
  DEPS mqa_world_push mqa_cli11_parse mqa::opencv nlohmann_json::nlohmann_json)
mqa_cc_test(NAME push_command_test SRCS test/push_command_test.cc DEPS mqa_push_command)
mqa_cc_library(NAME mqa_bench_sim_command SRCS bench_sim_command.cc HDRS bench_sim_command.h
  PRIVATE_DEPS mqa_percentile mqa_world mqa_render_bench mqa_push_bench mqa_cli11_parse
    nlohmann_json::nlohmann_json)
mqa_cc_test(NAME bench_sim_command_test SRCS test/bench_sim_command_test.cc
  DEPS mqa_bench_sim_command nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_dataset_command SRCS dataset_command.cc HDRS dataset_command.h
  DEPS mqa_dataset_generator mqa_dataset_stats mqa_question_templates
  PRIVATE_DEPS mqa_make_episode_world mqa_deploy_path mqa_cli11_parse mqa_catalogue)
mqa_cc_test(NAME dataset_command_test SRCS test/dataset_command_test.cc
  DEPS mqa_dataset_command mqa_dataset_format)
if(MQA_BUILD_TESTS)
  add_dependencies(dataset_command_test mqa)  # kills and resumes `mqa dataset generate`
endif()
mqa_cc_test(NAME sim_dataset_test SRCS test/sim_dataset_test.cc
  DEPS mqa_dataset_command mqa_dataset_format mqa_world mqa_renderer mqa_ground_truth_calculator
    mqa::opencv)

# `mqa train|eval|bench planner`: the learned planner (components/planner/learned).
mqa_cc_library(NAME mqa_train_planner_command SRCS train_planner_command.cc
  HDRS train_planner_command.h PRIVATE_DEPS mqa_planner_trainer)
mqa_cc_library(NAME mqa_eval_planner_command SRCS eval_planner_command.cc
  HDRS eval_planner_command.h PRIVATE_DEPS mqa_planner_eval mqa_torch_threads)
mqa_cc_library(NAME mqa_bench_planner_command SRCS bench_planner_command.cc
  HDRS bench_planner_command.h
  PRIVATE_DEPS mqa_percentile mqa_planner_model mqa_torch_threads mqa_deploy_path mqa_random nlohmann_json::nlohmann_json)
target_link_libraries(mqa PRIVATE mqa_train_planner_command mqa_bench_planner_command)
# `mqa train relations`: relation mode `learned`'s forest (components/eval/relation_training).
mqa_cc_library(NAME mqa_train_relations_command SRCS train_relations_command.cc
  HDRS train_relations_command.h PRIVATE_DEPS mqa_relation_training mqa_catalogue)
target_link_libraries(mqa PRIVATE mqa_train_relations_command)

mqa_cc_test(NAME graph_command_test SRCS test/graph_command_test.cc
  DEPS mqa_graph_command mqa_graph_db mqa::opencv)
mqa_cc_test(NAME bench_graph_command_test SRCS test/bench_graph_command_test.cc
  DEPS mqa_bench_graph_command)
mqa_cc_test(NAME wire_format_test SRCS test/wire_format_test.cc DEPS mqa_wire_format)

# `mqa train|eval|bench perception`, `mqa perceive`: the learned perception (CLI11).
mqa_cc_library(NAME mqa_perception_commands SRCS perception_commands.cc HDRS perception_commands.h
  PRIVATE_DEPS mqa_percentile mqa_torch_threads mqa_perception_trainer mqa_perception_eval mqa_learned_detector mqa_segmenter
  mqa_frame_dataset mqa_instance_grouping mqa_detection_picture mqa_deploy_path mqa::opencv
  mqa_perception_node mqa_dds mqa_dds_conversions mqa_mask_rle nlohmann_json::nlohmann_json)
target_link_libraries(mqa PRIVATE mqa_perception_commands)

# `mqa launch FILE`: the launcher (components/launch) behind CLI11.
mqa_cc_library(NAME mqa_launch_command SRCS launch_command.cc HDRS launch_command.h
  PRIVATE_DEPS mqa_launch_file mqa_launcher mqa_dds_security mqa_cli11_parse)
mqa_cc_test(NAME launch_command_test SRCS test/launch_command_test.cc
  DEPS mqa_launch_command mqa_launch_file)
if(MQA_BUILD_TESTS)
  add_dependencies(launch_command_test mqa)  # runs `mqa launch` as a subprocess
endif()
