#include "components/perception/core/ground_truth_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "components/common/demand.h"

namespace mqa::perception {

namespace {

std::string PixelText(int u, int v) {
  return "(" + std::to_string(u) + ", " + std::to_string(v) + ")";
}

// Running statistics of one object's visible pixels.
struct Accumulator {
  int count = 0;
  int umin = std::numeric_limits<int>::max(), vmin = std::numeric_limits<int>::max();
  int umax = -1, vmax = -1;
  double sum_u = 0, sum_v = 0;
  std::vector<float> depths;
};

// Median of `values` (reordered); the mean of the two middle ones when even.
double Median(std::vector<float>& values) {
  MQA_DEMAND(!values.empty());
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

}  // namespace

graph::Vec3 BackProject(const sim::CameraModel& camera, double u, double v, double depth_m) {
  const Eigen::Vector3d p_W = camera.Unproject(u, v, depth_m);
  return {p_W.x(), p_W.y(), p_W.z()};
}

GroundTruthDetector::GroundTruthDetector(sim::CameraModel camera)
    : camera_(std::move(camera)), index_of_id_(size_t{1} << 16, -1) {}

graph::FrameDetections GroundTruthDetector::DoDetect(const RgbdFrame& frame,
                                                     const SimTruth* truth) {
  MQA_DEMAND(truth != nullptr);
  const int w = frame.color_width, h = frame.color_height;
  // The truth must be the same frame's.
  if (truth->episode_id != frame.episode_id || truth->step != frame.step) {
    throw std::invalid_argument("truth: episode '" + truth->episode_id + "' step " +
                                std::to_string(truth->step) + " is not the frame's (episode '" +
                                frame.episode_id + "' step " + std::to_string(frame.step) + ")");
  }
  if (truth->width != w || truth->height != h || truth->ids.size() != static_cast<size_t>(w) * h) {
    throw std::invalid_argument(
        "truth.instances: size " + std::to_string(truth->width) + "x" +
        std::to_string(truth->height) + " with " + std::to_string(truth->ids.size()) +
        " ids does not match the frame's " + std::to_string(w) + "x" + std::to_string(h));
  }

  // Index the objects by id (the table is cleared again before returning or throwing).
  struct Reset {
    std::vector<int32_t>& table;
    const std::vector<ObjectTruthIn>& objects;
    ~Reset() {
      for (const ObjectTruthIn& o : objects) {
        if (o.id > 0 && o.id < static_cast<int>(table.size())) table[o.id] = -1;
      }
    }
  } reset{index_of_id_, truth->objects};
  for (size_t k = 0; k < truth->objects.size(); ++k) {
    const int id = truth->objects[k].id;
    if (id <= 0 || id >= static_cast<int>(index_of_id_.size())) {
      throw std::invalid_argument("truth.objects[" + std::to_string(k) +
                                  "].id: " + std::to_string(id) + " is not in 1..65535");
    }
    if (index_of_id_[id] >= 0) {
      throw std::invalid_argument("truth.objects: id " + std::to_string(id) + " appears twice");
    }
    index_of_id_[id] = static_cast<int32_t>(k);
  }

  // One pass over the id image: masks, boxes, centroids and depths per object.
  std::vector<Accumulator> acc(truth->objects.size());
  std::vector<graph::Mask> masks(truth->objects.size());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const uint16_t id = truth->ids[static_cast<size_t>(v) * w + u];
      if (id == 0) continue;
      const int32_t k = index_of_id_[id];
      if (k < 0) {
        throw std::invalid_argument("truth.instances: pixel " + PixelText(u, v) + " has id " +
                                    std::to_string(id) + ", which no truth object has");
      }
      const float z = frame.depth.At(u, v);
      if (!std::isfinite(z)) {
        throw std::invalid_argument("frame.depth: NaN (no hit) at pixel " + PixelText(u, v) +
                                    " where the truth has object " + std::to_string(id));
      }
      Accumulator& a = acc[k];
      graph::Mask& m = masks[k];
      if (a.count == 0) {
        m.width = w;
        m.height = h;
        m.data.assign(static_cast<size_t>(w) * h, 0);
      }
      m.data[static_cast<size_t>(v) * w + u] = 1;
      ++a.count;
      a.umin = std::min(a.umin, u);
      a.umax = std::max(a.umax, u);
      a.vmin = std::min(a.vmin, v);
      a.vmax = std::max(a.vmax, v);
      a.sum_u += u;
      a.sum_v += v;
      a.depths.push_back(z);
    }
  }

  // One detection per object with visible pixels, in id order.
  graph::FrameDetections out;
  out.episode_id = frame.episode_id;
  out.step = frame.step;
  out.width = w;
  out.height = h;
  std::vector<size_t> order;
  for (size_t k = 0; k < acc.size(); ++k) {
    if (acc[k].count > 0) order.push_back(k);
  }
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return truth->objects[a].id < truth->objects[b].id; });
  for (size_t k : order) {
    const ObjectTruthIn& o = truth->objects[k];
    Accumulator& a = acc[k];
    graph::Detection d;
    d.id = o.id;
    d.category = o.category;
    d.score = 1.0;
    d.bbox = {static_cast<double>(a.umin), static_cast<double>(a.vmin),
              static_cast<double>(a.umax - a.umin + 1), static_cast<double>(a.vmax - a.vmin + 1)};
    d.visible_fraction = o.visible_fraction;
    d.mask = std::move(masks[k]);
    d.p_W = BackProject(camera_, a.sum_u / a.count, a.sum_v / a.count, Median(a.depths));
    out.detections.push_back(std::move(d));
  }
  return out;
}

}  // namespace mqa::perception
