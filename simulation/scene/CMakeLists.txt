# Owned by the scene work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_object_geometry HDRS object_geometry.h DEPS Eigen3::Eigen)
mqa_cc_library(NAME mqa_contact_proxy SRCS contact_proxy.cc HDRS contact_proxy.h
  DEPS mqa_object_geometry)
mqa_cc_test(NAME contact_proxy_test SRCS test/contact_proxy_test.cc DEPS mqa_contact_proxy)
mqa_cc_library(NAME mqa_scene_generator SRCS scene_generator.cc HDRS scene_generator.h
  DEPS mqa_catalogue)
mqa_cc_test(NAME scene_generator_test SRCS test/scene_generator_test.cc DEPS mqa_scene_generator)
