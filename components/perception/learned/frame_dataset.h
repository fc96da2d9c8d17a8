#pragma once
// Labelled RGB-D frames for training and evaluating the segmenter, read from
// datasets made by `mqa dataset generate` (simulation/dataset/FORMAT.md, versions
// 1 and 2): rgb_k.png, depth_k.png (mm), ids_k.png and the frame's truth objects.
// Pure C++ with OpenCV (no torch).
//
// A scene's frame 0 is the same for every question of the scene, so it is read
// once (from the scene's first episode); frames after pushes are read from every
// episode. Frames come out in (dataset, episode, step) order.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "components/perception/core/detector.h"

namespace mqa::perception {

struct ObjectLabel {
  int id = 0;  // value in the ids image
  std::string category;
  double visible_fraction = 0;
};

struct LabelledFrame {
  std::string dataset;     // the directory it came from
  std::string episode_id;  // "s000012_q3"
  int scene_index = 0;
  int step = 0;
  cv::Mat rgb;    // CV_8UC3, R G B order
  cv::Mat depth;  // CV_32FC1 metres along the optical axis, 0 = no return
  cv::Mat ids;    // CV_16UC1 instance ids, 0 = background
  std::vector<ObjectLabel> objects;
};

struct FrameDatasetOptions {
  int max_frames = 0;  // 0 = all
  bool unique_scene_frame0 = true;
};

// Throws std::invalid_argument naming the directory when it is not a complete
// dataset, and std::runtime_error naming the file when a frame cannot be read.
std::vector<LabelledFrame> LoadLabelledFrames(const std::vector<std::string>& dirs,
                                              const FrameDatasetOptions& options = {});

// The frame as a detector takes it (rgb8 + 32FC1; a depth of 0, no return, becomes NaN).
RgbdFrame ToRgbdFrame(const LabelledFrame& frame);

// The sorted union of the categories in `frames`.
std::vector<std::string> CategoriesOf(const std::vector<LabelledFrame>& frames);

// Splits frame indices by scene (dataset + scene index), deterministically from
// `seed`: about `val_fraction` of the scenes go to validation (at least one when
// val_fraction > 0 and there are two or more; none when val_fraction is 0).
struct FrameSplit {
  std::vector<int> train, val;
};
FrameSplit SplitByScene(const std::vector<LabelledFrame>& frames, double val_fraction,
                        uint64_t seed);

}  // namespace mqa::perception
