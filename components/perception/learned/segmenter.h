#pragma once
// The trained RGB-D segmenter at inference time: loads a model file written by
// `mqa train perception` and turns one frame into SegmenterMaps
// (core/instance_grouping.h). No torch type appears here (pimpl), so including
// this header costs nothing; link mqa_segmenter.
//
// Model file: a torch serialize archive holding the network's parameters and
// buffers and a "meta" string (JSON: format "mqa-segmenter", version, categories,
// width, height, stride, base_channels, deep_channels when set, input encoding, and
// optionally the tuned grouping: centre_threshold, nms_radius, min_area_px, and "symmetries",
// the test-time views the grouping was tuned with, when more than 1).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/perception/core/instance_grouping.h"

namespace mqa::perception {

// The widest deep stage a model file or `--deep-channels` may name (SegmenterInfo).
inline constexpr int kMaxDeepChannels = 1024;

struct SegmenterInfo {
  std::vector<std::string> categories;  // semantic class k >= 1 is categories[k - 1]
  int width = 224, height = 224;        // the only input size
  int stride = 2;                       // instance maps' resolution = input / stride
  int base_channels = 16;
  // Width of the encoder's 1/8 stage (the 1/16 stage has twice it); 0: 4 x base_channels, as
  // every model before it. In the file as "deep_channels", written only when set.
  int deep_channels = 0;
  int version = 3;  // of the model file (segmenter_io.h; version 4 has stride 1)
  // 4: RGB and height; 5: plus the local relief (segmenter_input.h). In the file as
  // "input": "rgb-height-v1" or "rgb-height-relief-v1".
  int input_channels = 4;
  int64_t parameters = 0;
  // The grouping the model was tuned with (`mqa tune perception`; defaults otherwise).
  GroupingOptions grouping;
  // Test-time augmentation the grouping was tuned with: each frame goes through the network in
  // this many views, the symmetries of the square bin, and their maps are averaged
  // (SegmenterRunOptions): 1 (none), 2 (and its left-right mirror), 4 (also the up-down mirror
  // and the half turn) or 8 (also the quarter turns and the diagonal mirrors). In the file as
  // "symmetries", written only when more than 1.
  int symmetries = 1;
};

// 1, 2, 4 and 8: the test-time view counts a segmenter runs (SegmenterInfo::symmetries).
inline bool IsSegmenterSymmetryCount(int n) { return n == 1 || n == 2 || n == 4 || n == 8; }

// Writes `model_path` again with `grouping` and the test-time `symmetries` it was tuned with in
// its metadata (weights unchanged) to `out_path` (may be the same file). Throws
// std::runtime_error naming a file, std::invalid_argument for a symmetry count other than 1, 2,
// 4 or 8.
void WriteSegmenterGrouping(const std::string& model_path, const GroupingOptions& grouping,
                            int symmetries, const std::string& out_path);

class Segmenter {
 public:
  // Throws std::runtime_error naming `path` when it is missing, unreadable, not a
  // segmenter model or of an unknown version.
  static std::unique_ptr<Segmenter> Load(const std::string& path);
  ~Segmenter();

  const SegmenterInfo& info() const;
  // rgb: width * height * 3 bytes; depth: width * height metres (NaN / <= 0: none).
  // Fills every map of `maps` (resized only when the size changes; the network's own
  // tensors are allocated per call by torch).
  void Run(const uint8_t* rgb, const float* depth, SegmenterMaps& maps);
  // Test-time augmentation: the number of views of each frame whose maps are averaged
  // (SegmenterInfo::symmetries); the model file's count unless set. 0 restores the model's;
  // throws std::invalid_argument for anything but 0, 1, 2, 4 and 8.
  void set_symmetries(int n);
  int symmetries() const { return symmetries_; }
  // Every class's probability in SegmenterMaps::semantic_prob (for ApplySemanticBias; a
  // 3.4 MB copy a frame at 16 categories); off by default.
  void set_keep_probabilities(bool on) { keep_probabilities_ = on; }

 private:
  struct Impl;
  explicit Segmenter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  int symmetries_ = 1;
  bool keep_probabilities_ = false;
};

}  // namespace mqa::perception
