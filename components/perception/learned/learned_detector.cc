#include "components/perception/learned/learned_detector.h"

#include <algorithm>
#include <cmath>

#include "components/perception/core/ground_truth_detector.h"

namespace mqa::perception {

LearnedDetector::LearnedDetector(const std::string& model_path, sim::CameraModel camera)
    : segmenter_(Segmenter::Load(model_path)),
      grouping_(segmenter_->info().grouping),
      camera_(std::move(camera)) {
  UpdateKeepProbabilities();
}

void LearnedDetector::set_grouping(const GroupingOptions& grouping) {
  grouping_ = grouping;
  UpdateKeepProbabilities();
}

void LearnedDetector::set_keep_probabilities(bool on) {
  keep_probabilities_ = on;
  UpdateKeepProbabilities();
}

void LearnedDetector::UpdateKeepProbabilities() {
  segmenter_->set_keep_probabilities(keep_probabilities_ || !grouping_.semantic_log_bias.empty());
}

ImageSize LearnedDetector::input_size() const {
  return {segmenter_->info().width, segmenter_->info().height};
}

graph::FrameDetections LearnedDetector::DoDetect(const RgbdFrame& frame, const SimTruth*) {
  segmenter_->Run(frame.rgb.data(), frame.depth.data.data(), maps_);
  if (!grouping_.semantic_log_bias.empty()) ApplySemanticBias(grouping_.semantic_log_bias, maps_);
  std::vector<GroupedInstance> instances = GroupInstances(maps_, grouping_);
  const SegmenterInfo& info = segmenter_->info();
  graph::FrameDetections out;
  out.episode_id = frame.episode_id;
  out.step = frame.step;
  out.width = frame.color_width;
  out.height = frame.color_height;
  int next_id = 1;
  for (GroupedInstance& g : instances) {
    if (g.category_index < 0 || g.category_index >= static_cast<int>(info.categories.size())) {
      continue;
    }
    // Centroid and median valid depth of the mask.
    depths_.clear();
    double su = 0, sv = 0;
    int count = 0;
    for (int v = 0; v < g.mask.height; ++v) {
      for (int u = 0; u < g.mask.width; ++u) {
        if (!g.mask.At(u, v)) continue;
        su += u;
        sv += v;
        ++count;
        const float z = frame.depth.At(u, v);
        if (std::isfinite(z) && z > 0) depths_.push_back(z);
      }
    }
    if (count == 0 || depths_.empty()) continue;
    const size_t mid = depths_.size() / 2;
    std::nth_element(depths_.begin(), depths_.begin() + static_cast<std::ptrdiff_t>(mid),
                     depths_.end());
    graph::Detection d;
    d.id = next_id++;
    d.category = info.categories[g.category_index];
    d.score = g.score;
    d.bbox = g.bbox;
    d.visible_fraction = g.visible_fraction;
    d.p_W = BackProject(camera_, su / count, sv / count, depths_[mid]);
    d.mask = std::move(g.mask);
    out.detections.push_back(std::move(d));
  }
  return out;
}

}  // namespace mqa::perception
