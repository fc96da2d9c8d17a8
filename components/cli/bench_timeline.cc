#include "components/cli/bench_timeline.h"

#include <algorithm>

namespace mqa::cli {

std::map<std::string, double> AttributeGaps(int64_t start_ns, std::vector<TimelineEvent> events) {
  std::erase_if(events, [&](const TimelineEvent& e) { return e.t_ns < start_ns; });
  std::stable_sort(events.begin(), events.end(),
                   [](const TimelineEvent& a, const TimelineEvent& b) { return a.t_ns < b.t_ns; });
  std::map<std::string, double> out;
  int64_t last = start_ns;
  for (const TimelineEvent& e : events) {
    out[e.stage] += static_cast<double>(e.t_ns - last) * 1e-9;
    last = e.t_ns;
  }
  return out;
}

std::string StageOfTopic(const std::string& topic) {
  static const std::map<std::string, std::string> kStages = {
      {"rt/mqa/exploration/request", "qa"},
      {"rt/mqa/answer", "qa"},
      {"rt/mqa/exploration/status", "planner"},
      {"rt/mqa/push_action", "planner"},
      {"rt/mqa/joint_trajectory", "driver"},
      {"rt/mqa/action_result", "driver"},
      {"rt/mqa/observation", "sim (push, settle, render)"},
      {"rt/mqa/detections", "perception"},
      {"rt/mqa/scene_graph", "graph store"}};
  const auto it = kStages.find(topic);
  return it == kStages.end() ? "" : it->second;
}

}  // namespace mqa::cli
