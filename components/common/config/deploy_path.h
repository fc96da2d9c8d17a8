#pragma once
// Where the shipped data files live: under the repository (deploy/, simulation/models/). The
// environment wins (MQA_SOURCE_DIR), so an installed or moved tree (a container image) can
// point elsewhere; otherwise the source tree this binary was built from, so tools work from
// any working directory.

#include <string>

namespace mqa {

// e.g. SourcePath("simulation/models/ur5.urdf") -> "/path/to/mqa/simulation/models/ur5.urdf".
std::string SourcePath(const std::string& relative);
// e.g. DeployPath("catalogue.yaml") -> "/path/to/mqa/deploy/catalogue.yaml".
std::string DeployPath(const std::string& name);

}  // namespace mqa
