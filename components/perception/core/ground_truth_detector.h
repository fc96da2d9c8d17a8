#pragma once
// Backend `ground-truth`: detections built exactly from the simulator's
// instance-id image and truth objects of the frame (for ablations, upper bounds
// and until a learned model exists). Per object with at least one visible pixel:
//   id = the sim id, category and visible_fraction from the truth, score 1,
//   mask = the pixels carrying its id, bbox = the box of those pixels,
//   p_W = the mask's centroid pixel back-projected through the camera with the
//         median depth of the mask's pixels.
// Objects without visible pixels are not detected. Detections are in id order.

#include <cstdint>
#include <string_view>
#include <vector>

#include "components/common/camera/camera_model.h"
#include "components/perception/core/detector.h"

namespace mqa::perception {

inline constexpr std::string_view kGroundTruthBackend = "ground-truth";

// Pixel (u, v) (px, may be fractional) at depth_m along the optical axis -> world point.
graph::Vec3 BackProject(const sim::CameraModel& camera, double u, double v, double depth_m);

class GroundTruthDetector final : public Detector {
 public:
  explicit GroundTruthDetector(sim::CameraModel camera = sim::CameraModel::DefaultTopDown());

  std::string_view backend() const override { return kGroundTruthBackend; }
  ImageSize input_size() const override { return {camera_.width(), camera_.height()}; }
  bool needs_truth() const override { return true; }

 protected:
  // Throws std::invalid_argument when the truth does not fit the frame (episode,
  // step, size), an id is duplicated or unknown, or an object pixel has no depth.
  graph::FrameDetections DoDetect(const RgbdFrame& frame, const SimTruth* truth) override;

 private:
  sim::CameraModel camera_;
  std::vector<int32_t> index_of_id_;  // 65536 entries, -1 = no object; reset after each frame
};

}  // namespace mqa::perception
