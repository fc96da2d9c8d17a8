#include "simulation/robot/push_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "components/common/random/random.h"
#include "simulation/robot/world_push.h"

namespace mqa::robot {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Line(const char* name, const TimingStats& s) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%-26s median %9.3f ms  p90 %9.3f ms  max %9.3f ms  (n=%d)\n",
                name, s.median_s * 1e3, s.p90_s * 1e3, s.max_s * 1e3, s.count);
  return buf;
}

}  // namespace

TimingStats Summarize(std::vector<double> v) {
  TimingStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto at = [&v](double q) {
    const double idx = q * (static_cast<double>(v.size()) - 1);
    const size_t lo = static_cast<size_t>(idx);
    const size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  s.median_s = at(0.5);
  s.p90_s = at(0.9);
  s.max_s = v.back();
  return s;
}

PlannerBench BenchPlanner(int samples) {
  const PushPlanner planner = MakeDefaultPushPlanner();
  const Kinematics& kin = planner.kinematics();
  Rng rng(2024);
  std::vector<double> ik, path, plan;
  const sim::DepthImage floor(224, 224, 1.0f);
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector3d p(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2),
                            rng.Uniform(0.005, 0.2));
    auto t0 = Clock::now();
    const IkResult r = kin.SolveToolDown(p, planner.q_home());
    ik.push_back(Since(t0));
    (void)r;
    std::vector<Eigen::Vector3d> line;
    const double a = rng.Uniform(0, 2 * M_PI);
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0);
    const Eigen::Vector3d s(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), 0.01);
    for (int i = 0; i <= 80; ++i) line.push_back(s + d * (0.15 * i / 80.0));
    t0 = Clock::now();
    const IkPathResult pr = kin.SolveToolDownPath(line, planner.q_home());
    path.push_back(Since(t0));
    (void)pr;
    const PushCommand cmd{static_cast<int>(rng.UniformInt(4, 23)),
                          static_cast<int>(rng.UniformInt(4, 23)),
                          static_cast<int>(rng.UniformInt(0, 7)), false};
    t0 = Clock::now();
    const PushPlan pl = planner.Plan(cmd, floor);
    plan.push_back(Since(t0));
    (void)pl;
  }
  return {Summarize(ik), Summarize(path), Summarize(plan)};
}

PushStepBench BenchPushStep(int seeds, sim::Difficulty difficulty) {
  sim::World world;
  sim::Renderer renderer(sim::CameraModel::DefaultTopDown());
  WorldPusher pusher(world, renderer, MakeDefaultPushPlanner());
  std::vector<double> step, plan, execute, render;
  PushStepBench b;
  int moved = 0;
  sim::RenderedFrame frame;
  for (int seed = 0; seed < seeds; ++seed) {
    world.Reset(static_cast<uint64_t>(seed), difficulty);
    pusher.SyncScene();
    Rng rng = Rng(static_cast<uint64_t>(seed)).Fork("push_bench");
    const PushCommand cmd{static_cast<int>(rng.UniformInt(4, 23)),
                          static_cast<int>(rng.UniformInt(4, 23)),
                          static_cast<int>(rng.UniformInt(0, 7)), false};
    const auto t0 = Clock::now();
    const PushOutcome out = pusher.Push(cmd);
    const auto t1 = Clock::now();
    pusher.Render(&frame);
    const double r = Since(t1);
    step.push_back(Since(t0));
    plan.push_back(out.timings.plan_s);
    execute.push_back(out.timings.execute_s);
    render.push_back(r);
    if (out.accepted) {
      ++b.accepted;
      moved += static_cast<int>(out.moved_ids.size());
    } else {
      b.rejections.push_back("seed " + std::to_string(seed) + ": " + out.reason);
    }
  }
  b.step = Summarize(step);
  b.plan = Summarize(plan);
  b.execute = Summarize(execute);
  b.render = Summarize(render);
  b.mean_moved = b.accepted > 0 ? static_cast<double>(moved) / b.accepted : 0.0;
  return b;
}

std::string FormatPlannerBench(const PlannerBench& b) {
  return Line("ik solve", b.ik_solve) + Line("ik path (81 points)", b.ik_path_81) +
         Line("push plan (flat floor)", b.push_plan);
}

std::string FormatPushStepBench(const PushStepBench& b, const std::string& label) {
  char buf[120];
  std::snprintf(buf, sizeof(buf), "  (%d accepted, %.1f objects moved per push)\n", b.accepted,
                b.mean_moved);
  std::string out = Line(("push step " + label).c_str(), b.step) + Line("  depth + plan", b.plan) +
                    Line("  tool + re-settle", b.execute) + Line("  render after", b.render) + buf;
  for (const std::string& r : b.rejections) out += "  rejected " + r + "\n";
  return out;
}

}  // namespace mqa::robot
