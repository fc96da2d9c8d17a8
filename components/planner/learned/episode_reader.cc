#include "components/planner/learned/episode_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace mqa::planner::learned {
namespace {
namespace fs = std::filesystem;

int GridValue(const nlohmann::json& a, const char* key, int limit, const std::string& file) {
  const int v = a.value(key, 0);
  if (v < 0 || v >= limit)
    throw std::runtime_error(file + ": action " + key + " " + std::to_string(v) +
                             " is outside 0.." + std::to_string(limit - 1));
  return v;
}

PlannerEpisode ReadEpisode(const fs::path& dir, const std::string& data_dir) {
  const std::string file = (dir / "episode.json").string();
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(file + ": corrupt JSON: " + e.what());
  }
  PlannerEpisode ep;
  try {
    ep.id = j.at("id").get<std::string>();
    ep.dir = dir.string();
    ep.scene_key = data_dir + "#" + std::to_string(j.at("scene_index").get<int>());
    ep.question_type = j.at("question").value("type", "");
    ep.question_text = j.at("question").at("text").get<std::string>();
    const auto& args = j.at("question").value("args", nlohmann::json::array());
    if (args.size() > 0) ep.question_a = args[0].get<std::string>();
    if (args.size() > 1) ep.question_b = args[1].get<std::string>();
    for (const auto& f : j.at("frames")) {
      ep.rgb_paths.push_back((dir / f.at("rgb").get<std::string>()).string());
      ep.depth_paths.push_back((dir / f.at("depth").get<std::string>()).string());
      // What the ground-truth backend reports: every object with a visible pixel.
      std::vector<SeenBox> boxes;
      if (f.contains("truth")) {
        for (const auto& o : f.at("truth").at("objects")) {
          if (o.value("visible_pixels", 0) <= 0) continue;
          const auto& bb = o.at("bbox");
          boxes.push_back({o.at("category").get<std::string>(), bb.at(0).get<int>(),
                           bb.at(1).get<int>(), bb.at(2).get<int>(), bb.at(3).get<int>(),
                           o.value("visible_fraction", 0.0)});
        }
      }
      ep.boxes.push_back(std::move(boxes));
    }
    for (const auto& a : j.at("actions")) {
      PlannerAction act;
      act.stop = a.value("stop", false);
      if (!act.stop) {
        act.grid_x = GridValue(a, "grid_x", kGridCells, file);
        act.grid_y = GridValue(a, "grid_y", kGridCells, file);
        act.direction = GridValue(a, "direction", kDirections, file);
      }
      ep.actions.push_back(act);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(file + ": missing or bad field: " + e.what());
  }
  if (ep.actions.empty() || !ep.actions.back().stop)
    throw std::runtime_error(file + ": actions must end with a stop");
  if (ep.actions.size() != ep.rgb_paths.size())
    throw std::runtime_error(file + ": frames (" + std::to_string(ep.rgb_paths.size()) +
                             ") and actions (" + std::to_string(ep.actions.size()) +
                             ") differ in number");
  return ep;
}

}  // namespace

std::vector<PlannerEpisode> ReadPlannerEpisodes(const std::string& data_dir) {
  const fs::path episodes = fs::path(data_dir) / "episodes";
  if (!fs::is_directory(data_dir))
    throw std::invalid_argument("--data: '" + data_dir + "' is not a directory");
  std::vector<fs::path> dirs;
  if (fs::is_directory(episodes)) {
    for (const auto& e : fs::directory_iterator(episodes)) {
      const std::string name = e.path().filename().string();
      if (!e.is_directory() || name.rfind(".tmp-", 0) == 0) continue;
      if (fs::exists(e.path() / "episode.json")) dirs.push_back(e.path());
    }
  }
  if (dirs.empty())
    throw std::invalid_argument("--data: '" + data_dir +
                                "' holds no episode (expected DIR/episodes/*/episode.json)");
  std::sort(dirs.begin(), dirs.end());
  std::vector<PlannerEpisode> out;
  out.reserve(dirs.size());
  for (const auto& d : dirs) out.push_back(ReadEpisode(d, data_dir));
  return out;
}

std::vector<PlannerEpisode> ReadPlannerEpisodes(const std::vector<std::string>& data_dirs) {
  if (data_dirs.empty()) throw std::invalid_argument("--data: no dataset directory given");
  std::vector<PlannerEpisode> out;
  for (const std::string& d : data_dirs) {
    auto part = ReadPlannerEpisodes(d);
    out.insert(out.end(), std::make_move_iterator(part.begin()),
               std::make_move_iterator(part.end()));
  }
  return out;
}

std::vector<std::string> SplitCommaList(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    if (end > start) out.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::vector<float> FrameFeatures(const cv::Mat& rgb, const cv::Mat& depth_m, int size) {
  if (size <= 0) throw std::invalid_argument("image size must be positive");
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw std::invalid_argument("frame rgb: expected an 8-bit 3-channel image");
  if (depth_m.empty() || depth_m.type() != CV_32FC1 || depth_m.size() != rgb.size())
    throw std::invalid_argument("frame depth: expected a float image of the rgb's size");
  cv::Mat rgb_small, height(depth_m.size(), CV_32FC1), height_small;
  cv::resize(rgb, rgb_small, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  for (int r = 0; r < depth_m.rows; ++r) {
    const float* d = depth_m.ptr<float>(r);
    float* h = height.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; ++c) h[c] = d[c] > 0.f ? (1.0f - d[c]) * 5.0f : 0.f;
  }
  cv::resize(height, height_small, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  std::vector<float> out(static_cast<size_t>(kImageChannels) * size * size);
  const size_t plane = static_cast<size_t>(size) * size;
  for (int r = 0; r < size; ++r) {
    const cv::Vec3b* p = rgb_small.ptr<cv::Vec3b>(r);
    const float* h = height_small.ptr<float>(r);
    for (int c = 0; c < size; ++c) {
      const size_t i = static_cast<size_t>(r) * size + c;
      for (int ch = 0; ch < 3; ++ch) out[ch * plane + i] = p[c][ch] / 255.0f - 0.5f;
      out[3 * plane + i] = h[c];
    }
  }
  return out;
}

std::vector<float> QuestionChannels(const std::vector<SeenBox>& boxes, const std::string& a,
                                    const std::string& b, int image_px, int size) {
  if (size <= 0 || image_px <= 0) throw std::invalid_argument("image size must be positive");
  std::vector<float> out(static_cast<size_t>(kQuestionChannels) * size * size, 0.f);
  const size_t plane = static_cast<size_t>(size) * size;
  const double scale = static_cast<double>(size) / image_px;
  for (const SeenBox& box : boxes) {
    if (box.w <= 0 || box.h <= 0) continue;
    // The cells the box covers (at least one).
    const int c0 = std::clamp(static_cast<int>(std::floor(box.x * scale)), 0, size - 1);
    const int r0 = std::clamp(static_cast<int>(std::floor(box.y * scale)), 0, size - 1);
    const int c1 =
        std::clamp(static_cast<int>(std::ceil((box.x + box.w) * scale)) - 1, c0, size - 1);
    const int r1 =
        std::clamp(static_cast<int>(std::ceil((box.y + box.h) * scale)) - 1, r0, size - 1);
    const float vis = static_cast<float>(std::clamp(box.visible_fraction, 0.0, 1.0));
    const float values[kQuestionChannels] = {
        box.category == a ? vis : 0.f, !b.empty() && box.category == b ? vis : 0.f, 1.f - vis};
    for (int ch = 0; ch < kQuestionChannels; ++ch) {
      if (values[ch] <= 0.f) continue;
      for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c) {
          float& v = out[ch * plane + static_cast<size_t>(r) * size + c];
          v = std::max(v, values[ch]);
        }
    }
  }
  return out;
}

std::vector<float> LoadFrameFeatures(const std::string& rgb_path, const std::string& depth_path,
                                     int size) {
  cv::Mat bgr = cv::imread(rgb_path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw std::runtime_error(rgb_path + ": missing or unreadable image");
  cv::Mat depth_mm = cv::imread(depth_path, cv::IMREAD_ANYDEPTH);
  if (depth_mm.empty()) throw std::runtime_error(depth_path + ": missing or unreadable image");
  if (depth_mm.type() != CV_16UC1)
    throw std::runtime_error(depth_path + ": expected a 16-bit depth image in millimetres");
  cv::Mat rgb, depth_m;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  depth_mm.convertTo(depth_m, CV_32FC1, 0.001);
  if (depth_m.size() != rgb.size())
    throw std::runtime_error(depth_path + ": size differs from " + rgb_path);
  return FrameFeatures(rgb, depth_m, size);
}

}  // namespace mqa::planner::learned
