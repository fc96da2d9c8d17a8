# UR driver: core library (pure C++, no DDS), the DDS node and its main.
add_subdirectory(core)
mqa_cc_library(NAME mqa_ur_driver_node SRCS ur_driver_node.cc HDRS ur_driver_node.h
  DEPS mqa_ur_driver_core mqa_node mqa_work_queue mqa_component_main mqa_dds_conversions
  PRIVATE_DEPS mqa_trajectory_wire)
mqa_cc_binary(NAME mqa-ur-driver-node SRCS main.cc DEPS mqa_ur_driver_node)
