#include "components/cli/push_command.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "components/cli/cli_args.h"
#include "simulation/robot/world_push.h"

namespace mqa::cli {
namespace {

constexpr const char* kUsage =
    "usage: mqa sim push --seed N --difficulty easy|hard --x X --y Y --dir D --out DIR\n"
    "                    [--stop] [--catalogue PATH] [--scale K]\n";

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
  try {
    const CliArgs a(
        args, {"--seed", "--difficulty", "--x", "--y", "--dir", "--out", "--catalogue", "--scale"},
        {"--stop", "--help"});
    if (a.Has("--help")) {
      std::cout << kUsage;
      return 0;
    }
    for (const char* required : {"--x", "--y", "--dir", "--out"}) {
      if (!a.Has(required) && !(a.Has("--stop") && std::string(required) != "--out")) {
        throw std::invalid_argument(std::string(required) + " is required");
      }
    }
    seed = static_cast<uint64_t>(a.GetInt("--seed", 0, 0, INT64_MAX));
    difficulty = sim::ParseDifficulty(a.Get("--difficulty", "easy"));
    // Range checks are the planner's (rejections with reasons); only the int type here.
    cmd.grid_x = static_cast<int>(a.GetInt("--x", 0, -1000000, 1000000));
    cmd.grid_y = static_cast<int>(a.GetInt("--y", 0, -1000000, 1000000));
    cmd.direction = static_cast<int>(a.GetInt("--dir", 0, -1000000, 1000000));
    cmd.stop = a.Has("--stop");
    out_dir = a.Get("--out", "");
    catalogue = a.Get("--catalogue", "");
    scale = static_cast<int>(a.GetInt("--scale", 3, 1, 8));
  } catch (const std::exception& e) {
    std::cerr << "mqa sim push: " << e.what() << "\n" << kUsage;
    return 2;
  }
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
    return out.accepted ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "mqa sim push: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mqa::cli
