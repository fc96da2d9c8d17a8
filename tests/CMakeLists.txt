# Cross-cutting tests: multi-process DDS, two hosts in network namespaces,
# formatting, the include layers, and the Simbody NDEBUG guard.

mqa_cc_binary(NAME dds_peer SRCS dds_peer.cc DEPS mqa_dds mqa_dds_conversions mqa_signals)
set_target_properties(dds_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Serial: the 30 Hz stream must arrive complete, so no other test competes for the 2 cores.
mqa_cc_test(NAME dds_multiprocess_test SRCS dds_multiprocess_test.cc
  DEPS mqa_dds mqa_dds_conversions LABELS dds SERIAL)
add_dependencies(dds_multiprocess_test dds_peer)
set_property(TEST dds_multiprocess_test APPEND PROPERTY ENVIRONMENT
  "MQA_TEST_BIN_DIR=${CMAKE_BINARY_DIR}/tests")

# The layer rule of CONTRIBUTING.md on every #include (reads the source tree, builds nothing).
mqa_cc_test(NAME include_layers_test SRCS include_layers_test.cc)

# The IDL CMake function as a new component calls it (its own IDL in its own folder).
add_test(NAME idl_library_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/idl_library_test.sh)
set_tests_properties(idl_library_test PROPERTIES TIMEOUT 300
  ENVIRONMENT "MQA_TEST_TMP=${CMAKE_BINARY_DIR}/tests/tmp")

mqa_simbody_sources(simbody_ndebug_test.cc)
mqa_cc_test(NAME simbody_ndebug_test SRCS simbody_ndebug_test.cc DEPS mqa::simbody)

add_test(NAME two_hosts_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts_test.sh)
set_tests_properties(two_hosts_test PROPERTIES TIMEOUT 180 LABELS "dds;netns"
  ENVIRONMENT "MQA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;MQA_TEST_BIN_DIR=${CMAKE_BINARY_DIR}/tests")

# The learned perception's commands on a tiny toy-test dataset (train, eval, perceive, bench).
add_test(NAME perception_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/perception_cli_test.sh)
set_tests_properties(perception_cli_test PROPERTIES TIMEOUT 300
  ENVIRONMENT "MQA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;MQA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

add_test(NAME format_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh)
set_tests_properties(format_test PROPERTIES TIMEOUT 120
  ENVIRONMENT "MQA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")

mqa_cc_test(NAME sim_driver_system_test SRCS sim_driver_system_test.cc DEPS mqa_dds mqa_dds_conversions
  LABELS "dds;system"
  TIMEOUT 600)
add_dependencies(sim_driver_system_test mqa-sim-node mqa-ur-driver-node mqa)

add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
set_tests_properties(cli_test PROPERTIES TIMEOUT 300 LABELS dds
  ENVIRONMENT "MQA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;MQA_TEST_BIN_DIR=${CMAKE_BINARY_DIR}/tests;MQA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")


# The whole system answering over DDS (six processes); serial: it needs both cores.
mqa_cc_test(NAME qa_system_test SRCS qa_system_test.cc DEPS mqa_dds LABELS "dds;system"
  TIMEOUT 900 SERIAL)
add_dependencies(qa_system_test mqa-sim-node mqa-ur-driver-node mqa-perception-node
  mqa-graph-store-node mqa-planner-node mqa-qa-node)

# `mqa eval qa --over-dds` against the in-process evaluation (six processes); serial.
mqa_cc_test(NAME eval_over_dds_test SRCS eval_over_dds_test.cc
  DEPS mqa_qa_eval_over_dds mqa_qa_eval mqa_dataset_generator mqa_question_templates mqa_deploy_path
  LABELS "dds;system" TIMEOUT 900 SERIAL)
add_dependencies(eval_over_dds_test mqa-sim-node mqa-ur-driver-node mqa-perception-node
  mqa-graph-store-node mqa-planner-node mqa-qa-node)

# DDS Security: certificates made at test time (deploy/security/make_certs.sh, openssl).
mqa_cc_test(NAME security_test SRCS security_test.cc DEPS mqa_dds mqa_node LABELS dds)

# The robot cell over a lossy link (two namespaces, iptables statistic drop; root only,
# skipped with 77 elsewhere): at 10 % loss every reset, push and settled frame completes.
mqa_cc_binary(NAME loss_observer SRCS loss/loss_observer.cc DEPS mqa_dds mqa_signals mqa_idl)
set_target_properties(loss_observer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME loss_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loss/loss_test.sh --loss 0.10 --rounds 5)
set_tests_properties(loss_test PROPERTIES TIMEOUT 600 LABELS "dds;netns;loss" SKIP_RETURN_CODE 77
  ENVIRONMENT "MQA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;MQA_TEST_BIN_DIR=${CMAKE_BINARY_DIR}/tests;MQA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
add_dependencies(loss_observer mqa-sim-node mqa-ur-driver-node mqa)

# The whole system in containers (tests/containers/container_test.sh: root, podman,
# mmdebstrap, runc, catatonit): builds the images (cached rootfs), one pod with every
# component, then one pod per component over UDP with a discovery server; a question from
# the host and one from a container in each. Opt-in: skipped (77) unless MQA_CONTAINER_TEST=1.
add_test(NAME container_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/containers/container_test.sh)
set_tests_properties(container_test PROPERTIES TIMEOUT 1200 LABELS "containers;system"
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  ENVIRONMENT "MQA_UNDER_CTEST=1;MQA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;MQA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
