#pragma once
// Where the shipped data files live: deploy/<name> under the repository. The
// environment wins (MQA_SOURCE_DIR), so an installed or moved tree can point
// elsewhere; otherwise the source tree this binary was built from, so tools
// work from any working directory.

#include <string>

namespace mqa {

// e.g. DeployPath("catalogue.yaml") -> "/path/to/mqa/deploy/catalogue.yaml".
std::string DeployPath(const std::string& name);

}  // namespace mqa
