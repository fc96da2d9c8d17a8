#pragma once
// Backend `learned`: the trained RGB-D segmenter (segmenter.h) with bottom-up
// grouping (core/instance_grouping.h). Per instance: category from the model's
// list, score, bbox and mask of its pixels, the estimated visible fraction, and
// p_W = the mask's centroid back-projected with the median valid depth of the
// mask. It never reads the simulator's truth.

#include <memory>
#include <string>
#include <string_view>

#include "components/common/camera/camera_model.h"
#include "components/perception/core/detector.h"
#include "components/perception/core/instance_grouping.h"
#include "components/perception/learned/segmenter.h"

namespace mqa::perception {

inline constexpr std::string_view kLearnedBackendName = "learned";

class LearnedDetector final : public Detector {
 public:
  // Throws std::runtime_error naming the model file when it cannot be loaded. The
  // grouping is the one stored in the model (SegmenterInfo::grouping).
  explicit LearnedDetector(const std::string& model_path,
                           sim::CameraModel camera = sim::CameraModel::DefaultTopDown());
  // Another grouping than the model's (for tuning it).
  void set_grouping(const GroupingOptions& grouping);
  const GroupingOptions& grouping() const { return grouping_; }
  // Test-time augmentation (Segmenter::set_symmetries): the model's view count unless set; 0
  // restores it.
  void set_symmetries(int n) { segmenter_->set_symmetries(n); }
  int symmetries() const { return segmenter_->symmetries(); }
  // Every class's probability in last_maps().semantic_prob (for tuning the semantic bias); on
  // by itself while the grouping has a semantic bias.
  void set_keep_probabilities(bool on);

  std::string_view backend() const override { return kLearnedBackendName; }
  ImageSize input_size() const override;
  const SegmenterInfo& model_info() const { return segmenter_->info(); }
  // The maps of the last frame (for pictures and debugging).
  const SegmenterMaps& last_maps() const { return maps_; }

 protected:
  graph::FrameDetections DoDetect(const RgbdFrame& frame, const SimTruth* truth) override;

 private:
  // The segmenter keeps the class probabilities when asked, or when the grouping has a bias.
  void UpdateKeepProbabilities();

  std::unique_ptr<Segmenter> segmenter_;
  GroupingOptions grouping_;
  sim::CameraModel camera_;
  SegmenterMaps maps_;
  bool keep_probabilities_ = false;  // asked for by set_keep_probabilities
  std::vector<float> depths_;        // scratch for the median depth
};

}  // namespace mqa::perception
