# Ground floor: the object catalogue (deploy/catalogue.yaml): categories, their shapes and
# sizes, and the contact proxies built from them. What perception is trained for and what a
# question may name, on a real robot as in the simulation.
mqa_cc_library(NAME mqa_object_geometry HDRS object_geometry.h DEPS Eigen3::Eigen)
mqa_cc_library(NAME mqa_contact_proxy SRCS contact_proxy.cc HDRS contact_proxy.h
  DEPS mqa_object_geometry)
mqa_cc_test(NAME contact_proxy_test SRCS test/contact_proxy_test.cc DEPS mqa_contact_proxy)
mqa_cc_library(NAME mqa_catalogue SRCS catalogue.cc HDRS catalogue.h
  DEPS mqa_contact_proxy mqa_random PRIVATE_DEPS yaml-cpp)
target_link_libraries(mqa_catalogue PRIVATE mqa_deploy_path)
mqa_cc_test(NAME catalogue_test SRCS test/catalogue_test.cc DEPS mqa_catalogue)
