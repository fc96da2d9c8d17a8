#include "components/common/robot/push_planner.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mqa::robot {
namespace {

std::string Fmt3(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(3);
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") m";
  return os.str();
}

PushPlan Reject(PushPlan plan, RejectCode code, std::string reason) {
  plan.accepted = false;
  plan.code = code;
  plan.reason = std::move(reason);
  plan.tool_path.clear();
  plan.joint_trajectory.points.clear();
  plan.contact_begin = 0;
  plan.contact_end = -1;
  return plan;
}

// Appends points from `from` (exclusive) to `to` (inclusive) at most `spacing` apart.
void AppendLine(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double spacing,
                double speed, std::vector<Eigen::Vector3d>* points, std::vector<double>* speeds) {
  const double len = (to - from).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / spacing - 1e-9)));
  for (int k = 1; k <= n; ++k) {
    points->push_back(from + (to - from) * (static_cast<double>(k) / n));
    speeds->push_back(speed);
  }
}

}  // namespace

const char* ToString(RejectCode code) {
  switch (code) {
    case RejectCode::kNone:
      return "none";
    case RejectCode::kOutOfGrid:
      return "out of grid";
    case RejectCode::kOutOfBin:
      return "out of bin";
    case RejectCode::kUnreachable:
      return "unreachable";
    case RejectCode::kBusy:
      return "robot busy";
    case RejectCode::kInvalid:
      return "invalid";
    case RejectCode::kExecutionFailed:
      return "execution failed";
  }
  return "?";
}

Eigen::Isometry3d DefaultX_WB() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.0, -0.52, 0.0);
  return X;
}

PushPlanner MakeDefaultPushPlanner(PushPlannerOptions options) {
  return PushPlanner(Kinematics(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), DefaultX_WB()),
                     sim::CameraModel::DefaultTopDown(), std::move(options));
}

PushPlanner::PushPlanner(Kinematics kinematics, sim::CameraModel camera, PushPlannerOptions options)
    : kinematics_(std::move(kinematics)), camera_(std::move(camera)), options_(std::move(options)) {
  if (options_.grid_size <= 0 || options_.cell_px <= 0 || options_.num_directions <= 0) {
    throw std::invalid_argument("PushPlanner: grid_size, cell_px, num_directions must be > 0");
  }
  if (!(options_.transit_speed_m_s > 0 && options_.approach_speed_m_s > 0 &&
        options_.push_speed_m_s > 0 && options_.transit_spacing_m > 0 &&
        options_.contact_spacing_m > 0)) {
    throw std::invalid_argument("PushPlanner: speeds and spacings must be > 0");
  }
  const IkResult home = kinematics_.SolveToolDown(options_.p_WT_home, options_.q_seed, options_.ik);
  if (!home.ok()) {
    throw std::invalid_argument("PushPlanner: p_WT_home has no tool-down solution: " + home.reason);
  }
  q_home_ = home.q;
  // The floor point on the optical axis sets the metres-per-pixel scale at the floor.
  const Eigen::Vector3d p_CF = camera_.X_WC().inverse() * Eigen::Vector3d::Zero();
  if (!(p_CF.z() > 0)) throw std::invalid_argument("PushPlanner: the floor is behind the camera");
  push_length_m_ = options_.push_length_px * p_CF.z() / camera_.intrinsics().fx;
}

Eigen::Vector2i PushPlanner::CellPixel(int grid_x, int grid_y) const {
  return {options_.cell_px * grid_x + options_.cell_px / 2,
          options_.cell_px * grid_y + options_.cell_px / 2};
}

RejectCode PushPlanner::Validate(const PushCommand& c, std::string* reason) const {
  if (c.stop) return RejectCode::kNone;
  const int last = options_.grid_size - 1;
  if (c.grid_x < 0 || c.grid_x > last) {
    *reason = "grid_x = " + std::to_string(c.grid_x) + " outside 0.." + std::to_string(last);
    return RejectCode::kOutOfGrid;
  }
  if (c.grid_y < 0 || c.grid_y > last) {
    *reason = "grid_y = " + std::to_string(c.grid_y) + " outside 0.." + std::to_string(last);
    return RejectCode::kOutOfGrid;
  }
  if (c.direction < 0 || c.direction >= options_.num_directions) {
    *reason = "direction = " + std::to_string(c.direction) + " outside 0.." +
              std::to_string(options_.num_directions - 1);
    return RejectCode::kInvalid;
  }
  return RejectCode::kNone;
}

Eigen::Vector2d PushPlanner::DirectionInWorld(int direction) const {
  const double a = 2.0 * M_PI * direction / options_.num_directions;
  const Eigen::Vector3d d_W =
      camera_.X_WC().linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
  return d_W.head<2>().normalized();
}

void PushPlanner::ScanDepth(const sim::DepthImage& depth, const Eigen::Vector2d& start_xy,
                            double* footprint_top_m, double* bin_top_m) const {
  // A pixel counts at most as high as its highest 4-neighbour, so single-pixel depth spikes
  // do not lift the tool.
  const double half = options_.bin_half_size_m;
  const int w = depth.width, h = depth.height;
  std::vector<double>& height = height_scratch_;
  std::vector<Eigen::Vector2d>& xy = xy_scratch_;
  height.assign(static_cast<size_t>(w) * h, -1.0);
  xy.resize(height.size());
  for (int vv = 0; vv < h; ++vv) {
    for (int uu = 0; uu < w; ++uu) {
      const float d = depth.at(uu, vv);
      if (!std::isfinite(d) || d <= 0.0f) continue;
      const Eigen::Vector3d p = camera_.Unproject(uu, vv, d);
      const size_t i = static_cast<size_t>(vv) * w + uu;
      height[i] = p.z();
      xy[i] = p.head<2>();
    }
  }
  const double r = options_.tool_radius_m + 0.002;
  const double wall_in = half - 0.005;  // the camera sees the walls' inner faces near half
  double footprint_top = 0.0;           // the floor; the start pixel itself is in the footprint
  double bin_top = 0.0;
  for (int vv = 1; vv + 1 < h; ++vv) {
    for (int uu = 1; uu + 1 < w; ++uu) {
      const size_t i = static_cast<size_t>(vv) * w + uu;
      if (height[i] < -0.5) continue;
      if (std::abs(xy[i].x()) > wall_in || std::abs(xy[i].y()) > wall_in) continue;
      const double nb = std::max({height[i - 1], height[i + 1], height[i - w], height[i + w]});
      const double z = std::min(height[i], nb);
      bin_top = std::max(bin_top, z);
      if ((xy[i] - start_xy).squaredNorm() <= r * r) footprint_top = std::max(footprint_top, z);
    }
  }
  *footprint_top_m = footprint_top;
  *bin_top_m = bin_top;
}

double PushPlanner::CalcObjectTop(const sim::DepthImage& depth) const {
  if (depth.width != camera_.width() || depth.height != camera_.height() ||
      depth.data.size() != static_cast<size_t>(depth.width) * depth.height) {
    throw std::invalid_argument(
        "PushPlanner::CalcObjectTop: depth image size differs from the camera's");
  }
  double footprint_top = 0.0, bin_top = 0.0;
  ScanDepth(depth, Eigen::Vector2d(1e9, 1e9), &footprint_top, &bin_top);
  return bin_top;
}

PushPlan PushPlanner::Plan(const PushCommand& command, const sim::DepthImage& depth) const {
  PushPlan plan;
  std::string reason;
  const RejectCode code = Validate(command, &reason);
  if (code != RejectCode::kNone) return Reject(plan, code, reason);
  if (command.stop) {
    plan.accepted = true;
    plan.code = RejectCode::kNone;
    plan.stop = true;
    return plan;
  }
  if (depth.width != camera_.width() || depth.height != camera_.height() ||
      depth.data.size() != static_cast<size_t>(depth.width) * depth.height) {
    return Reject(plan, RejectCode::kInvalid,
                  "depth image is " + std::to_string(depth.width) + "x" +
                      std::to_string(depth.height) + ", the camera is " +
                      std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
  }
  plan.pixel = CellPixel(command.grid_x, command.grid_y);
  const int u = plan.pixel.x(), v = plan.pixel.y();
  const std::optional<Eigen::Vector3d> p_surface = camera_.PixelToWorld(depth, u, v);
  const std::string at = "cell (" + std::to_string(command.grid_x) + ", " +
                         std::to_string(command.grid_y) + ") pixel (" + std::to_string(u) + ", " +
                         std::to_string(v) + ")";
  if (!p_surface || !p_surface->allFinite()) {
    return Reject(plan, RejectCode::kInvalid, at + ": depth is not finite (nothing seen)");
  }
  plan.p_W_surface = *p_surface;
  const double half = options_.bin_half_size_m;
  if (std::abs(p_surface->x()) > half || std::abs(p_surface->y()) > half) {
    return Reject(plan, RejectCode::kOutOfBin,
                  at + ": surface point " + Fmt3(*p_surface) +
                      " is outside the bin floor |x|, |y| <= " + std::to_string(half) + " m");
  }
  if (p_surface->z() < -0.05) {
    return Reject(plan, RejectCode::kInvalid,
                  at + ": depth puts the surface below the bin floor " + Fmt3(*p_surface));
  }

  // Start of the push: the tool axis over the surface point, kept clear of the walls.
  const double lim = half - options_.tool_radius_m - options_.wall_margin_m;
  const Eigen::Vector2d start_xy = p_surface->head<2>().cwiseMax(-lim).cwiseMin(lim);

  // Highest surface under the tool's footprint, and over the whole bin (for the transit).
  double footprint_top = 0.0, bin_top = 0.0;
  ScanDepth(depth, start_xy, &footprint_top, &bin_top);
  const double tip_z =
      std::max(footprint_top + options_.tip_clearance_m, options_.floor_clearance_m);
  plan.transit_height_m =
      std::max({options_.transit_height_m, bin_top + options_.transit_over_surface_m,
                tip_z + options_.transit_over_surface_m});
  plan.object_top_m = bin_top;
  plan.p_WT_start = Eigen::Vector3d(start_xy.x(), start_xy.y(), tip_z);

  // The push, clipped so the rod stays inside the walls.
  plan.direction_W = DirectionInWorld(command.direction);
  double s = push_length_m_;
  for (int i = 0; i < 2; ++i) {
    const double di = plan.direction_W[i];
    if (std::abs(di) < 1e-12) continue;
    const double bound = di > 0 ? (lim - start_xy[i]) / di : (-lim - start_xy[i]) / di;
    s = std::min(s, std::max(0.0, bound));
  }
  plan.push_length_m = s;
  plan.p_WT_end = plan.p_WT_start;
  plan.p_WT_end.head<2>() += s * plan.direction_W;

  // Cartesian path.
  const PushPlannerOptions& o = options_;
  std::vector<Eigen::Vector3d> pts{o.p_WT_home};
  std::vector<double> speeds{0.0};
  Eigen::Vector3d above_start = plan.p_WT_start, above_end = plan.p_WT_end;
  above_start.z() = above_end.z() = plan.transit_height_m;
  AppendLine(o.p_WT_home, above_start, o.transit_spacing_m, o.transit_speed_m_s, &pts, &speeds);
  plan.contact_begin = static_cast<int>(pts.size()) - 1;
  plan.key_points = {0, plan.contact_begin};
  AppendLine(above_start, plan.p_WT_start, o.contact_spacing_m, o.approach_speed_m_s, &pts,
             &speeds);
  plan.key_points.push_back(static_cast<int>(pts.size()) - 1);
  if (s > 1e-6) {
    AppendLine(plan.p_WT_start, plan.p_WT_end, o.contact_spacing_m, o.push_speed_m_s, &pts,
               &speeds);
  }
  plan.key_points.push_back(static_cast<int>(pts.size()) - 1);
  AppendLine(plan.p_WT_end, above_end, o.contact_spacing_m, o.approach_speed_m_s, &pts, &speeds);
  plan.contact_end = static_cast<int>(pts.size()) - 1;
  plan.key_points.push_back(plan.contact_end);
  AppendLine(above_end, o.p_WT_home, o.transit_spacing_m, o.transit_speed_m_s, &pts, &speeds);
  plan.key_points.push_back(static_cast<int>(pts.size()) - 1);

  const IkPathResult ik = kinematics_.SolveToolDownPath(pts, q_home_, o.ik);
  if (!ik.ok()) {
    return Reject(plan, RejectCode::kUnreachable, at + ": " + ik.reason);
  }

  // Timing: each step at its segment's tool speed, slowed where a joint would exceed
  // velocity_limit_fraction of its limit.
  const ArmModel& model = kinematics_.model();
  const int n = model.num_joints();
  JointTrajectory& traj = plan.joint_trajectory;
  traj.joint_names = model.joint_names();
  traj.points.resize(pts.size());
  plan.tool_path.resize(pts.size());
  double t = 0.0;
  for (size_t k = 0; k < pts.size(); ++k) {
    if (k > 0) {
      double dt = (pts[k] - pts[k - 1]).norm() / speeds[k];
      for (int i = 0; i < n; ++i) {
        const double vmax = model.joint(i).max_velocity_rad_s * o.velocity_limit_fraction;
        if (vmax > 0) dt = std::max(dt, std::abs(ik.q[k][i] - ik.q[k - 1][i]) / vmax);
      }
      t += std::max(dt, 1e-4);
    }
    traj.points[k].positions = ik.q[k];
    traj.points[k].time_from_start_s = t;
    plan.tool_path[k].t_s = t;
    plan.tool_path[k].p_WT = kinematics_.CalcToolPose(ik.q[k]).translation();
  }
  for (size_t k = 0; k < pts.size(); ++k) {
    Eigen::VectorXd vel = Eigen::VectorXd::Zero(n);
    if (k > 0 && k + 1 < pts.size()) {
      vel = (traj.points[k + 1].positions - traj.points[k - 1].positions) /
            (traj.points[k + 1].time_from_start_s - traj.points[k - 1].time_from_start_s);
    }
    traj.points[k].velocities = vel;
  }
  plan.accepted = true;
  plan.code = RejectCode::kNone;
  plan.reason.clear();
  return plan;
}

}  // namespace mqa::robot
