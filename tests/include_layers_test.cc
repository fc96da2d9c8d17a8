// The layer rule of CONTRIBUTING.md ("Layers"), checked on every #include of every tracked
// .h/.cc under components/, simulation/ and tests/. A failure names the file, the line, the
// include and the rule it breaks.
//
//   ground     components/common/{demand.h,random,config,plot,setup,stats,geometry,camera,
//              robot,catalogue,questions,scene_graph,log,torch}: ground floor only; no DDS,
//              no simulation.
//   simulation simulation/<folder>: the ground floor and the simulation folders before it in
//              kSimulationOrder (tests beside them: any simulation folder).
//   core       components/<c>/{core,learned,backends}: the ground floor and the cores of the
//              same component; simulation/ only in components/sim, in a learned/ trainer
//              (it reads simulated datasets) and in tests.
//   dds        components/common/{dds,node}: the ground floor, generated IDL, Fast DDS.
//   node       components/<c>/*: the ground floor, dds, its own component; simulation/ only in
//              components/sim.
//   eval       components/eval: the ground floor, simulation, every component's cores.
//   launch     components/launch: the ground floor and dds.
//   cli        components/cli: anything but tests/.
//   tests      tests/: anything.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kGroundFolders = {
    "demand.h", "random", "config",    "plot",      "setup",       "stats", "geometry",
    "camera",   "robot",  "catalogue", "questions", "scene_graph", "log",   "torch"};
// Lower folders first; a folder may include the ones before it.
const std::vector<std::string> kSimulationOrder = {"scene",        "physics", "render",
                                                   "ground_truth", "world",   "robot",
                                                   "questions",    "oracle",  "dataset"};
const std::vector<std::string> kCoreFolders = {"core", "learned", "backends"};
// Generated IDL and Fast DDS: only the DDS layer, nodes and the top may include these.
const std::vector<std::string> kDdsPrefixes = {"fastdds/",           "fastrtps/",    "fastcdr/",
                                               "mqa/msg/",           "sensor_msgs/", "std_msgs/",
                                               "builtin_interfaces/"};

enum class Kind { kGround, kSimulation, kCore, kDds, kNode, kEval, kLaunch, kCli, kTests, kOther };

struct Unit {
  Kind kind = Kind::kOther;
  std::string component;  // components/<c> for kCore and kNode
  std::string folder;     // simulation/<folder>; core sub-folder
  bool test = false;      // under a test/ folder (or a test source in tests/)
};

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '/');) parts.push_back(p);
  return parts;
}

Unit Classify(const std::string& path) {
  const std::vector<std::string> p = Split(path);
  Unit u;
  u.test = Has(p, "test");
  if (p.empty()) return u;
  if (p[0] == "tests") {
    u.kind = Kind::kTests;
  } else if (p[0] == "simulation" && p.size() >= 3) {
    u.kind = Kind::kSimulation;
    u.folder = p[1];
  } else if (p[0] == "components" && p.size() >= 3) {
    const std::string& c = p[1];
    if (c == "common") {
      if (p[2] == "dds" || p[2] == "node") {
        u.kind = Kind::kDds;
      } else if (Has(kGroundFolders, p[2])) {
        u.kind = Kind::kGround;
      }
    } else if (c == "eval") {
      u.kind = Kind::kEval;
    } else if (c == "cli") {
      u.kind = Kind::kCli;
    } else if (c == "launch") {
      u.kind = Kind::kLaunch;
    } else if (p.size() >= 4 && Has(kCoreFolders, p[2])) {
      u.kind = Kind::kCore;
      u.component = c;
      u.folder = p[2];
    } else {
      u.kind = Kind::kNode;
      u.component = c;
    }
  }
  return u;
}

bool IsDdsHeader(const std::string& include) {
  for (const std::string& prefix : kDdsPrefixes) {
    if (include.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

int SimulationRank(const std::string& folder) {
  const auto it = std::find(kSimulationOrder.begin(), kSimulationOrder.end(), folder);
  return it == kSimulationOrder.end() ? -1 : static_cast<int>(it - kSimulationOrder.begin());
}

// Empty when `from` may include `include`; else the rule it breaks.
std::string Check(const Unit& from, const std::string& include) {
  const bool dds = IsDdsHeader(include);
  const bool ours = include.rfind("components/", 0) == 0 || include.rfind("simulation/", 0) == 0 ||
                    include.rfind("tests/", 0) == 0;
  if (!dds && !ours) return "";  // the standard library, Eigen, OpenCV, torch, ...
  const Unit to = dds ? Unit{Kind::kDds, "", "", false} : Classify(include);
  if (!dds && to.kind == Kind::kOther) return "includes a path outside every layer";
  switch (from.kind) {
    case Kind::kGround:
      if (to.kind == Kind::kGround) return "";
      return "the ground floor includes only the ground floor (no DDS, no simulation)";
    case Kind::kSimulation:
      if (to.kind == Kind::kGround) return "";
      if (to.kind == Kind::kSimulation) {
        if (from.test) return "";
        const int a = SimulationRank(from.folder), b = SimulationRank(to.folder);
        if (a < 0 || b < 0) return "simulation folder missing from kSimulationOrder";
        if (b <= a) return "";
        return "simulation/" + from.folder + " may not include simulation/" + to.folder +
               ", which comes after it";
      }
      return "simulation/ includes only the ground floor and simulation/";
    case Kind::kCore:
      if (to.kind == Kind::kGround) return "";
      if (to.kind == Kind::kCore && to.component == from.component) return "";
      if (to.kind == Kind::kSimulation &&
          (from.component == "sim" || from.folder == "learned" || from.test)) {
        return "";
      }
      if (to.kind == Kind::kSimulation) {
        return "a component core reads no simulation (only components/sim, learned/ trainers "
               "and tests do)";
      }
      if (to.kind == Kind::kCore) return "a core includes no other component's core";
      return "a core includes only the ground floor and its own component's cores (no DDS)";
    case Kind::kDds:
      if (to.kind == Kind::kGround || to.kind == Kind::kDds) return "";
      return "the DDS layer includes only the ground floor, IDL and Fast DDS";
    case Kind::kNode:
      if (to.kind == Kind::kGround || to.kind == Kind::kDds) return "";
      if ((to.kind == Kind::kCore || to.kind == Kind::kNode) && to.component == from.component) {
        return "";
      }
      if (to.kind == Kind::kSimulation && from.component == "sim") return "";
      return "a node includes the ground floor, the DDS layer and its own component only";
    case Kind::kEval:
      if (to.kind == Kind::kGround || to.kind == Kind::kSimulation || to.kind == Kind::kCore ||
          to.kind == Kind::kEval) {
        return "";
      }
      return "the evaluation runs cores in one process: no DDS, no nodes, no front-ends";
    case Kind::kLaunch:
      if (to.kind == Kind::kGround || to.kind == Kind::kDds || to.kind == Kind::kLaunch) return "";
      return "the launcher includes only the ground floor and the DDS layer";
    case Kind::kCli:
      if (to.kind == Kind::kTests && !from.test) return "components/cli includes no tests/";
      return "";
    case Kind::kTests:
      return "";
    case Kind::kOther:
      return "file outside every layer";
  }
  return "";
}

struct Violation {
  std::string where;  // file:line
  std::string include;
  std::string rule;
};

std::vector<std::string> SourceFiles(const fs::path& root) {
  std::vector<std::string> files;
  for (const char* top : {"components", "simulation", "tests"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / top)) {
      const std::string ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
      files.push_back(fs::relative(e.path(), root).generic_string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<Violation> FindViolations(const fs::path& root, const std::string& file) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*["<]([^">]+)[">])");
  std::vector<Violation> out;
  std::ifstream in(root / file);
  const Unit from = Classify(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (!std::regex_search(line, m, kInclude)) continue;
    const std::string rule = Check(from, m[1]);
    if (!rule.empty()) out.push_back({file + ":" + std::to_string(n), m[1], rule});
  }
  return out;
}

fs::path SourceRoot() {
  const char* dir = std::getenv("MQA_SOURCE_DIR");
  return dir != nullptr ? fs::path(dir) : fs::current_path();
}

TEST(IncludeLayersTest, EveryIncludePointsDownOrWithinItsLayer) {
  const fs::path root = SourceRoot();
  ASSERT_TRUE(fs::exists(root / "components")) << "MQA_SOURCE_DIR is not the source tree";
  const std::vector<std::string> files = SourceFiles(root);
  ASSERT_GT(files.size(), 100u);
  std::vector<Violation> all;
  for (const std::string& f : files) {
    for (Violation& v : FindViolations(root, f)) all.push_back(std::move(v));
  }
  std::string report;
  for (const Violation& v : all)
    report += v.where + ": #include \"" + v.include + "\": " + v.rule + "\n";
  EXPECT_TRUE(all.empty()) << all.size() << " include(s) against the layer rule:\n" << report;
}

TEST(IncludeLayersTest, EveryFileBelongsToALayer) {
  for (const std::string& f : SourceFiles(SourceRoot())) {
    EXPECT_NE(Classify(f).kind, Kind::kOther) << f << " is in no layer (CONTRIBUTING.md, Layers)";
  }
}

// The rule itself, on the upward and sideways includes the house issue found (each of these
// was in the tree before the layers were drawn) and on includes that are allowed.
TEST(IncludeLayersTest, RefusesTheIncludesThatOnceRanUpwardOrSideways) {
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"simulation/robot/push_command.cc", "components/cli/cli_args.h"},
      {"components/common/dds/trajectory_wire.h", "simulation/robot/joint_trajectory.h"},
      {"simulation/world/bench_sim_command.cc", "simulation/robot/push_bench.h"},
      {"simulation/render/snapshot_command.cc", "simulation/world/world.h"},
      {"simulation/render/renderer.h", "simulation/ground_truth/ground_truth.h"},
      {"simulation/scene/scene_generator.h", "simulation/dataset/dataset_format.h"},
      {"components/sim/core/sim_core.h", "components/ur_driver/core/ur_driver_core.h"},
      {"components/qa/core/question_vocabulary.cc", "simulation/catalogue/catalogue.h"},
      {"components/perception/core/detector.h", "mqa/msg/Detections.h"},
      {"components/common/scene_graph/scene_graph.h", "components/common/dds/participant.h"},
      {"components/common/robot/push_planner.h", "simulation/render/renderer.h"},
      {"components/planner/planner_node.cc", "components/perception/perception_node.h"},
      {"components/eval/qa_eval.cc", "components/common/dds/participant.h"},
      {"components/launch/launcher.cc", "components/cli/cli11_parse.h"},
  };
  for (const auto& [from, include] : refused) {
    EXPECT_NE(Check(Classify(from), include), "") << from << " -> " << include;
  }
  const std::vector<std::pair<std::string, std::string>> allowed = {
      {"simulation/world/world.h", "simulation/physics/physics_world.h"},
      {"simulation/world/world.h", "components/common/catalogue/catalogue.h"},
      {"components/ur_driver/core/ur_driver_core.h", "components/common/robot/push_planner.h"},
      {"components/ur_driver/ur_driver_node.cc", "mqa/msg/PushAction.h"},
      {"components/sim/core/sim_core.h", "simulation/world/world.h"},
      {"components/perception/learned/frame_dataset.cc", "simulation/dataset/dataset_format.h"},
      {"components/eval/qa_eval.cc", "components/planner/core/graph_planner.h"},
      {"components/cli/main.cc", "components/cli/launch_command.h"},
      {"components/common/dds/trajectory_wire.h", "components/common/robot/joint_trajectory.h"},
  };
  for (const auto& [from, include] : allowed) {
    EXPECT_EQ(Check(Classify(from), include), "") << from << " -> " << include;
  }
}

}  // namespace
