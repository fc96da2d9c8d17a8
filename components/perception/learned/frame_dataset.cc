#include "components/perception/learned/frame_dataset.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>

#include "components/common/random/random.h"
#include "simulation/dataset/dataset_format.h"

namespace mqa::perception {

namespace {

using nlohmann::json;

cv::Mat ReadImage(const std::string& path, int flags, int type) {
  cv::Mat m = cv::imread(path, flags);
  if (m.empty()) throw std::runtime_error(path + ": cannot read the image");
  if (m.type() != type) throw std::runtime_error(path + ": unexpected pixel type");
  return m;
}

}  // namespace

std::vector<LabelledFrame> LoadLabelledFrames(const std::vector<std::string>& dirs,
                                              const FrameDatasetOptions& options) {
  std::vector<LabelledFrame> frames;
  for (const std::string& dir : dirs) {
    const dataset::Manifest manifest = dataset::ReadManifest(dir);
    if (!manifest.complete) {
      throw std::invalid_argument("--data: " + dir + ": the dataset is not complete (manifest)");
    }
    std::set<int> scenes_with_frame0;
    for (const std::string& id : manifest.episodes) {
      const std::string ep_dir = dir + "/episodes/" + id + "/";
      const json ep = dataset::ReadJsonFile(ep_dir + "episode.json");
      const int scene = ep.at("scene_index").get<int>();
      for (const json& f : ep.at("frames")) {
        const int step = f.at("step").get<int>();
        if (step == 0 && options.unique_scene_frame0 && !scenes_with_frame0.insert(scene).second) {
          continue;
        }
        LabelledFrame lf;
        lf.dataset = dir;
        lf.episode_id = id;
        lf.scene_index = scene;
        lf.step = step;
        const cv::Mat bgr =
            ReadImage(ep_dir + f.at("rgb").get<std::string>(), cv::IMREAD_COLOR, CV_8UC3);
        cv::cvtColor(bgr, lf.rgb, cv::COLOR_BGR2RGB);
        lf.depth = dataset::DepthFromMillimetres(
            ReadImage(ep_dir + f.at("depth").get<std::string>(), cv::IMREAD_UNCHANGED, CV_16UC1));
        lf.ids = ReadImage(ep_dir + f.at("ids").get<std::string>(), cv::IMREAD_UNCHANGED, CV_16UC1);
        for (const json& o : f.at("truth").at("objects")) {
          lf.objects.push_back({o.at("id").get<int>(), o.at("category").get<std::string>(),
                                o.at("visible_fraction").get<double>()});
        }
        frames.push_back(std::move(lf));
        if (options.max_frames > 0 && static_cast<int>(frames.size()) >= options.max_frames) {
          return frames;
        }
      }
    }
  }
  return frames;
}

RgbdFrame ToRgbdFrame(const LabelledFrame& f) {
  RgbdFrame frame;
  frame.episode_id = f.episode_id;
  frame.step = f.step;
  frame.color_width = f.rgb.cols;
  frame.color_height = f.rgb.rows;
  frame.rgb.assign(f.rgb.datastart, f.rgb.dataend);
  frame.depth.width = f.depth.cols;
  frame.depth.height = f.depth.rows;
  frame.depth.data.resize(f.depth.total());
  const float* d = f.depth.ptr<float>();
  for (size_t i = 0; i < frame.depth.data.size(); ++i) {
    frame.depth.data[i] = d[i] > 0 ? d[i] : std::nanf("");
  }
  return frame;
}

std::vector<std::string> CategoriesOf(const std::vector<LabelledFrame>& frames) {
  std::set<std::string> names;
  for (const LabelledFrame& f : frames) {
    for (const ObjectLabel& o : f.objects) names.insert(o.category);
  }
  return {names.begin(), names.end()};
}

FrameSplit SplitByScene(const std::vector<LabelledFrame>& frames, double val_fraction,
                        uint64_t seed) {
  // Scenes in first-seen order, then a seeded Fisher-Yates shuffle.
  std::map<std::pair<std::string, int>, int> scene_of;
  std::vector<std::pair<std::string, int>> scenes;
  for (const LabelledFrame& f : frames) {
    const auto key = std::make_pair(f.dataset, f.scene_index);
    if (scene_of.emplace(key, static_cast<int>(scenes.size())).second) scenes.push_back(key);
  }
  std::vector<int> order(scenes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  Rng rng = Rng(seed).Fork("perception-val-split");
  for (size_t i = order.size(); i > 1; --i) {
    std::swap(order[i - 1],
              order[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(i) - 1))]);
  }
  int n_val = static_cast<int>(val_fraction * static_cast<double>(scenes.size()) + 0.5);
  if (val_fraction > 0 && scenes.size() >= 2) {
    n_val = std::clamp(n_val, 1, static_cast<int>(scenes.size()) - 1);
  } else {
    n_val = 0;
  }
  std::vector<bool> is_val(scenes.size(), false);
  for (int i = 0; i < n_val; ++i) is_val[order[i]] = true;
  FrameSplit split;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int s = scene_of.at({frames[i].dataset, frames[i].scene_index});
    (is_val[s] ? split.val : split.train).push_back(static_cast<int>(i));
  }
  return split;
}

}  // namespace mqa::perception
