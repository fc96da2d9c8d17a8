#include "components/common/config/deploy_path.h"

#include <cstdlib>

namespace mqa {

std::string SourcePath(const std::string& relative) {
  if (const char* source = std::getenv("MQA_SOURCE_DIR"); source != nullptr && *source != '\0') {
    return std::string(source) + "/" + relative;
  }
  return std::string(MQA_DEFAULT_SOURCE_DIR) + "/" + relative;
}

std::string DeployPath(const std::string& name) { return SourcePath("deploy/" + name); }

}  // namespace mqa
