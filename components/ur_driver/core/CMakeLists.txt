mqa_cc_library(NAME mqa_tcp_client SRCS tcp_client.cc HDRS tcp_client.h)
mqa_cc_library(NAME mqa_urscript SRCS urscript.cc HDRS urscript.h DEPS mqa_push_planner)
mqa_cc_library(NAME mqa_ur_driver_core SRCS ur_driver_core.cc HDRS ur_driver_core.h
  DEPS mqa_push_planner mqa_urscript mqa_tcp_client)
mqa_cc_test(NAME urscript_test SRCS test/urscript_test.cc DEPS mqa_urscript)
mqa_cc_test(NAME ur_driver_core_test SRCS test/ur_driver_core_test.cc
  DEPS mqa_ur_driver_core Threads::Threads)
