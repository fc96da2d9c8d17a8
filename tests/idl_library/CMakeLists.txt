# A component-sized project that declares IDL of its own with mqa_idl_library (cmake/MqaIdl.cmake),
# one library including the other's messages, and a program that round-trips a sample through
# the generated type support. Configured and built by tests/CMakeLists.txt (idl_library_test).
cmake_minimum_required(VERSION 3.25)
project(mqa_idl_library_test LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
include(${MQA_SOURCE_DIR}/cmake/MqaIdl.cmake)

mqa_idl_library(NAME demo_base_idl ROOT ${MQA_SOURCE_DIR}/idl FILES std_msgs/msg/Header.idl
  builtin_interfaces/msg/Time.idl)
mqa_idl_library(NAME demo_idl ROOT ${CMAKE_CURRENT_SOURCE_DIR}/idl FILES demo/msg/Reading.idl
  DEPS demo_base_idl)
add_executable(roundtrip roundtrip.cc)
target_link_libraries(roundtrip PRIVATE demo_idl)
