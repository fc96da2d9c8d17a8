# Ground floor: the UR5 model (URDF), kinematics and IK, joint trajectories and push planning:
# what the driver needs on a real robot as much as the simulation does.
mqa_cc_library(NAME mqa_arm_model SRCS arm_model.cc HDRS arm_model.h
  DEPS Eigen3::Eigen PRIVATE_DEPS mqa::urdfdom mqa_deploy_path)
mqa_cc_library(NAME mqa_kinematics SRCS kinematics.cc HDRS kinematics.h DEPS mqa_arm_model)
mqa_cc_library(NAME mqa_joint_trajectory SRCS joint_trajectory.cc HDRS joint_trajectory.h
  DEPS Eigen3::Eigen)
mqa_cc_library(NAME mqa_push_planner SRCS push_planner.cc HDRS push_planner.h
  DEPS mqa_kinematics mqa_joint_trajectory mqa_camera_model)

mqa_cc_test(NAME arm_model_test SRCS test/arm_model_test.cc DEPS mqa_arm_model mqa_random)
mqa_cc_test(NAME kinematics_test SRCS test/kinematics_test.cc DEPS mqa_kinematics mqa_random)
mqa_cc_test(NAME push_planner_test SRCS test/push_planner_test.cc DEPS mqa_push_planner)
