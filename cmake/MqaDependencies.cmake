# Third-party dependencies, all from Debian 12 packages (deploy/install-deps.sh).

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
# spdlog 1.10 (Debian libspdlog-dev: a compiled library on Debian's fmt 9): the one log format
# of every component (components/common/log). Link `mqa::spdlog`.
find_package(spdlog 1.10 REQUIRED)
add_library(mqa_spdlog INTERFACE)
target_link_libraries(mqa_spdlog INTERFACE spdlog::spdlog)
add_library(mqa::spdlog ALIAS mqa_spdlog)
# OpenCV: only the core/imgproc/imgcodecs -dev packages are installed (the
# libopencv-dev meta package drags in VTK and Qt), and they ship no CMake config.
find_path(MQA_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(mqa_opencv INTERFACE)
foreach(module core imgproc imgcodecs)
  find_library(MQA_OPENCV_${module} opencv_${module} REQUIRED)
  target_link_libraries(mqa_opencv INTERFACE ${MQA_OPENCV_${module}})
endforeach()
target_include_directories(mqa_opencv SYSTEM INTERFACE ${MQA_OPENCV_INCLUDE_DIR})
add_library(mqa::opencv ALIAS mqa_opencv)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
if(MQA_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
find_package(benchmark REQUIRED)

find_program(FASTDDSGEN fastddsgen REQUIRED)

# --- Simbody -----------------------------------------------------------------
# Debian's Simbody 3.7 is built WITHOUT NDEBUG, and the layout of inline classes
# such as SimTK::CacheEntryInfo depends on it: client code compiled with -DNDEBUG
# crashes inside realizeTopology(). Every target that includes a Simbody header
# must therefore be compiled without NDEBUG. This is the one place that does it:
# link `mqa::simbody` (PUBLIC where a header of yours includes Simbody) and the
# -UNDEBUG flag propagates. EIGEN_NO_DEBUG keeps Eigen's asserts out of the
# optimised hot loops that -UNDEBUG would otherwise turn back on.
# tests/simbody_ndebug_test.cc checks that an optimised build runs a small system.
find_package(Simbody REQUIRED)
add_library(mqa_simbody INTERFACE)
target_link_libraries(mqa_simbody INTERFACE ${Simbody_LIBRARIES})
target_include_directories(mqa_simbody SYSTEM INTERFACE ${Simbody_INCLUDE_DIR})
target_compile_options(mqa_simbody INTERFACE -UNDEBUG)
target_compile_definitions(mqa_simbody INTERFACE EIGEN_NO_DEBUG)
add_library(mqa::simbody ALIAS mqa_simbody)

# --- urdfdom -----------------------------------------------------------------
find_package(urdfdom REQUIRED)
add_library(mqa_urdfdom INTERFACE)
target_link_libraries(mqa_urdfdom INTERFACE ${urdfdom_LIBRARIES})
target_include_directories(mqa_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
add_library(mqa::urdfdom ALIAS mqa_urdfdom)

# --- OSMesa (offscreen OpenGL on llvmpipe) -------------------------------------
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(mqa::osmesa ALIAS PkgConfig::OSMESA)

# Simbody 3.7's headers are not C++20-clean: comparisons of its unique index
# types (e.g. ContactGeometryTypeId) become ambiguous with C++20's reversed
# operator candidates, which is a hard error. Source files that include a
# Simbody header are therefore compiled as C++17; name them here:
#   mqa_simbody_sources(physics_world.cc)
# Keep Simbody out of headers where you can, so the rest stays C++20.
function(mqa_simbody_sources)
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    PROPERTIES COMPILE_OPTIONS "-std=c++17")
endfunction()

# --- libtorch (Debian libtorch-dev 1.13, CPU only) ------------------------------
# The learned models (perception's segmenter, the planner's sequence learner).
# torch/torch.h costs ~20 s and ~1.3 GB per translation unit: link `mqa::torch`
# only from the few source files that hold a model, never from a header that
# other libraries include. Every binary sets its thread count explicitly
# (torch::set_num_threads) before running a model.
find_package(Torch REQUIRED)
add_library(mqa_torch INTERFACE)
target_link_libraries(mqa_torch INTERFACE ${TORCH_LIBRARIES})
target_include_directories(mqa_torch SYSTEM INTERFACE ${TORCH_INCLUDE_DIRS})
add_library(mqa::torch ALIAS mqa_torch)
