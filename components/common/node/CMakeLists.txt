mqa_cc_library(NAME mqa_health SRCS health.cc HDRS health.h)
mqa_cc_library(NAME mqa_work_queue HDRS work_queue.h DEPS mqa_log Threads::Threads)
mqa_cc_library(NAME mqa_signals SRCS signals.cc HDRS signals.h DEPS Threads::Threads)
mqa_cc_library(NAME mqa_component_main SRCS component_main.cc HDRS component_main.h
  DEPS mqa_config mqa_signals mqa_log)
mqa_cc_library(NAME mqa_node SRCS node.cc HDRS node.h
  DEPS mqa_health mqa_dds mqa_dds_conversions mqa_config mqa_idl Threads::Threads)

mqa_cc_test(NAME health_test SRCS test/health_test.cc DEPS mqa_health)
mqa_cc_test(NAME node_test SRCS test/node_test.cc DEPS mqa_node mqa_component_main LABELS dds)
