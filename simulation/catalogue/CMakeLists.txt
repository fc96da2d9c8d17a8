# Owned by the catalogue work; see CONTRIBUTING.md.
mqa_cc_library(NAME mqa_catalogue SRCS catalogue.cc HDRS catalogue.h
  DEPS mqa_contact_proxy mqa_random PRIVATE_DEPS yaml-cpp)
target_link_libraries(mqa_catalogue PRIVATE mqa_deploy_path)
mqa_cc_test(NAME catalogue_test SRCS test/catalogue_test.cc DEPS mqa_catalogue)
