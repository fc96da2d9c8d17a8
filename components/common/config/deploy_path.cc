#include "components/common/config/deploy_path.h"

#include <cstdlib>

namespace mqa {

std::string DeployPath(const std::string& name) {
  if (const char* source = std::getenv("MQA_SOURCE_DIR"); source != nullptr && *source != '\0') {
    return std::string(source) + "/deploy/" + name;
  }
  return std::string(MQA_DEFAULT_SOURCE_DIR) + "/deploy/" + name;
}

}  // namespace mqa
