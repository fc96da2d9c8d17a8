# graph_store core: pure C++ (no DDS). dlib's max_cost_assignment is a header
# template, but dlib's config.h checks the library version at link time, so the
# assignment links dlib::dlib (Debian libdlib-dev, CMake config in /usr/lib/.../cmake/dlib).
find_package(dlib REQUIRED)
find_package(SQLite3 REQUIRED)

mqa_cc_library(NAME mqa_graph_assignment SRCS assignment.cc HDRS assignment.h
  PRIVATE_DEPS dlib::dlib)
mqa_cc_library(NAME mqa_dynamic_graph SRCS dynamic_graph.cc HDRS dynamic_graph.h
  DEPS mqa_scene_graph mqa_relations PRIVATE_DEPS mqa_graph_assignment)
mqa_cc_library(NAME mqa_graph_db SRCS graph_db.cc HDRS graph_db.h
  DEPS mqa_scene_graph PRIVATE_DEPS SQLite::SQLite3)

mqa_cc_test(NAME graph_assignment_test SRCS test/assignment_test.cc
  DEPS mqa_graph_assignment mqa_random)
mqa_cc_test(NAME dynamic_graph_test SRCS test/dynamic_graph_test.cc DEPS mqa_dynamic_graph)
mqa_cc_test(NAME graph_db_test SRCS test/graph_db_test.cc DEPS mqa_graph_db)

# Timing (Google Benchmark; not a test).
mqa_cc_binary(NAME graph_store_bench SRCS bench/graph_bench.cc
  DEPS mqa_dynamic_graph mqa_graph_db mqa_random mqa_relation_forest mqa_deploy_path
  benchmark::benchmark)
