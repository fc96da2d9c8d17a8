# The system's messages: one target, mqa_idl (cmake/MqaIdl.cmake, generated into the build
# tree, never committed); include as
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

mqa_idl_library(NAME mqa_idl ROOT ${CMAKE_CURRENT_SOURCE_DIR} FILES ${MQA_IDL_FILES})
