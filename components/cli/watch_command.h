#pragma once
// `mqa watch --out DIR [--episode E] [--timeout S]`: a picture per step while the system
// runs. For every scene graph it receives, it draws the graph over the RGB frame of the same
// (episode, step) (components/common/scene_graph/graph_picture.h: boxes, ids, categories,
// above/below arrows) and writes DIR/<episode>_step<k>.png; when the push planned on that
// frame is heard (PushAction with step k + 1), the picture is redrawn with the push arrow.
// Runs until SIGINT/SIGTERM or --timeout; exit 0, 2 on bad usage.

#include <string>
#include <vector>

namespace mqa::cli {

int RunWatchCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
