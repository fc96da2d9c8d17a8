# Launcher: launch file parsing and process supervision (`mqa launch`'s front-end is
# components/cli/launch_command).

mqa_cc_library(NAME mqa_launch_file
  SRCS launch_file.cc HDRS launch_file.h
  PRIVATE_DEPS yaml-cpp)

mqa_cc_library(NAME mqa_launcher
  SRCS launcher.cc HDRS launcher.h
  DEPS mqa_launch_file)

mqa_cc_test(NAME launch_file_test SRCS test/launch_file_test.cc DEPS mqa_launch_file)
mqa_cc_test(NAME launcher_test SRCS test/launcher_test.cc DEPS mqa_launcher)
