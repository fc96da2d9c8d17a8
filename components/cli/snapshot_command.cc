#include "components/cli/snapshot_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "components/cli/cli11_parse.h"
#include "components/common/catalogue/catalogue.h"
#include "components/common/geometry/pose_json.h"
#include "simulation/ground_truth/ground_truth_calculator.h"
#include "simulation/ground_truth/ground_truth_json.h"
#include "simulation/world/world.h"

namespace mqa::sim {
namespace {

void WritePng(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw std::runtime_error("snapshot: cannot write " + path);
}

// A distinct, stable colour per id (golden-ratio hue steps).
cv::Vec3b IdColor(uint16_t id) {
  if (id == 0) return {0, 0, 0};
  const double hue = std::fmod(id * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 200 + (id * 37) % 56, 255 - (id * 53) % 70));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

}  // namespace

void WriteSnapshot(const SnapshotScene& scene, uint64_t seed, const std::string& difficulty,
                   const std::string& out_dir, const SnapshotInfo& snapshot,
                   const RendererOptions& options) {
  std::filesystem::create_directories(out_dir);
  const CameraModel camera = CameraModel::DefaultTopDown();
  Renderer renderer(camera, options);
  renderer.SetObjects(scene.objects);
  RenderedFrame frame;
  Silhouettes silhouettes;
  const GroundTruthCalculator calculator;
  const FrameTruth truth =
      calculator.RenderAndCalc(&renderer, scene.objects, scene.X_WO, &frame, &silhouettes);
  const int w = camera.width(), h = camera.height();

  cv::Mat rgb(h, w, CV_8UC3, frame.rgb.data.data());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  WritePng(out_dir + "/rgb.png", bgr);

  // Colour range: from the nearest surface (at most 0.9 m) to just below the floor.
  double near_m = 0.9;
  for (float z : frame.depth_m.data)
    if (std::isfinite(z)) near_m = std::min(near_m, double(z));
  const double kNear = near_m, kFar = 1.02;
  cv::Mat depth8(h, w, CV_8UC1), depth_mm(h, w, CV_16UC1), invalid(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float z = frame.depth_m.at(u, v);
      const bool ok = std::isfinite(z) && z > 0;
      const double t = ok ? std::clamp((z - kNear) / (kFar - kNear), 0.0, 1.0) : 0.0;
      depth8.at<uint8_t>(v, u) = static_cast<uint8_t>(std::lround(255.0 * (1.0 - t)));
      depth_mm.at<uint16_t>(v, u) = ok ? static_cast<uint16_t>(std::lround(z * 1000.0)) : 0;
      invalid.at<uint8_t>(v, u) = ok ? 0 : 255;
    }
  }
  cv::Mat depth_color;
  cv::applyColorMap(depth8, depth_color, cv::COLORMAP_TURBO);
  depth_color.setTo(cv::Scalar(0, 0, 0), invalid);
  WritePng(out_dir + "/depth.png", depth_color);
  WritePng(out_dir + "/depth_mm.png", depth_mm);

  cv::Mat instances(h, w, CV_8UC3);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) instances.at<cv::Vec3b>(v, u) = IdColor(frame.ids.at(u, v));
  WritePng(out_dir + "/instances.png", instances);

  const CameraInfoArrays info = camera.CameraInfo();
  nlohmann::json json = FrameTruthToJson(truth);
  json["seed"] = seed;
  json["difficulty"] = difficulty;
  json["scene_source"] = snapshot.scene_source;
  json["settled"] = snapshot.settled;
  json["sim_time_s"] = snapshot.sim_time_s;
  json["camera_info"] = {{"width", info.width},
                         {"height", info.height},
                         {"K", info.K},
                         {"D", info.D},
                         {"R", info.R},
                         {"P", info.P},
                         {"X_WC", PoseToJson(camera.X_WC())}};
  std::ofstream out(out_dir + "/ground_truth.json");
  out << json.dump(2) << "\n";
  if (!out) throw std::runtime_error("snapshot: cannot write " + out_dir + "/ground_truth.json");
  if (!snapshot.scene_json.empty()) {
    std::ofstream scene_out(out_dir + "/scene.json");
    scene_out << snapshot.scene_json << "\n";
    if (!scene_out) throw std::runtime_error("snapshot: cannot write " + out_dir + "/scene.json");
  }
}

}  // namespace mqa::sim

namespace mqa::cli {

int RunSnapshotCommand(const std::vector<std::string>& args) {
  uint64_t seed = 0;
  std::string difficulty, out_dir, catalogue_path;
  CLI::App app{"mqa sim snapshot: a seeded settled scene's images and ground truth",
               "mqa sim snapshot"};
  app.add_option("--seed", seed, "scene seed")
      ->required()
      ->check(CLI::Range(uint64_t{0}, uint64_t{INT64_MAX}));
  app.add_option("--difficulty", difficulty, "easy | hard")
      ->required()
      ->check(CLI::IsMember({"easy", "hard"}));
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--catalogue", catalogue_path, "object catalogue YAML (default the shipped one)");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  try {
    sim::WorldOptions options;
    options.catalogue_path = catalogue_path;
    sim::World world(options);
    const sim::ResetStats reset = world.Reset(seed, sim::ParseDifficulty(difficulty));
    const sim::SnapshotScene scene{world.objects(), world.CalcPoses()};
    sim::SnapshotInfo info;
    info.scene_source = "world";
    info.settled = reset.settled;
    info.sim_time_s = reset.sim_time_s;
    info.scene_json = world.ExportSceneJson();
    sim::WriteSnapshot(scene, seed, difficulty, out_dir, info);
    std::cout << "wrote " << out_dir
              << "/{rgb,depth,depth_mm,instances}.png, ground_truth.json and scene.json ("
              << scene.objects.size() << " objects, " << (reset.settled ? "settled" : "NOT settled")
              << " after " << reset.sim_time_s << " s simulated, " << reset.wall_time_s
              << " s wall)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mqa sim snapshot: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mqa::cli
