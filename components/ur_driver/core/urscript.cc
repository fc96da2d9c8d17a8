#include "components/ur_driver/core/urscript.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace mqa::ur_driver {
namespace {

std::string Joints(const Eigen::VectorXd& q) {
  std::string s = "[";
  char buf[32];
  for (int i = 0; i < q.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%.6f", i ? ", " : "", q[i]);
    s += buf;
  }
  return s + "]";
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

}  // namespace

std::string RenderUrScript(const robot::PushPlan& plan, const UrScriptMotion& m,
                           const std::string& comment) {
  if (!plan.accepted || plan.stop || plan.key_points.size() != 6 ||
      plan.joint_trajectory.points.empty()) {
    throw std::invalid_argument("RenderUrScript: the plan is not an accepted push motion");
  }
  const auto& pts = plan.joint_trajectory.points;
  auto q = [&](int key) { return pts.at(static_cast<size_t>(plan.key_points[key])).positions; };
  std::ostringstream os;
  os << "def mqa_push():\n";
  if (!comment.empty()) os << "  # " << comment << "\n";
  os << "  set_tcp(p[0, 0, " << Num(m.tcp_z_m) << ", 0, 0, 0])\n";
  const std::string transit =
      ", a=" + Num(m.tool_accel_m_s2) + ", v=" + Num(m.tool_speed_m_s) + ", r=0)\n";
  const std::string slow =
      ", a=" + Num(m.tool_accel_m_s2) + ", v=" + Num(m.push_speed_m_s) + ", r=0)\n";
  os << "  movej(" << Joints(q(0)) << ", a=" << Num(m.joint_accel_rad_s2)
     << ", v=" << Num(m.joint_speed_rad_s) << ")\n";
  os << "  movel(" << Joints(q(1)) << transit;  // above the start
  os << "  movel(" << Joints(q(2)) << slow;     // down to the start
  os << "  movel(" << Joints(q(3)) << slow;     // the push
  os << "  movel(" << Joints(q(4)) << slow;     // lift
  os << "  movel(" << Joints(q(5)) << transit;  // home, out of view
  os << "end\n";
  return os.str();
}

}  // namespace mqa::ur_driver
