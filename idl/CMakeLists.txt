# IDL -> C++ with fastddsgen at build time, into the build tree (never committed).
# One target, mqa_idl, with every message type; include as
#   #include "sensor_msgs/msg/ImagePubSubTypes.h"

set(MQA_IDL_FILES
  builtin_interfaces/msg/Time.idl
  builtin_interfaces/msg/Duration.idl
  std_msgs/msg/Header.idl
  sensor_msgs/msg/RegionOfInterest.idl
  sensor_msgs/msg/Image.idl
  sensor_msgs/msg/CameraInfo.idl
  sensor_msgs/msg/JointState.idl
  mqa/msg/Question.idl
  mqa/msg/Answer.idl
  mqa/msg/PushAction.idl
  mqa/msg/ActionResult.idl
  mqa/msg/SceneGraph.idl
  mqa/msg/Detections.idl
  mqa/msg/EpisodeControl.idl
  mqa/msg/JointTrajectory.idl
  mqa/msg/ComponentHealth.idl
  mqa/msg/GroundTruth.idl
  mqa/msg/SimStatus.idl
  mqa/msg/BenchSample.idl
  mqa/msg/Observation.idl
  mqa/msg/Exploration.idl
)

set(gen_root ${CMAKE_BINARY_DIR}/generated/idl)
set(gen_srcs)
foreach(idl ${MQA_IDL_FILES})
  get_filename_component(dir ${idl} DIRECTORY)
  get_filename_component(stem ${idl} NAME_WE)
  string(MAKE_C_IDENTIFIER ${idl} scratch_name)
  set(out ${gen_root}/${dir})
  set(outputs ${out}/${stem}.h ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.h ${out}/${stem}PubSubTypes.cxx)
  # Depend on every IDL: includes are few and fastddsgen has no depfile output.
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${FASTDDSGEN} -DIDL_ROOT=${CMAKE_CURRENT_SOURCE_DIR}
            -DIDL_FILE=${CMAKE_CURRENT_SOURCE_DIR}/${idl} -DOUT_DIR=${out}
            -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${scratch_name}
            -P ${CMAKE_SOURCE_DIR}/cmake/FastddsgenOne.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl} ${CMAKE_SOURCE_DIR}/cmake/FastddsgenOne.cmake
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND gen_srcs ${out}/${stem}.cxx ${out}/${stem}PubSubTypes.cxx)
endforeach()

add_library(mqa_idl STATIC ${gen_srcs})
# Generated code is not ours: no warnings, and its headers are SYSTEM for users.
target_include_directories(mqa_idl SYSTEM PUBLIC ${gen_root})
target_link_libraries(mqa_idl PUBLIC fastcdr fastrtps)
set_target_properties(mqa_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
