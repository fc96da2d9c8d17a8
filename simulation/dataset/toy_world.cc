#include "simulation/dataset/toy_world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "components/common/random/random.h"

namespace mqa::dataset {

ToyWorld::ToyWorld(std::vector<std::string> categories) : categories_(std::move(categories)) {
  if (categories_.empty()) throw std::invalid_argument("ToyWorld: no categories");
}

oracle::Footprint ToyWorld::FootprintOf(const ToyObject& o) {
  oracle::Footprint f;
  f.id = o.id;
  const double c = std::cos(o.angle), s = std::sin(o.angle);
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const double du = a * o.hu, dv = b * o.hv;
    f.polygon.emplace_back(o.u + c * du - s * dv, o.v + s * du + c * dv);
  }
  return f;
}

void ToyWorld::Reset(uint64_t seed, Difficulty difficulty) {
  Rng rng = Rng(seed).Fork("toy_scene");
  const bool hard = difficulty == Difficulty::kHard;
  const int n = static_cast<int>(hard ? rng.UniformInt(10, 15) : rng.UniformInt(5, 8));
  const int clusters = static_cast<int>(rng.UniformInt(1, hard ? 2 : 3));
  const double lo = oracle::BinLoPx() + 30, hi = oracle::BinHiPx() - 30;
  std::vector<Eigen::Vector2d> centres;
  for (int i = 0; i < clusters; ++i) centres.emplace_back(rng.Uniform(lo, hi), rng.Uniform(lo, hi));
  objects_.clear();
  for (int i = 0; i < n; ++i) {
    ToyObject o;
    o.id = i + 1;
    o.category = categories_[static_cast<size_t>(
        rng.UniformInt(0, static_cast<int64_t>(categories_.size()) - 1))];
    const Eigen::Vector2d& c = centres[static_cast<size_t>(rng.UniformInt(0, clusters - 1))];
    o.u = std::clamp(c.x() + rng.Normal(0, hard ? 18 : 25), lo, hi);
    o.v = std::clamp(c.y() + rng.Normal(0, hard ? 18 : 25), lo, hi);
    o.hu = rng.Uniform(8, 24);
    o.hv = rng.Uniform(5, 14);
    o.angle = rng.Uniform(0, std::numbers::pi);
    o.layer = i;
    o.height_m = rng.Uniform(0.01, 0.04);
    objects_.push_back(o);
  }
  saved_ = objects_;
}

oracle::Observation ToyWorld::Observe() {
  constexpr int N = oracle::kImagePx;
  frame_.rgb = cv::Mat(N, N, CV_8UC3, cv::Scalar(200, 190, 170));
  frame_.depth_m = cv::Mat(N, N, CV_32FC1, cv::Scalar(1.0f));
  frame_.ids = cv::Mat(N, N, CV_16UC1, cv::Scalar(0));
  oracle::Observation obs;
  std::vector<size_t> order(objects_.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return objects_[a].layer > objects_[b].layer; });
  for (const auto& o : objects_) obs.footprints.push_back(FootprintOf(o));
  std::vector<int> alone(objects_.size(), 0), visible(objects_.size(), 0);
  std::vector<std::vector<int>> occluders(objects_.size());
  std::vector<uint8_t> inside(objects_.size());
  for (int v = 0; v < N; ++v) {
    for (int u = 0; u < N; ++u) {
      const Eigen::Vector2d p(u, v);
      int top = -1;
      for (const size_t k : order) {
        inside[k] = obs.footprints[k].Contains(p) ? 1 : 0;
        if (inside[k] && top < 0) top = static_cast<int>(k);
      }
      if (top < 0) continue;
      for (size_t k = 0; k < objects_.size(); ++k) {
        if (!inside[k]) continue;
        ++alone[k];
        if (static_cast<int>(k) == top) {
          ++visible[k];
        } else {
          auto& occ = occluders[k];
          if (std::find(occ.begin(), occ.end(), objects_[top].id) == occ.end()) {
            occ.push_back(objects_[top].id);
          }
        }
      }
      const ToyObject& t = objects_[static_cast<size_t>(top)];
      uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a: colours stable across libraries
      for (const char ch : t.category) h = (h ^ static_cast<uint8_t>(ch)) * 0x100000001b3ULL;
      h = SplitMix64(h);
      const double shade = 0.8 + 0.2 * (t.id % 3) / 2.0;
      frame_.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(((h >> 0) & 0xff) * shade),
                                                 static_cast<uint8_t>(((h >> 8) & 0xff) * shade),
                                                 static_cast<uint8_t>(((h >> 16) & 0xff) * shade));
      frame_.depth_m.at<float>(v, u) = static_cast<float>(1.0 - t.height_m - 0.005 * t.layer);
      frame_.ids.at<uint16_t>(v, u) = static_cast<uint16_t>(t.id);
    }
  }
  for (size_t k = 0; k < objects_.size(); ++k) {
    sim::ObjectTruth t;
    const ToyObject& o = objects_[k];
    t.id = o.id;
    t.category = o.category;
    const double x = (o.u - oracle::kCentrePx) / oracle::kFocalPx;
    const double y = -(o.v - oracle::kCentrePx) / oracle::kFocalPx;
    t.X_WO = Eigen::Translation3d(x, y, o.height_m / 2) *
             Eigen::AngleAxisd(-o.angle, Eigen::Vector3d::UnitZ());
    t.alone_pixels = alone[k];
    t.visible_pixels = visible[k];
    t.visible_fraction = alone[k] > 0 ? static_cast<double>(visible[k]) / alone[k] : 0.0;
    std::sort(occluders[k].begin(), occluders[k].end());
    t.occluders = occluders[k];
    if (visible[k] > 0) {
      cv::Rect r = cv::boundingRect(frame_.ids == o.id);
      t.bbox_x = r.x, t.bbox_y = r.y, t.bbox_w = r.width, t.bbox_h = r.height;
    }
    obs.truth.objects.push_back(t);
  }
  std::sort(obs.truth.objects.begin(), obs.truth.objects.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  for (size_t a = 0; a < objects_.size(); ++a) {
    for (size_t b = 0; b < objects_.size(); ++b) {
      if (a == b) continue;
      const ToyObject &oa = objects_[a], &ob = objects_[b];
      if (oa.layer > ob.layer && oracle::OverlapAreaPx(obs.footprints[a], obs.footprints[b]) > 0) {
        obs.truth.relations.push_back({oa.id, ob.id, sim::Relation::kAbove});
        obs.truth.relations.push_back({ob.id, oa.id, sim::Relation::kBelow});
      } else if (oracle::OverlapAreaPx(obs.footprints[a], obs.footprints[b]) == 0 &&
                 std::hypot(oa.u - ob.u, oa.v - ob.v) <
                     std::hypot(oa.hu, oa.hv) + std::hypot(ob.hu, ob.hv)) {
        obs.truth.relations.push_back({oa.id, ob.id, sim::Relation::kNearby});
      }
    }
  }
  std::sort(obs.truth.relations.begin(), obs.truth.relations.end(),
            [](const auto& x, const auto& y) {
              return std::tie(x.src, x.dst, x.relation) < std::tie(y.src, y.dst, y.relation);
            });
  return obs;
}

namespace {
std::string ToyRefusal(const oracle::PushAction& a) {
  if (a.grid_x < 0 || a.grid_x >= oracle::kGridCells || a.grid_y < 0 ||
      a.grid_y >= oracle::kGridCells || a.direction < 0 || a.direction > 7) {
    return "out of range";
  }
  const Eigen::Vector2d start(oracle::kCellPx * a.grid_x + 4.0, oracle::kCellPx * a.grid_y + 4.0);
  const double lo = oracle::BinLoPx(), hi = oracle::BinHiPx();
  if (start.x() < lo || start.x() > hi || start.y() < lo || start.y() > hi) {
    return "start cell outside the bin";
  }
  return "";
}
}  // namespace

std::string ToyWorld::PredictRefusal(const oracle::PushAction& a) {
  if (a.stop) return "";
  std::string reason = ToyRefusal(a);
  if (reason.empty() && predict_unreachable_ && unreachable_.count({a.grid_x, a.grid_y}) != 0) {
    reason = "unreachable";
  }
  return reason;
}

oracle::PushResult ToyWorld::Push(const oracle::PushAction& a) {
  oracle::PushResult r;
  if (a.stop) {
    r.accepted = true;
    return r;
  }
  r.reason = ToyRefusal(a);
  if (r.reason.empty() && unreachable_.count({a.grid_x, a.grid_y}) != 0) r.reason = "unreachable";
  if (!r.reason.empty()) return r;
  const Eigen::Vector2d start(oracle::kCellPx * a.grid_x + 4.0, oracle::kCellPx * a.grid_y + 4.0);
  const double lo = oracle::BinLoPx(), hi = oracle::BinHiPx();
  r.accepted = true;
  const Eigen::Vector2d u = oracle::DirectionPx(a.direction);
  constexpr double kToyToolRadiusPx = 3.0;
  // The tool meets the top-most object under each point of its stroke; objects
  // lying under another one there are passed over.
  std::vector<oracle::Footprint> feet;
  for (const ToyObject& o : objects_) feet.push_back(FootprintOf(o));
  std::vector<double> contact(objects_.size(), -1.0);
  for (double s = 0.0; s <= oracle::kPushPx; s += 1.0) {
    const Eigen::Vector2d p = start + s * u;
    for (int k = -1; k < 8; ++k) {
      const Eigen::Vector2d q =
          k < 0 ? p : Eigen::Vector2d(p + kToyToolRadiusPx * oracle::DirectionPx(k));
      int top = -1;
      for (size_t i = 0; i < objects_.size(); ++i) {
        if (feet[i].Contains(q) &&
            (top < 0 || objects_[i].layer > objects_[static_cast<size_t>(top)].layer)) {
          top = static_cast<int>(i);
        }
      }
      if (top >= 0 && contact[static_cast<size_t>(top)] < 0) contact[static_cast<size_t>(top)] = s;
    }
  }
  for (size_t i = 0; i < objects_.size(); ++i) {
    if (contact[i] < 0) continue;
    ToyObject& o = objects_[i];
    const double travel = oracle::kPushPx - contact[i];
    if (travel <= 0) continue;
    const double r_px = std::max(o.hu, o.hv);
    o.u = std::clamp(o.u + travel * u.x(), lo + r_px * 0.5, hi - r_px * 0.5);
    o.v = std::clamp(o.v + travel * u.y(), lo + r_px * 0.5, hi - r_px * 0.5);
    r.moved.push_back(o.id);
  }
  return r;
}

}  // namespace mqa::dataset
