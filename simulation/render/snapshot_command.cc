#include "simulation/render/snapshot_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "components/cli/cli11_parse.h"
#include "components/common/random/random.h"
#include "simulation/catalogue/catalogue.h"
#include "simulation/ground_truth/ground_truth_calculator.h"
#include "simulation/ground_truth/ground_truth_json.h"
#include "simulation/world/world.h"

namespace mqa::sim {
namespace {

constexpr double kCell = 0.005;  // height map cell (m)
constexpr int kGrid = 100;       // 0.5 m / kCell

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

SnapshotScene MakePreviewScene(const Catalogue& catalogue, uint64_t seed,
                               const std::string& difficulty) {
  const bool hard = difficulty == "hard";
  if (!hard && difficulty != "easy") {
    throw std::invalid_argument("difficulty: '" + difficulty + "' is not easy or hard");
  }
  Rng rng = Rng(seed).Fork("preview_scene");
  const int count = static_cast<int>(hard ? rng.UniformInt(20, 30) : rng.UniformInt(8, 14));
  const auto& categories = catalogue.categories();
  if (categories.empty()) throw std::invalid_argument("catalogue: no categories");
  std::vector<double> height(kGrid * kGrid, 0.0);  // top of the pile per cell (m)
  auto cell = [](double c) {
    return std::clamp(int(std::floor((c + 0.25) / kCell)), 0, kGrid - 1);
  };
  SnapshotScene scene;
  for (int id = 1; id <= count; ++id) {
    Rng item = rng.Fork(uint64_t(id));
    const std::string& name = categories[item.UniformInt(0, int64_t(categories.size()) - 1)].name;
    ObjectGeometry object = catalogue.Instantiate(name, item, id);
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.linear() = catalogue.SampleRestRotation(name, item);
    const Eigen::Matrix3d Rt = X_WO.linear().transpose();
    const Eigen::Vector3d half = object.half_extents_m;
    const Eigen::Vector3d ext = X_WO.linear().cwiseAbs() * half;  // world-axis half extents
    const double spread = hard ? 0.21 : 0.24;
    const double lim_x = std::max(0.0, std::min(spread, 0.25 - ext.x() - 0.005));
    const double lim_y = std::max(0.0, std::min(spread, 0.25 - ext.y() - 0.005));
    // Does the vertical line through cell (i, j) cross the bounding box centred at (x, y)?
    auto covers = [&](double x, double y, int i, int j) {
      const Eigen::Vector3d o =
          Rt * Eigen::Vector3d((i + 0.5) * kCell - 0.25 - x, (j + 0.5) * kCell - 0.25 - y, 0.0);
      const Eigen::Vector3d d = Rt.col(2);
      double lo = -1e9, hi = 1e9;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-9) {
          if (std::abs(o[a]) > half[a]) return false;
          continue;
        }
        const double t1 = (-half[a] - o[a]) / d[a], t2 = (half[a] - o[a]) / d[a];
        lo = std::max(lo, std::min(t1, t2));
        hi = std::min(hi, std::max(t1, t2));
      }
      return lo <= hi;
    };
    auto for_cells = [&](double x, double y, auto&& f) {
      for (int j = cell(y - ext.y()); j <= cell(y + ext.y()); ++j)
        for (int i = cell(x - ext.x()); i <= cell(x + ext.x()); ++i)
          if (covers(x, y, i, j)) f(height[j * kGrid + i]);
    };
    // Drop at the lowest of a few candidate spots: easy tries many (little
    // stacking), hard few over the centre (objects pile up).
    double best_x = 0.0, best_y = 0.0, best = 1e9;
    for (int c = 0; c < (hard ? 5 : 12); ++c) {
      const double x = item.Uniform(-lim_x, lim_x), y = item.Uniform(-lim_y, lim_y);
      double base = 0.0;
      for_cells(x, y, [&](double h) { base = std::max(base, h); });
      if (base < best) {
        best = base;
        best_x = x;
        best_y = y;
      }
    }
    X_WO.translation() = Eigen::Vector3d(best_x, best_y, best + ext.z());
    for_cells(best_x, best_y, [&](double& h) { h = best + 2 * ext.z(); });
    scene.objects.push_back(std::move(object));
    scene.X_WO.push_back(X_WO);
  }
  return scene;
}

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
