# Launcher: `mqa launch FILE` (launch file parsing, process supervision, the CLI command).

mqa_cc_library(NAME mqa_launch_file
  SRCS launch_file.cc HDRS launch_file.h
  PRIVATE_DEPS yaml-cpp)

mqa_cc_library(NAME mqa_launcher
  SRCS launcher.cc HDRS launcher.h
  DEPS mqa_launch_file)

mqa_cc_library(NAME mqa_launch_command
  SRCS launch_command.cc HDRS launch_command.h
  PRIVATE_DEPS mqa_launch_file mqa_launcher mqa_dds_security mqa_cli11_parse)

mqa_cc_binary(NAME mqa-launch SRCS main.cc DEPS mqa_launch_command)

mqa_cc_test(NAME launch_file_test SRCS test/launch_file_test.cc DEPS mqa_launch_file)
mqa_cc_test(NAME launcher_test SRCS test/launcher_test.cc DEPS mqa_launcher)
mqa_cc_test(NAME launch_command_test SRCS test/launch_command_test.cc
  DEPS mqa_launch_command mqa_launch_file)
if(MQA_BUILD_TESTS)
  # The command test runs the mqa-launch binary as a subprocess.
  add_dependencies(launch_command_test mqa-launch)
endif()
