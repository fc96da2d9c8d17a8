#pragma once
// `mqa sim push --seed N --difficulty easy|hard --x X --y Y --dir D --out DIR
//               [--stop] [--catalogue PATH] [--scale K]`
// Builds and settles the seeded scene, renders it, pushes at grid cell (X, Y) in direction D
// (0..7, 0 = +u of the image) with the UR5 push tool, re-settles and renders again. Writes
// into DIR: before.png and after.png (RGB, K times enlarged, default 3, with the push drawn
// as an arrow from the start to the end of the tool's stroke; a red cross at the cell when
// rejected) and push.json (command, accepted, reject_code, reason, moved ids, start/end
// points, timings). Exit codes (README): 0 pushed (or stopped), 1 rejected by the planner or a
// failure, 2 bad usage.

#include <string>
#include <vector>

namespace mqa::cli {

int RunPushCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
