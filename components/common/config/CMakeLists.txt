mqa_cc_library(NAME mqa_config SRCS config.cc HDRS config.h DEPS yaml-cpp)
mqa_cc_test(NAME config_test SRCS test/config_test.cc DEPS mqa_config)
mqa_cc_library(NAME mqa_deploy_path SRCS deploy_path.cc HDRS deploy_path.h)
target_compile_definitions(mqa_deploy_path PRIVATE MQA_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
