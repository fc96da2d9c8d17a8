#include "components/cli/graph_command.h"

#include "components/cli/cli11_parse.h"

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <stdexcept>

#include "components/cli/mailbox.h"
#include "components/cli/wire_format.h"
#include "components/common/config/deploy_path.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/common/dds/subscriber.h"
#include "components/common/scene_graph/graph_picture.h"
#include "components/graph_store/core/graph_db.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::cli {
namespace {

// Writes `text` to `out` (stdout when empty).
void Emit(const std::string& text, const std::string& out) {
  if (out.empty()) {
    std::printf("%s\n", text.c_str());
    return;
  }
  std::ofstream f(out);
  if (!(f << text << "\n")) throw std::runtime_error("--out: cannot write '" + out + "'");
  std::fprintf(stderr, "written: %s\n", out.c_str());
}

struct PictureArgs {
  std::string rgb;
  std::vector<int> push;
  int scale = 3;
};

void WritePicture(const graph::SceneGraph& g, const PictureArgs& p, std::string out) {
  cv::Mat frame;
  if (!p.rgb.empty()) {
    frame = cv::imread(p.rgb, cv::IMREAD_COLOR);
    if (frame.empty()) throw std::invalid_argument("--rgb: cannot read '" + p.rgb + "'");
  }
  graph::PictureOptions o;
  o.scale = p.scale;
  if (!p.push.empty()) o.push = graph::PicturePush{p.push.at(0), p.push.at(1), p.push.at(2)};
  const cv::Mat img = graph::DrawGraphPicture(g, frame, o);
  if (out.empty())
    out =
        (g.episode_id.empty() ? "graph" : g.episode_id) + "_step" + std::to_string(g.step) + ".png";
  if (!cv::imwrite(out, img)) throw std::runtime_error("--out: cannot write '" + out + "'");
  std::fprintf(stderr, "written: %s (%d x %d)\n", out.c_str(), img.cols, img.rows);
}

std::string FormatUnixNs(int64_t ns) {
  const std::time_t t = static_cast<std::time_t>(ns / 1000000000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int ListEpisodes(const std::string& db_path) {
  const graph_store::GraphDb db(db_path, graph_store::GraphDb::Mode::kReadOnly);
  const auto episodes = db.ListEpisodes();
  std::printf("%-24s %6s %8s %6s  %s\n", "episode", "steps", "range", "nodes", "last written");
  for (const auto& e : episodes) {
    const std::string range = std::to_string(e.first_step) + ".." + std::to_string(e.last_step);
    std::printf("%-24s %6d %8s %6d  %s\n", e.episode_id.c_str(), e.steps, range.c_str(),
                e.node_count, FormatUnixNs(e.last_written_unix_ns).c_str());
  }
  std::printf("%zu episodes in %s\n", episodes.size(), db_path.c_str());
  return 0;
}

}  // namespace

std::string DefaultGraphDbPath() {
  std::string dir = "/tmp/mqa/graph_store", file = "graph.sqlite";
  try {
    const YAML::Node y = YAML::LoadFile(DeployPath("graph_store.yaml"))["graph_store"];
    if (y && y["data_dir"]) dir = y["data_dir"].as<std::string>();
    if (y && y["database_file"]) file = y["database_file"].as<std::string>();
  } catch (const std::exception&) {
    // The shipped defaults.
  }
  return (std::filesystem::path(dir) / file).string();
}

int RunGraphCommand(const std::vector<std::string>& args) {
  CLI::App app{"mqa graph: the scene graph, latest over DDS or from the graph store", "mqa graph"};
  app.require_subcommand(0, 1);
  std::string format = "json", out, db, episode;
  std::optional<int> step;
  double timeout_s = 5.0;
  PictureArgs pic;
  app.add_option("--format", format, "json | dot | png")
      ->check(CLI::IsMember({"json", "dot", "png"}));
  app.add_option("--out", out, "write to this file (png default: <episode>_step<K>.png)");
  app.add_option("--timeout", timeout_s, "DDS: seconds to wait for a graph")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--db", db, "the graph store's SQLite file (read-only)");
  app.add_option("--episode", episode, "a stored episode");
  app.add_option("--step", step, "a stored step of --episode (default: its last)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rgb", pic.rgb, "png: the frame to draw on (else a blank canvas)");
  app.add_option("--push", pic.push, "png: a push arrow GX GY DIR")->expected(3);
  app.add_option("--scale", pic.scale, "png: output pixels per image pixel")
      ->check(CLI::Range(1, 8));
  CLI::App* episodes = app.add_subcommand("episodes", "the stored episodes");
  std::string episodes_db;
  episodes->add_option("--db", episodes_db, "the graph store's SQLite file (read-only)");

  // Extras are reported as `unknown option '--x'` (the wording of the other commands).
  app.allow_extras();
  episodes->allow_extras();
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  for (const CLI::App* a : std::vector<const CLI::App*>{&app, episodes}) {
    const std::vector<std::string> extra = a->remaining();
    if (extra.empty()) continue;
    const bool option = extra.front().rfind("-", 0) == 0;
    std::fprintf(stderr, "mqa graph: %s '%s' (see mqa graph --help)\n",
                 option ? "unknown option" : "unexpected argument", extra.front().c_str());
    return 2;
  }
  try {
    if (episodes->parsed()) {
      if (episodes_db.empty()) episodes_db = db;
      return ListEpisodes(episodes_db.empty() ? DefaultGraphDbPath() : episodes_db);
    }
    if (step && episode.empty()) throw std::invalid_argument("--step: needs --episode");

    if (!db.empty() || !episode.empty()) {
      const std::string path = db.empty() ? DefaultGraphDbPath() : db;
      const graph_store::GraphDb store(path, graph_store::GraphDb::Mode::kReadOnly);
      const std::optional<graph::SceneGraph> g = episode.empty() ? store.LoadLatest()
                                                 : step          ? store.LoadStep(episode, *step)
                                                                 : store.LoadLatest(episode);
      if (!g) {
        std::fprintf(
            stderr, "mqa graph: %s: no %s\n", path.c_str(),
            episode.empty() ? "step stored"
            : step ? ("step " + std::to_string(*step) + " of episode '" + episode + "'").c_str()
                   : ("episode '" + episode + "'").c_str());
        return 3;
      }
      if (format == "png") {
        WritePicture(*g, pic, out);
      } else {
        Emit(format == "json" ? graph::ToJson(*g, 2) : graph::ToDot(*g), out);
      }
      return 0;
    }

    // Latest over DDS.
    Mailbox<mqa::msg::SceneGraph> mailbox;
    dds::ParticipantOptions o;
    o.name = "mqa-graph";
    dds::Participant participant(o);
    // Transient local: the latest graph arrives as soon as we match the store.
    dds::Subscriber<mqa::msg::SceneGraphPubSubType> sub(
        participant, dds::topics::kSceneGraph,
        [&](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) { mailbox.Put(g); });
    const std::optional<mqa::msg::SceneGraph> graph = mailbox.WaitFor(timeout_s);
    if (!graph) {
      std::fprintf(stderr, "mqa graph: no scene graph on %s within %.1f s (%d publishers)\n",
                   std::string(dds::topics::kSceneGraph).c_str(), timeout_s,
                   sub.matched_publishers());
      return 3;
    }
    if (format == "png") {
      WritePicture(dds::FromWire(*graph), pic, out);
    } else {
      Emit(format == "json" ? SceneGraphToJson(*graph) : SceneGraphToDot(*graph), out);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa graph: %s\n", e.what());
    return 2;
  }
}

}  // namespace mqa::cli
