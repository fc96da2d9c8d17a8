# Owned by the physics work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_sphere_contact SRCS sphere_contact.cc HDRS sphere_contact.h
  DEPS mqa_object_geometry)
mqa_cc_test(NAME sphere_contact_test SRCS test/sphere_contact_test.cc DEPS mqa_sphere_contact)
mqa_cc_library(NAME mqa_physics_world SRCS physics_world.cc HDRS physics_world.h
  DEPS mqa_sphere_contact mqa_joint_trajectory PRIVATE_DEPS mqa::simbody)
mqa_cc_test(NAME physics_world_test SRCS test/physics_world_test.cc
  DEPS mqa_physics_world mqa_contact_proxy)
# Simbody 3.7's headers are not valid C++20 for g++ 12 (ambiguous reversed operator==).
set_source_files_properties(physics_world.cc PROPERTIES COMPILE_OPTIONS "-std=c++17")
