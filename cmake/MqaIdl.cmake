# IDL -> C++ with fastddsgen at build time, into the build tree (generated code is never
# committed). In the style of cyclonedds-cxx's idlcxx_generate: a component with messages of
# its own calls
#
#   mqa_idl_library(NAME mqa_foo_idl ROOT ${CMAKE_CURRENT_SOURCE_DIR}/idl
#                   FILES foo/msg/Foo.idl [DEPS mqa_idl])
#
# and links mqa_foo_idl; its users include "foo/msg/FooPubSubTypes.h". FILES are relative to
# ROOT, which is also the include root of `#include "x/msg/Y.idl"` inside them (DEPS' roots
# are searched too, so a file may include the messages of mqa_idl).

# Each library's include root, for the IDL includes of the libraries that depend on it.
define_property(TARGET PROPERTY MQA_IDL_ROOT
  BRIEF_DOCS "IDL include root of an mqa_idl_library"
  FULL_DOCS "Folder its IDL files (and IDL files including them) name includes relative to.")

function(mqa_idl_library)
  cmake_parse_arguments(A "" "NAME;ROOT" "FILES;DEPS" ${ARGN})
  if(NOT A_NAME OR NOT A_ROOT OR NOT A_FILES)
    message(FATAL_ERROR "mqa_idl_library: NAME, ROOT and FILES are required")
  endif()
  string(REGEX REPLACE "^mqa_" "" gen_name ${A_NAME})
  set(gen_root ${CMAKE_BINARY_DIR}/generated/${gen_name})
  set(include_roots ${A_ROOT})
  set(idl_deps)
  foreach(dep ${A_DEPS})
    get_target_property(dep_root ${dep} MQA_IDL_ROOT)
    list(APPEND include_roots ${dep_root})
    file(GLOB_RECURSE dep_idls ${dep_root}/*.idl)
    list(APPEND idl_deps ${dep_idls})
  endforeach()
  # "|"-joined: a ";" list would be split into separate command arguments.
  string(REPLACE ";" "|" include_roots "${include_roots}")
  set(all_idls)
  foreach(idl ${A_FILES})
    list(APPEND all_idls ${A_ROOT}/${idl})
  endforeach()
  set(gen_srcs)
  foreach(idl ${A_FILES})
    get_filename_component(dir ${idl} DIRECTORY)
    get_filename_component(stem ${idl} NAME_WE)
    string(MAKE_C_IDENTIFIER ${A_NAME}_${idl} scratch_name)
    set(out ${gen_root}/${dir})
    set(outputs ${out}/${stem}.h ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.h
      ${out}/${stem}PubSubTypes.cxx)
    # Depend on every IDL it could include: fastddsgen writes no depfile.
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${FASTDDSGEN} "-DINCLUDE_ROOTS=${include_roots}"
              -DIDL_FILE=${A_ROOT}/${idl} -DOUT_DIR=${out}
              -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${scratch_name}
              -P ${MQA_FASTDDSGEN_ONE}
      DEPENDS ${all_idls} ${idl_deps} ${MQA_FASTDDSGEN_ONE}
      COMMENT "fastddsgen ${idl}"
      VERBATIM)
    list(APPEND gen_srcs ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.cxx)
  endforeach()
  add_library(${A_NAME} STATIC ${gen_srcs})
  # Generated code is not ours: no warnings, and its headers are SYSTEM for users.
  target_include_directories(${A_NAME} SYSTEM PUBLIC ${gen_root})
  target_link_libraries(${A_NAME} PUBLIC fastcdr fastrtps ${A_DEPS})
  set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON MQA_IDL_ROOT ${A_ROOT})
endfunction()

set(MQA_FASTDDSGEN_ONE ${CMAKE_CURRENT_LIST_DIR}/FastddsgenOne.cmake)
