cmake_minimum_required(VERSION 3.25)
project(mqa VERSION 0.1.0 LANGUAGES C CXX)

# Manipulation Question Answering: DDS microservices over a Simbody simulation.
# See README.md for the architecture; cmake/MqaTargets.cmake for the target helpers.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MQA_WERROR "Treat warnings on mqa targets as errors" OFF)
set(MQA_SANITIZE "" CACHE STRING "Sanitizers: '' | address,undefined | thread")
option(MQA_BUILD_TESTS "Build the tests" ON)

# Every executable lands in <build>/bin, every library in <build>/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(MqaTargets)
include(MqaDependencies)
include(MqaIdl)

if(MQA_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(simulation)
if(MQA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
