#include "components/cli/bench_sim_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "components/cli/cli11_parse.h"
#include "components/common/random/random.h"
#include "components/common/stats/percentile.h"
#include "simulation/render/render_bench.h"
#include "simulation/robot/push_bench.h"
#include "simulation/world/world.h"

namespace mqa::cli {
namespace {

struct Series {
  std::vector<double> wall_s;
  std::vector<double> sim_s;
  int settled = 0;
  double objects = 0;

  double Median(const std::vector<double>& v) const { return stats::Median(v); }
  double P90(const std::vector<double>& v) const { return stats::Percentile(v, 0.9); }
  nlohmann::json Json() const {
    return {{"median_s", Median(wall_s)},
            {"p90_s", P90(wall_s)},
            {"sim_median_s", Median(sim_s)},
            {"settled", settled},
            {"runs", static_cast<int>(wall_s.size())},
            {"mean_objects", wall_s.empty() ? 0.0 : objects / wall_s.size()}};
  }
  void Print(const char* name) const {
    std::printf(
        "%-10s median %7.3f s  p90 %7.3f s  (sim median %.2f s, settled %d/%zu, %.1f objects)\n",
        name, Median(wall_s), P90(wall_s), Median(sim_s), settled, wall_s.size(),
        wall_s.empty() ? 0.0 : objects / wall_s.size());
  }
};

void Add(Series* s, const sim::ResetStats& r) {
  s->wall_s.push_back(r.wall_time_s);
  s->sim_s.push_back(r.sim_time_s);
  s->settled += r.settled;
  s->objects += r.num_objects;
}

}  // namespace

int RunBenchSimCommand(const std::vector<std::string>& args) {
  try {
    // --quick: a smoke-sized run (kQuickSeeds seeds, fewer render frames) for a first look or
    // a before/after check; --seeds N overrides its seed count.
    constexpr int kFullSeeds = 8, kQuickSeeds = 2;
    constexpr int kFullRenderFrames = 30, kQuickRenderFrames = 10;
    std::optional<int> seeds_arg;
    bool json = false, quick = false;
    CLI::App app{"mqa bench sim: settle, re-settle, render and push-step times", "mqa bench sim"};
    app.add_flag("--quick", quick, "2 seeds and 10 render frames per scene (default 8 seeds, 30)");
    app.add_option("--seeds", seeds_arg, "seeds 1..N (overrides --quick's count)")
        ->check(CLI::Range(1, 10000));
    app.add_flag("--json", json, "print the figures as JSON");
    if (const auto rc = ParseCommandLine(app, args)) return *rc;
    const int seeds = seeds_arg.value_or(quick ? kQuickSeeds : kFullSeeds);
    const int render_frames = quick ? kQuickRenderFrames : kFullRenderFrames;
    sim::World world;
    Series easy, hard, resettle;
    std::vector<double> render_median_ms, render_p90_ms;
    for (int s = 1; s <= seeds; ++s) {
      Add(&easy, world.Reset(static_cast<uint64_t>(s), sim::Difficulty::kEasy));
      Add(&hard, world.Reset(static_cast<uint64_t>(s), sim::Difficulty::kHard));
      const sim::RenderBenchResult rb =
          sim::BenchRender(world.objects(), world.CalcPoses(), render_frames, 0);
      render_median_ms.push_back(rb.median_ms);
      render_p90_ms.push_back(rb.p90_ms);
      // Displace one (seeded) object: lift it 6 cm and shift it 3 cm, then re-settle.
      Rng rng = Rng(static_cast<uint64_t>(s)).Fork("bench-displace");
      const auto poses = world.CalcPoses();
      const int index = static_cast<int>(rng.UniformInt(0, static_cast<int64_t>(poses.size()) - 1));
      Eigen::Isometry3d X = poses[index];
      X.translation().x() = std::clamp(X.translation().x() + 0.03, -0.15, 0.15);
      X.translation().z() += 0.06;
      Add(&resettle, world.DisplaceObject(world.objects()[index].id, X));
    }
    nlohmann::json render_json = nullptr, push_json = nullptr;
    std::string render_line, push_line;
    {
      Series r;
      const double med = r.Median(render_median_ms), p90 = r.Median(render_p90_ms);
      render_json = {{"median_ms", med},
                     {"p90_ms", p90},
                     {"scenes", render_median_ms.size()},
                     {"target_met", med <= 2.0}};
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "render     median %7.3f ms p90 %7.3f ms (RGB+depth+ids, hard scenes, "
                    "median over scenes of per-scene figures, %d frames each; target <= 2 ms: %s)",
                    med, p90, render_frames, med <= 2.0 ? "met" : "NOT met");
      render_line = buf;
    }
    // The push step (IK + physics of the push + re-settle + render), easy and hard.
    push_json = nlohmann::json::object();
    push_line.clear();
    for (const sim::Difficulty d : {sim::Difficulty::kEasy, sim::Difficulty::kHard}) {
      const robot::PushStepBench pb = robot::BenchPushStep(seeds, d);
      const std::string name = sim::DifficultyName(d);
      const double target_s = d == sim::Difficulty::kHard ? 0.5 : 0.2;
      push_json[name] = {{"median_s", pb.step.median_s},
                         {"p90_s", pb.step.p90_s},
                         {"execute_median_s", pb.execute.median_s},
                         {"accepted", pb.accepted},
                         {"runs", pb.step.count},
                         {"target_median_s", target_s},
                         {"target_met", pb.step.median_s <= target_s}};
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "push %-5s median %7.3f s  p90 %7.3f s  (plan+tool+re-settle+render; execute "
                    "median %.3f s; %d accepted; target <= %.1f s: %s)",
                    name.c_str(), pb.step.median_s, pb.step.p90_s, pb.execute.median_s, pb.accepted,
                    target_s, pb.step.median_s <= target_s ? "met" : "NOT met");
      push_line += (push_line.empty() ? "" : "\n") + std::string(buf);
    }
    const unsigned cores = std::thread::hardware_concurrency();
    const double hard_median = hard.Median(hard.wall_s), easy_median = easy.Median(easy.wall_s);
    if (json) {
      nlohmann::json out{{"seeds", seeds},
                         {"quick", quick},
                         {"render_frames", render_frames},
                         {"cores", cores},
                         {"settle_easy", easy.Json()},
                         {"settle_hard", hard.Json()},
                         {"resettle_hard_displaced", resettle.Json()},
                         {"render", render_json},
                         {"push_step", push_json},
                         {"targets",
                          {{"settle_hard_median_le_2s", hard_median <= 2.0},
                           {"settle_easy_median_le_0_5s", easy_median <= 0.5}}}};
      std::printf("%s\n", out.dump().c_str());
    } else {
      std::printf("mqa bench sim: %d seeds%s, %u cores (wall time per scene)\n", seeds,
                  quick ? " (--quick)" : "", cores);
      easy.Print("easy");
      hard.Print("hard");
      resettle.Print("re-settle");
      std::printf("%s\n%s\n", render_line.c_str(), push_line.c_str());
      std::printf("targets: hard median <= 2 s: %s; easy median <= 0.5 s: %s\n",
                  hard_median <= 2.0 ? "met" : "NOT met", easy_median <= 0.5 ? "met" : "NOT met");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa bench sim: %s\n", e.what());
    return 1;
  }
}

}  // namespace mqa::cli
