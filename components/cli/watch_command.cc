#include "components/cli/watch_command.h"

#include "components/cli/cli11_parse.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "components/common/dds/publisher.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/signals.h"
#include "components/common/scene_graph/graph_picture.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::cli {
namespace {

using StepKey = std::pair<std::string, uint32_t>;  // (episode, step)

// What has been heard of one step.
struct StepRecord {
  std::optional<cv::Mat> bgr;              // the frame
  std::optional<graph::SceneGraph> graph;  // its graph
  std::optional<graph::PicturePush> push;  // the push planned on it
};

}  // namespace

int RunWatchCommand(const std::vector<std::string>& args) {
  CLI::App app{"a picture per step (graph over the frame, with the push) while the system runs",
               "mqa watch"};
  std::string out, episode;
  double timeout_s = 0;
  app.add_option("--out", out, "folder for the pictures")->required();
  app.add_option("--episode", episode, "only this episode (default: every one)");
  app.add_option("--timeout", timeout_s, "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 86400.0));
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  std::filesystem::create_directories(out);
  BlockTerminationSignals();  // before DDS starts its threads

  std::mutex mutex;
  std::map<StepKey, StepRecord> steps;
  // Draws and writes one step when its graph is known (on a blank canvas until the frame is).
  const auto write = [&](const StepKey& key) {
    const StepRecord& r = steps[key];
    if (!r.graph) return;
    graph::PictureOptions o;
    o.push = r.push;
    const cv::Mat picture = graph::DrawGraphPicture(*r.graph, r.bgr ? *r.bgr : cv::Mat(), o);
    const std::string path = out + "/" + key.first + "_step" + std::to_string(key.second) + ".png";
    cv::imwrite(path, picture);
    std::fprintf(stderr, "mqa watch: %s (%zu nodes, %zu edges%s)\n", path.c_str(),
                 r.graph->nodes.size(), r.graph->edges.size(), r.push ? ", push" : "");
  };
  const auto wanted = [&](const std::string& e) { return episode.empty() || e == episode; };

  dds::Participant participant(dds::ParticipantOptions::Named("mqa-watch"));
  dds::Subscriber<mqa::msg::ObservationPubSubType> observation_sub(
      participant, dds::topics::kObservation,
      [&](const mqa::msg::Observation& o, const dds::ReceiveInfo&) {
        if (!wanted(o.episode_id()) || o.color().encoding() != "rgb8") return;
        const auto& c = o.color();
        if (c.data().size() < static_cast<size_t>(c.step()) * c.height()) return;
        cv::Mat rgb(static_cast<int>(c.height()), static_cast<int>(c.width()), CV_8UC3,
                    const_cast<uint8_t*>(c.data().data()), c.step());
        cv::Mat bgr;
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        std::lock_guard<std::mutex> lock(mutex);
        const StepKey key{o.episode_id(), o.step()};
        steps[key].bgr = bgr;
        write(key);
      });
  dds::Subscriber<mqa::msg::SceneGraphPubSubType> graph_sub(
      participant, dds::topics::kSceneGraph,
      [&](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) {
        if (!wanted(g.episode_id())) return;
        graph::SceneGraph core = dds::FromWire(g);
        std::lock_guard<std::mutex> lock(mutex);
        const StepKey key{g.episode_id(), g.step()};
        steps[key].graph = std::move(core);
        write(key);
      });
  dds::Subscriber<mqa::msg::PushActionPubSubType> push_sub(
      participant, dds::topics::kPushAction,
      [&](const mqa::msg::PushAction& a, const dds::ReceiveInfo&) {
        if (a.stop() || a.step() == 0 || !wanted(a.episode_id())) return;
        std::lock_guard<std::mutex> lock(mutex);
        // A push for step k + 1 is planned on frame k; an empty episode means the current one.
        std::string e = a.episode_id();
        if (e.empty() && !steps.empty()) e = steps.rbegin()->first.first;
        const StepKey key{e, a.step() - 1};
        steps[key].push = graph::PicturePush{a.grid_x(), a.grid_y(), a.direction()};
        write(key);
      });
  std::fprintf(stderr, "mqa watch: writing to %s; SIGINT stops\n", out.c_str());
  WaitForTerminationSignal(timeout_s > 0 ? timeout_s : -1.0);
  std::lock_guard<std::mutex> lock(mutex);
  int pictures = 0;
  for (const auto& [key, r] : steps) pictures += r.graph.has_value();
  std::printf("%d pictures in %s\n", pictures, out.c_str());
  return 0;
}

}  // namespace mqa::cli
