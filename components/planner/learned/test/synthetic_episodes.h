#pragma once
// Tiny learnable episodes in the dataset format (simulation/dataset/FORMAT.md) for the learned
// planner's tests: a bright raised square at the cell the oracle pushes, pushed along +u for a
// question about a key and -u for one about a pen; the last frame is empty and the oracle stops.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "components/common/random/random.h"

namespace mqa::planner::learned::testing {

// A fresh, empty directory TempDir()/<test>/<name>.
inline std::string FreshDir(const std::string& test, const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + test + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The message of the E that f() throws, or "(no exception)".
template <typename E, typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no exception)";
}

inline void WriteFrame(const std::filesystem::path& dir, int k, int gx, int gy, bool square) {
  cv::Mat bgr(224, 224, CV_8UC3, cv::Scalar(60, 60, 60));
  cv::Mat depth(224, 224, CV_16UC1, cv::Scalar(1000));
  if (square) {
    const cv::Rect r(8 * gx + 4 - 12, 8 * gy + 4 - 12, 24, 24);
    cv::rectangle(bgr, r, cv::Scalar(40, 200, 250), cv::FILLED);
    cv::rectangle(depth, r, cv::Scalar(900), cv::FILLED);
  }
  cv::imwrite((dir / ("rgb_" + std::to_string(k) + ".png")).string(), bgr);
  cv::imwrite((dir / ("depth_" + std::to_string(k) + ".png")).string(), depth);
}

// `episodes` episodes, one per scene, each 1..2 pushes then a stop.
inline void WriteSyntheticDataset(const std::string& out, int episodes, uint64_t seed) {
  namespace fs = std::filesystem;
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    char id[32];
    std::snprintf(id, sizeof id, "s%06d_q0", e);
    const fs::path dir = fs::path(out) / "episodes" / id;
    fs::create_directories(dir);
    const bool key = rng.Bernoulli(0.5);
    const int pushes = static_cast<int>(rng.UniformInt(1, 2));
    nlohmann::json actions = nlohmann::json::array(), frames = nlohmann::json::array();
    for (int k = 0; k <= pushes; ++k) {
      const bool push = k < pushes;
      const int gx = static_cast<int>(rng.UniformInt(3, 24)),
                gy = static_cast<int>(rng.UniformInt(3, 24));
      WriteFrame(dir, k, gx, gy, push);
      frames.push_back({{"step", k},
                        {"rgb", "rgb_" + std::to_string(k) + ".png"},
                        {"depth", "depth_" + std::to_string(k) + ".png"}});
      if (push)
        actions.push_back(
            {{"grid_x", gx}, {"grid_y", gy}, {"direction", key ? 0 : 4}, {"stop", false}});
      else
        actions.push_back({{"grid_x", 0}, {"grid_y", 0}, {"direction", 0}, {"stop", true}});
    }
    nlohmann::json j = {
        {"format", "mqa-episode"},
        {"version", 1},
        {"id", id},
        {"scene_index", e},
        {"question",
         {{"type", "EXIST"},
          {"text", key ? "Is there a key in the bin?" : "Is there a pen in the bin?"}}},
        {"actions", actions},
        {"frames", frames}};
    std::ofstream(dir / "episode.json") << j.dump(1);
  }
}

}  // namespace mqa::planner::learned::testing
