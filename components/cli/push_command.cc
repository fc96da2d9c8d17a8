#include "components/cli/push_command.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "components/cli/cli11_parse.h"
#include "simulation/robot/world_push.h"

namespace mqa::cli {
namespace {

cv::Mat ToBgr(const sim::ColorImage& rgb, int scale) {
  cv::Mat m(rgb.height, rgb.width, CV_8UC3, const_cast<sim::Rgb8*>(rgb.data.data()));
  cv::Mat bgr, big;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  cv::resize(bgr, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  return big;
}

cv::Point2d PixelOf(const sim::CameraModel& cam, const Eigen::Vector3d& p_W, int scale) {
  const sim::PixelDepth px = cam.Project(p_W);
  return {(px.u + 0.5) * scale - 0.5, (px.v + 0.5) * scale - 0.5};
}

void Draw(cv::Mat* img, const robot::PushOutcome& out, const robot::PushPlanner& planner,
          const robot::PushCommand& cmd, int scale) {
  const auto to_int = [](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  };
  const Eigen::Vector2i cell = planner.CellPixel(cmd.grid_x, cmd.grid_y);
  const cv::Point c((cell.x() * scale) + scale / 2, (cell.y() * scale) + scale / 2);
  if (cmd.stop) return;
  if (!out.accepted) {
    const int r = 4 * scale;
    cv::line(*img, c + cv::Point(-r, -r), c + cv::Point(r, r), cv::Scalar(0, 0, 255), 2);
    cv::line(*img, c + cv::Point(-r, r), c + cv::Point(r, -r), cv::Scalar(0, 0, 255), 2);
    return;
  }
  const cv::Point a = to_int(PixelOf(planner.camera(), out.plan.p_WT_start, scale));
  const cv::Point b = to_int(PixelOf(planner.camera(), out.plan.p_WT_end, scale));
  cv::circle(*img, a, static_cast<int>(std::lround(3.7 * scale)), cv::Scalar(255, 255, 255), 1,
             cv::LINE_AA);
  cv::arrowedLine(*img, a, b, cv::Scalar(0, 0, 0), 4, cv::LINE_AA, 0, 0.15);
  cv::arrowedLine(*img, a, b, cv::Scalar(0, 255, 255), 2, cv::LINE_AA, 0, 0.15);
}

void Write(const std::string& path, const cv::Mat& img) {
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int RunPushCommand(const std::vector<std::string>& args) {
  robot::PushCommand cmd;
  uint64_t seed = 0;
  sim::Difficulty difficulty = sim::Difficulty::kEasy;
  std::string out_dir, catalogue;
  int scale = 3;
  std::string difficulty_name = "easy";
  CLI::App app{"mqa sim push: one push in a seeded scene, pictures before and after",
               "mqa sim push"};
  app.add_option("--seed", seed, "scene seed")->check(CLI::Range(uint64_t{0}, uint64_t{INT64_MAX}));
  app.add_option("--difficulty", difficulty_name, "easy | hard")
      ->check(CLI::IsMember({"easy", "hard"}));
  // The grid is 28 x 28 cells and directions 0..7; a cell inside the grid but outside the
  // bin is the planner's to reject (with its reason, exit 1).
  CLI::Option* x = app.add_option("--x", cmd.grid_x, "grid column 0..27")->check(CLI::Range(0, 27));
  CLI::Option* y = app.add_option("--y", cmd.grid_y, "grid row 0..27")->check(CLI::Range(0, 27));
  CLI::Option* dir = app.add_option("--dir", cmd.direction, "direction 0..7 (0 = +u of the image)")
                         ->check(CLI::Range(0, 7));
  app.add_flag("--stop", cmd.stop, "a stop command instead of a push (no --x/--y/--dir)")
      ->excludes(x)
      ->excludes(y)
      ->excludes(dir);
  app.add_option("--out", out_dir, "output directory (before.png, after.png, push.json)")
      ->required();
  app.add_option("--catalogue", catalogue, "object catalogue YAML (default deploy/catalogue.yaml)");
  app.add_option("--scale", scale, "picture pixels per image pixel")->check(CLI::Range(1, 8));
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  if (!cmd.stop && (x->count() == 0 || y->count() == 0 || dir->count() == 0)) {
    std::cerr << "mqa sim push: --x, --y and --dir are required (or --stop)\n"
                 "Run with --help for more information.\n";
    return 2;
  }
  difficulty = sim::ParseDifficulty(difficulty_name);
  try {
    std::filesystem::create_directories(out_dir);
    sim::WorldOptions wo;
    wo.catalogue_path = catalogue;
    sim::World world(wo);
    const sim::ResetStats reset = world.Reset(seed, difficulty);
    sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
    robot::WorldPusher pusher(world, renderer, robot::MakeDefaultPushPlanner());
    pusher.SyncScene();
    sim::RenderedFrame before, after;
    pusher.Render(&before);
    const robot::PushOutcome out = pusher.Push(cmd);
    pusher.Render(&after);

    cv::Mat b = ToBgr(before.rgb, scale), f = ToBgr(after.rgb, scale);
    Draw(&b, out, pusher.planner(), cmd, scale);
    Draw(&f, out, pusher.planner(), cmd, scale);
    Write(out_dir + "/before.png", b);
    Write(out_dir + "/after.png", f);

    nlohmann::json j;
    j["seed"] = seed;
    j["difficulty"] = sim::DifficultyName(difficulty);
    j["objects"] = reset.num_objects;
    j["command"] = {{"grid_x", cmd.grid_x},
                    {"grid_y", cmd.grid_y},
                    {"direction", cmd.direction},
                    {"stop", cmd.stop}};
    j["accepted"] = out.accepted;
    j["reject_code"] = static_cast<int>(out.code);
    j["reason"] = out.reason;
    j["moved_ids"] = out.moved_ids;
    const auto vec = [](const Eigen::Vector3d& p) {
      return std::vector<double>{p.x(), p.y(), p.z()};
    };
    if (out.accepted && !out.plan.stop) {
      j["p_WT_start_m"] = vec(out.plan.p_WT_start);
      j["p_WT_end_m"] = vec(out.plan.p_WT_end);
      j["push_length_m"] = out.plan.push_length_m;
      j["trajectory_points"] = out.plan.joint_trajectory.points.size();
      j["trajectory_duration_s"] = out.plan.joint_trajectory.duration_s();
      j["executed_path_duration_s"] =
          out.executed_path.empty() ? 0.0 : out.executed_path.back().t_s;
    }
    j["timings_s"] = {{"plan", out.timings.plan_s},
                      {"execute", out.timings.execute_s},
                      {"total", out.timings.total_s}};
    std::ofstream(out_dir + "/push.json") << j.dump(2) << "\n";

    std::cout << "seed " << seed << " " << sim::DifficultyName(difficulty) << ", "
              << reset.num_objects << " objects\n";
    if (out.accepted) {
      std::cout << (cmd.stop ? "stop acknowledged" : "pushed") << "; moved ids:";
      for (int id : out.moved_ids) std::cout << " " << id;
      std::cout << "\n";
    } else {
      std::cout << "rejected (" << robot::ToString(out.code) << ", code "
                << static_cast<int>(out.code) << "): " << out.reason << "\n";
    }
    std::cout << "plan " << out.timings.plan_s * 1e3 << " ms, execute "
              << out.timings.execute_s * 1e3 << " ms; wrote " << out_dir
              << "/{before,after}.png, push.json\n";
    return out.accepted ? 0 : 1;  // 1: rejected by the system (README, exit codes)
  } catch (const std::exception& e) {
    std::cerr << "mqa sim push: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mqa::cli
