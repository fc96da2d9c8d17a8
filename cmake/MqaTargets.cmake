# Target helpers for mqa. One library target per header/source pair (Drake style):
#
#   mqa_cc_library(NAME mqa_foo SRCS foo.cc HDRS foo.h DEPS mqa_bar Eigen3::Eigen)
#   mqa_cc_binary(NAME mqa-foo SRCS main.cc DEPS mqa_foo)
#   mqa_cc_test(NAME foo_test SRCS test/foo_test.cc DEPS mqa_foo [LABELS dds] [SERIAL])
#
# Warnings apply to our targets only (never to Debian's headers, which are SYSTEM).

set(MQA_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(MQA_WERROR)
  list(APPEND MQA_WARNINGS -Werror)
endif()

# Sanitizers apply to the whole build so that every library is instrumented alike.
if(MQA_SANITIZE)
  add_compile_options(-fsanitize=${MQA_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${MQA_SANITIZE})
endif()

function(_mqa_common target)
  target_compile_options(${target} PRIVATE ${MQA_WARNINGS})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>)
endfunction()

function(mqa_cc_library)
  cmake_parse_arguments(A "" "NAME" "SRCS;HDRS;DEPS;PRIVATE_DEPS" ${ARGN})
  if(A_SRCS)
    add_library(${A_NAME} STATIC ${A_SRCS} ${A_HDRS})
    _mqa_common(${A_NAME})
    target_link_libraries(${A_NAME} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
    set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${A_NAME} INTERFACE ${A_HDRS})
    target_include_directories(${A_NAME} INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>)
    target_link_libraries(${A_NAME} INTERFACE ${A_DEPS})
  endif()
endfunction()

function(mqa_cc_binary)
  cmake_parse_arguments(A "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SRCS})
  _mqa_common(${A_NAME})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS})
endfunction()

# Tests run from the build tree; each DDS test picks its own domain id (see
# components/common/dds/test_domain.h) so `ctest -j` is safe.
function(mqa_cc_test)
  cmake_parse_arguments(A "SERIAL" "NAME;TIMEOUT" "SRCS;DEPS;LABELS" ${ARGN})
  if(NOT MQA_BUILD_TESTS)
    return()
  endif()
  add_executable(${A_NAME} ${A_SRCS})
  _mqa_common(${A_NAME})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${A_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  # One ctest entry per test binary keeps discovery cheap on 2 cores.
  add_test(NAME ${A_NAME} COMMAND ${A_NAME} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${A_NAME} PROPERTIES TIMEOUT ${A_TIMEOUT})
  set_property(TEST ${A_NAME} PROPERTY ENVIRONMENT
    "MQA_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "MQA_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
  if(A_LABELS)
    set_property(TEST ${A_NAME} PROPERTY LABELS ${A_LABELS})
  endif()
  if(A_SERIAL)
    set_property(TEST ${A_NAME} PROPERTY RUN_SERIAL TRUE)
  endif()
endfunction()
