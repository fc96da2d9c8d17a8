#include "components/cli/wire_format.h"

#include <algorithm>
#include <cstring>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace mqa::cli {

namespace {

std::string Stamp(const builtin_interfaces::msg::Time& t) {
  std::ostringstream s;
  s << t.sec() << "." << std::setw(9) << std::setfill('0') << t.nanosec();
  return s.str();
}

template <class Seq>
std::string List(const Seq& values, size_t max_items = 12) {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < values.size() && i < max_items; ++i) s << (i ? ", " : "") << values[i];
  if (values.size() > max_items) s << ", ... (" << values.size() << " in all)";
  s << "]";
  return s.str();
}

}  // namespace

std::string Format(const sensor_msgs::msg::Image& m) {
  std::ostringstream s;
  s << "Image stamp=" << Stamp(m.header().stamp()) << " frame=" << m.header().frame_id() << " "
    << m.width() << "x" << m.height() << " " << m.encoding() << " step=" << m.step() << " "
    << m.data().size() << " bytes";
  // Summarise the pixels: min/max/mean of the channel values.
  if (m.encoding() == "32FC1" && m.data().size() >= 4) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    double sum = 0;
    size_t n = m.data().size() / 4, finite = 0;
    for (size_t i = 0; i < n; ++i) {
      float v;
      std::memcpy(&v, m.data().data() + 4 * i, 4);
      if (!(v == v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
      ++finite;
    }
    if (finite > 0) s << " depth[min=" << lo << " max=" << hi << " mean=" << sum / finite << "]";
  } else if (!m.data().empty()) {
    double sum = 0;
    for (uint8_t b : m.data()) sum += b;
    s << " mean byte=" << std::fixed << std::setprecision(1) << sum / m.data().size();
  }
  return s.str();
}

std::string Format(const sensor_msgs::msg::CameraInfo& m) {
  std::ostringstream s;
  s << "CameraInfo " << m.width() << "x" << m.height() << " model=" << m.distortion_model()
    << " fx=" << m.k()[0] << " fy=" << m.k()[4] << " cx=" << m.k()[2] << " cy=" << m.k()[5];
  return s.str();
}

std::string Format(const sensor_msgs::msg::JointState& m) {
  std::ostringstream s;
  s << "JointState stamp=" << Stamp(m.header().stamp()) << " names=" << List(m.name())
    << " position=" << List(m.position());
  return s.str();
}

std::string Format(const mqa::msg::Question& m) {
  return "Question id=" + m.question_id() + " episode=" + m.episode_id() +
         " max_steps=" + std::to_string(m.max_steps()) + " text=\"" + m.text() + "\"";
}

std::string Format(const mqa::msg::Answer& m) {
  std::ostringstream s;
  s << "Answer id=" << m.question_id() << " episode=" << m.episode_id();
  if (m.status() == mqa::msg::ANSWER_STATUS_OK) {
    s << " type=" << m.question_type() << " program=" << m.program() << " answer=\""
      << m.answer_text() << "\" steps=" << m.steps_used() << " graph_step=" << m.graph_step()
      << " evidence=" << List(m.evidence_object_ids());
    if (m.exist_checked()) {
      s << " bfs=" << (m.exist_by_bfs() ? "yes" : "no")
        << " lookup=" << (m.exist_by_lookup() ? "yes" : "no") << " key_node=" << m.key_node_id();
    }
    if (!m.note().empty()) s << " note=\"" << m.note() << "\"";
  } else {
    s << " ERROR: " << m.error_message();
  }
  return s.str();
}

std::string Format(const mqa::msg::PushAction& m) {
  std::ostringstream s;
  s << "PushAction episode=" << m.episode_id() << " step=" << m.step() << " id=" << m.action_id();
  if (m.stop()) {
    s << " STOP";
  } else {
    s << " cell=(" << m.grid_x() << "," << m.grid_y() << ") dir=" << m.direction();
  }
  return s.str();
}

std::string Format(const mqa::msg::ActionResult& m) {
  std::ostringstream s;
  s << "ActionResult id=" << m.action_id() << " step=" << m.step() << " "
    << (m.accepted() ? "accepted" : "REJECTED (" + m.reason() + ")")
    << " moved=" << List(m.objects_moved());
  return s.str();
}

std::string RelationName(uint8_t relation) {
  switch (relation) {
    case mqa::msg::RELATION_ABOVE:
      return "above";
    case mqa::msg::RELATION_BELOW:
      return "below";
    case mqa::msg::RELATION_NEARBY:
      return "nearby";
  }
  return "unknown(" + std::to_string(relation) + ")";
}

std::string Format(const mqa::msg::SceneGraph& m) {
  std::ostringstream s;
  s << "SceneGraph episode=" << m.episode_id() << " step=" << m.step()
    << " nodes=" << m.nodes().size() << " edges=" << m.edges().size();
  for (const auto& n : m.nodes()) {
    s << "\n  node " << n.id() << " " << n.category() << " score=" << n.score()
      << " visible=" << n.visible_fraction();
  }
  for (const auto& e : m.edges()) {
    s << "\n  edge " << e.src() << " " << RelationName(e.relation()) << " " << e.dst();
  }
  return s.str();
}

std::string Format(const mqa::msg::Detections& m) {
  std::ostringstream s;
  s << "Detections episode=" << m.episode_id() << " step=" << m.step()
    << " count=" << m.detections().size();
  for (const auto& d : m.detections()) {
    s << "\n  " << d.id() << " " << d.category() << " score=" << d.score() << " bbox=("
      << d.bbox().x() << "," << d.bbox().y() << "," << d.bbox().width() << "," << d.bbox().height()
      << ")";
  }
  return s.str();
}

std::string Format(const mqa::msg::EpisodeControl& m) {
  return "EpisodeControl episode=" + m.episode_id() + " command=" + std::to_string(m.command()) +
         " seed=" + std::to_string(m.seed()) +
         " difficulty=" + (m.difficulty() == mqa::msg::DIFFICULTY_HARD ? "hard" : "easy");
}

std::string Format(const mqa::msg::JointTrajectory& m) {
  std::ostringstream s;
  s << "JointTrajectory episode=" << m.episode_id() << " step=" << m.step()
    << " id=" << m.action_id() << " joints=" << m.joint_names().size()
    << " points=" << m.points().size();
  if (!m.points().empty()) {
    const auto& last = m.points().back();
    s << " duration=" << last.time_from_start().sec() + last.time_from_start().nanosec() * 1e-9
      << " s";
  }
  return s.str();
}

std::string Format(const mqa::msg::ComponentHealth& m) {
  static const char* kStates[] = {"STARTING", "OK", "DEGRADED", "ERROR", "STOPPING"};
  std::ostringstream s;
  s << "Health " << m.component_name() << "@" << m.host() << " pid=" << m.pid() << " "
    << (m.state() < 5 ? kStates[m.state()] : "UNKNOWN") << " up=" << std::fixed
    << std::setprecision(1) << m.uptime_s() << "s in=" << m.messages_in()
    << " out=" << m.messages_out() << " errors=" << m.errors();
  if (!m.message().empty()) s << " \"" << m.message() << "\"";
  return s.str();
}

std::string Format(const mqa::msg::GroundTruth& m) {
  std::ostringstream s;
  s << "GroundTruth episode=" << m.episode_id() << " step=" << m.step()
    << " objects=" << m.objects().size() << " relations=" << m.relations().size();
  for (const auto& o : m.objects()) {
    s << "\n  " << o.id() << " " << o.category() << " visible=" << std::setprecision(2)
      << o.visible_fraction() << " occluders=" << List(o.occluders());
  }
  return s.str();
}

std::string Format(const mqa::msg::SimStatus& m) {
  static const char* kStates[] = {"IDLE", "BUSY", "SETTLED", "ERROR"};
  std::ostringstream s;
  s << "SimStatus episode=" << m.episode_id() << " step=" << m.step() << " action=" << m.action_id()
    << " " << (m.state() < 4 ? kStates[m.state()] : "UNKNOWN") << " settle=" << m.settle_time_s()
    << "s wall=" << m.wall_time_s() << "s moved=" << List(m.objects_moved());
  if (!m.message().empty()) s << " \"" << m.message() << "\"";
  return s.str();
}

std::string SceneGraphToJson(const mqa::msg::SceneGraph& g) {
  nlohmann::ordered_json j;
  j["episode_id"] = g.episode_id();
  j["step"] = g.step();
  j["stamp"] = Stamp(g.stamp());
  j["nodes"] = nlohmann::ordered_json::array();
  for (const auto& n : g.nodes()) {
    j["nodes"].push_back(
        {{"id", n.id()},
         {"category", n.category()},
         {"score", n.score()},
         {"bbox", {n.bbox().x(), n.bbox().y(), n.bbox().width(), n.bbox().height()}},
         {"visible_fraction", n.visible_fraction()},
         {"p_WO", {n.p_WO().x(), n.p_WO().y(), n.p_WO().z()}}});
  }
  j["edges"] = nlohmann::ordered_json::array();
  for (const auto& e : g.edges()) {
    j["edges"].push_back(
        {{"src", e.src()}, {"dst", e.dst()}, {"relation", RelationName(e.relation())}});
  }
  return j.dump(2);
}

std::string SceneGraphToDot(const mqa::msg::SceneGraph& g) {
  std::ostringstream s;
  s << "digraph scene_graph {\n  label=\"episode " << g.episode_id() << " step " << g.step()
    << "\";\n  node [shape=box];\n";
  for (const auto& n : g.nodes()) {
    s << "  n" << n.id() << " [label=\"" << n.category() << " #" << n.id() << "\\nvisible "
      << std::fixed << std::setprecision(2) << n.visible_fraction() << "\"];\n";
  }
  for (const auto& e : g.edges()) {
    s << "  n" << e.src() << " -> n" << e.dst() << " [label=\"" << RelationName(e.relation())
      << "\"" << (e.relation() == mqa::msg::RELATION_NEARBY ? ", style=dashed" : "") << "];\n";
  }
  s << "}\n";
  return s.str();
}

}  // namespace mqa::cli
