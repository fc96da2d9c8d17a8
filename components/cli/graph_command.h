#pragma once
// `mqa graph`: the scene graph, live or from the graph store's history.
//   mqa graph [--format json|dot|png] [--timeout S] [--out FILE]
//       the latest graph over DDS (rt/mqa/scene_graph, transient local); json and dot as
//       printed by the wire codec (components/cli/wire_format.h).
//   mqa graph [--db FILE] --episode E [--step K] [--format json|dot|png] [--out FILE]
//       one stored step (default: the episode's highest) read from the SQLite store,
//       read-only (never blocks the graph store's writer); `--db FILE` without --episode:
//       the step written last. json is graph::ToJson (versioned; SceneGraphFromJson reads it
//       back to the same graph), dot graph::ToDot.
//   mqa graph episodes [--db FILE]
//       the stored episodes: steps, first..last step, nodes at the last step.
// --format png draws the graph (components/common/scene_graph/graph_picture.h) over the frame
// given by --rgb FILE (the store keeps no images) or a blank canvas; --push GX GY DIR adds the
// push arrow; --scale N (1..8, default 3). PNG goes to --out (default <episode>_step<K>.png).
// The default database is the graph store's: <data_dir>/<database_file> of
// deploy/graph_store.yaml (/tmp/mqa/graph_store/graph.sqlite).
// Exit 0 on success, 2 on bad usage or an unreadable store, 3 when there is no such graph
// (nothing over DDS in time, an unknown episode or step).

#include <string>
#include <vector>

namespace mqa::cli {

int RunGraphCommand(const std::vector<std::string>& args);

// <data_dir>/<database_file> of deploy/graph_store.yaml (its defaults when unreadable).
std::string DefaultGraphDbPath();

}  // namespace mqa::cli
