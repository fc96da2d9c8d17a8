#include "components/perception/core/instance_matching.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>

namespace mqa::perception {

InstanceMatch MatchInstances(const std::vector<const graph::Mask*>& masks, const uint16_t* ids,
                             int width, int height, const std::vector<int>& truth_ids,
                             double min_iou) {
  const size_t n = static_cast<size_t>(width) * height;
  std::unordered_map<int, int> index_of_id;
  for (size_t t = 0; t < truth_ids.size(); ++t) index_of_id[truth_ids[t]] = static_cast<int>(t);
  InstanceMatch m;
  m.truth_of_detection.assign(masks.size(), -1);
  m.detection_of_truth.assign(truth_ids.size(), -1);
  m.iou_of_detection.assign(masks.size(), 0.0);
  m.truth_area.assign(truth_ids.size(), 0);
  for (size_t i = 0; i < n; ++i) {
    const auto it = index_of_id.find(ids[i]);
    if (ids[i] != 0 && it != index_of_id.end()) ++m.truth_area[it->second];
  }
  // Candidate pairs from the overlap counts of each detection.
  std::vector<std::tuple<double, int, int>> pairs;  // (IoU, detection, truth)
  std::vector<int> overlap(truth_ids.size());
  for (size_t d = 0; d < masks.size(); ++d) {
    const graph::Mask& mask = *masks[d];
    if (mask.width != width || mask.height != height || mask.data.size() != n) {
      throw std::invalid_argument("detection " + std::to_string(d) + ": mask size " +
                                  std::to_string(mask.width) + "x" + std::to_string(mask.height) +
                                  " is not the truth's " + std::to_string(width) + "x" +
                                  std::to_string(height));
    }
    std::fill(overlap.begin(), overlap.end(), 0);
    int area = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!mask.data[i]) continue;
      ++area;
      const auto it = index_of_id.find(ids[i]);
      if (ids[i] != 0 && it != index_of_id.end()) ++overlap[it->second];
    }
    for (size_t t = 0; t < truth_ids.size(); ++t) {
      if (overlap[t] == 0) continue;
      const double iou = static_cast<double>(overlap[t]) / (area + m.truth_area[t] - overlap[t]);
      if (iou >= min_iou) pairs.emplace_back(iou, static_cast<int>(d), static_cast<int>(t));
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) > std::get<0>(b);
    return std::make_pair(std::get<1>(a), std::get<2>(a)) <
           std::make_pair(std::get<1>(b), std::get<2>(b));
  });
  for (const auto& [iou, d, t] : pairs) {
    if (m.truth_of_detection[d] >= 0 || m.detection_of_truth[t] >= 0) continue;
    m.truth_of_detection[d] = t;
    m.detection_of_truth[t] = d;
    m.iou_of_detection[d] = iou;
  }
  return m;
}

}  // namespace mqa::perception
