#pragma once
// The trained RGB-D segmenter at inference time: loads a model file written by
// `mqa train perception` and turns one frame into SegmenterMaps
// (core/instance_grouping.h). No torch type appears here (pimpl), so including
// this header costs nothing; link mqa_segmenter.
//
// Model file: a torch serialize archive holding the network's parameters and
// buffers and a "meta" string (JSON: format "mqa-segmenter", version, categories,
// width, height, stride, base_channels, deep_channels when set, input encoding, and
// optionally the tuned grouping: centre_threshold, nms_radius, min_area_px).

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
};

// Writes `model_path` again with `grouping` in its metadata (weights unchanged) to
// `out_path` (may be the same file). Throws std::runtime_error naming a file.
void WriteSegmenterGrouping(const std::string& model_path, const GroupingOptions& grouping,
                            const std::string& out_path);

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
  // Test-time augmentation: each frame and its mirror image, maps averaged (segmenter_io.h,
  // RunSegmenterNet); off by default.
  void set_flip_average(bool on) { flip_average_ = on; }
  bool flip_average() const { return flip_average_; }
  // Every class's probability in SegmenterMaps::semantic_prob (for ApplySemanticBias; a
  // 3.4 MB copy a frame at 16 categories); off by default.
  void set_keep_probabilities(bool on) { keep_probabilities_ = on; }

 private:
  struct Impl;
  explicit Segmenter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  bool flip_average_ = false;
  bool keep_probabilities_ = false;
};

}  // namespace mqa::perception
