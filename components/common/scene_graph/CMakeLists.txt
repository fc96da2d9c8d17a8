# Scene-graph library (pure C++, no DDS): core types, JSON/DOT, mask RLE, one frame's relations.
mqa_cc_library(NAME mqa_relation SRCS relation.cc HDRS relation.h)
mqa_cc_library(NAME mqa_scene_graph SRCS scene_graph.cc HDRS scene_graph.h detection.h
  DEPS mqa_relation PRIVATE_DEPS nlohmann_json::nlohmann_json)
mqa_cc_library(NAME mqa_mask_rle SRCS mask_rle.cc HDRS mask_rle.h DEPS mqa_scene_graph)
mqa_cc_library(NAME mqa_relations SRCS relations.cc HDRS relations.h DEPS mqa_scene_graph)
# The per-pixel contact loops are the graph update's hot path: -O3 (after the build type's -O2)
# took mode learned's frame relations from 1.06 to 0.90 ms in graph_store_bench, with the same
# relations (README "The scene graph and its store").
set_source_files_properties(relations.cc PROPERTIES COMPILE_OPTIONS "-O3")

mqa_cc_test(NAME scene_graph_test SRCS test/scene_graph_test.cc DEPS mqa_scene_graph)
mqa_cc_test(NAME mask_rle_test SRCS test/mask_rle_test.cc DEPS mqa_mask_rle mqa_random)
mqa_cc_test(NAME relations_test SRCS test/relations_test.cc DEPS mqa_relations)
# The graph drawn over its RGB frame (OpenCV).
mqa_cc_library(NAME mqa_graph_picture SRCS graph_picture.cc HDRS graph_picture.h
  DEPS mqa_scene_graph mqa::opencv)
mqa_cc_test(NAME graph_picture_test SRCS test/graph_picture_test.cc DEPS mqa_graph_picture)
# Relation mode `learned`'s pair scorer: a dlib random forest (Debian libdlib-dev).
find_package(dlib REQUIRED)
mqa_cc_library(NAME mqa_relation_forest SRCS relation_forest.cc HDRS relation_forest.h
  DEPS mqa_relations PRIVATE_DEPS dlib::dlib)
mqa_cc_test(NAME relation_forest_test SRCS test/relation_forest_test.cc
  DEPS mqa_relation_forest mqa_random mqa_catalogue mqa_deploy_path)
