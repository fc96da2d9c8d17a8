#include "components/cli/bench_graph_command.h"

#include "components/cli/cli11_parse.h"
#include "components/cli/shipped_relations.h"
#include "components/common/scene_graph/relation_forest.h"
#include "components/common/stats/percentile.h"
#include "components/eval/graph_eval.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mqa::cli {
namespace {

double ToMicroseconds(double t, const std::string& unit) {
  if (unit == "ns") return t / 1e3;
  if (unit == "us") return t;
  if (unit == "ms") return t * 1e3;
  if (unit == "s") return t * 1e6;
  throw std::invalid_argument("time_unit: unknown unit '" + unit + "'");
}

std::string FindBench(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("MQA_GRAPH_BENCH"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) return (self.parent_path() / "graph_store_bench").string();
  return "graph_store_bench";
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The graph update on a dataset's recorded frames (`--data`): the graph store's core on
// ground-truth detections with tracked alignment, every frame of every episode in order, as
// `mqa eval graph` runs it, for each relation mode (the shipped one first). Prints one table row
// per directory and mode and appends its figures to `j`.
void BenchRecordedFrames(const std::vector<std::string>& dirs, nlohmann::json& j) {
  std::printf(
      "\nthe graph update on recorded frames (ground-truth detections, tracked alignment; wall "
      "time of each frame's update; relations %s at %.2f as shipped):\n\n",
      kShippedRelations, kShippedRelationThreshold);
  std::printf(
      "| data | relations | frames | detections median / max | median [ms] | p90 [ms] | max "
      "[ms] | median, >= 25 detections [ms] | target | ok |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  // The options of each mode, the shipped one first (the forest loaded once).
  std::vector<std::pair<std::string, eval::GraphEvalOptions>> modes;
  for (const char* m : {kShippedRelations, "learned", "mask", "paper"}) {
    if (modes.size() > 0 && m == modes.front().first) continue;
    eval::GraphEvalOptions o;
    graph::UseRelationMode(m, RelationModel(""), &o.graph.relations);
    o.graph.relations.learned_threshold = kShippedRelationThreshold;
    modes.emplace_back(m, std::move(o));
  }
  for (const std::string& dir : dirs) {
    for (const auto& [mode, o] : modes) {
      const eval::GraphEvalReport r = eval::RunGraphEval(dir, o);
      if (r.update_ms.empty()) throw std::invalid_argument("--data " + dir + ": no frames");
      std::vector<double> dets(r.update_detections.begin(), r.update_detections.end());
      std::vector<double> crowded;  // frames of 25 detections or more
      for (size_t k = 0; k < r.update_ms.size(); ++k) {
        if (r.update_detections[k] >= 25) crowded.push_back(r.update_ms[k]);
      }
      const double median = stats::Median(r.update_ms);
      const double p90 = stats::Percentile(r.update_ms, 0.9);
      const double max = stats::Percentile(r.update_ms, 1.0);
      const double crowded_median = crowded.empty() ? 0.0 : stats::Median(crowded);
      char crowded_text[64] = "-";
      if (!crowded.empty()) {
        std::snprintf(crowded_text, sizeof crowded_text, "%.3f (%zu frames)", crowded_median,
                      crowded.size());
      }
      std::printf("| %s (%s) | %s | %zu | %.0f / %.0f | %.3f | %.3f | %.3f | %s | <= 1 ms | %s |\n",
                  dir.c_str(), r.difficulty.c_str(), mode.c_str(), r.update_ms.size(),
                  stats::Median(dets), stats::Percentile(dets, 1.0), median, p90, max, crowded_text,
                  median <= 1.0 ? "yes" : "NO");
      std::fflush(stdout);
      j.push_back({{"name", "recorded_frames"},
                   {"data", dir},
                   {"difficulty", r.difficulty},
                   {"relations", mode},
                   {"frames", r.update_ms.size()},
                   {"detections_median", stats::Median(dets)},
                   {"detections_max", stats::Percentile(dets, 1.0)},
                   {"median_real_ms", median},
                   {"p90_real_ms", p90},
                   {"max_real_ms", max},
                   {"crowded_frames", crowded.size()},
                   {"crowded_median_real_ms", crowded_median},
                   {"target_ms", 1.0}});
    }
  }
}

}  // namespace

std::vector<BenchMedian> ParseBenchMedians(const std::string& json_text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("benchmark output: not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("benchmarks") || !j["benchmarks"].is_array()) {
    throw std::invalid_argument("benchmarks: missing from the benchmark output");
  }
  std::vector<BenchMedian> out;
  for (const auto& b : j["benchmarks"]) {
    if (b.value("aggregate_name", "") != "median") continue;
    BenchMedian m;
    m.name = b.value("run_name", b.value("name", ""));
    m.label = b.value("label", "");
    const std::string unit = b.value("time_unit", "ns");
    m.real_time_us = ToMicroseconds(b.at("real_time").get<double>(), unit);
    m.cpu_time_us = ToMicroseconds(b.at("cpu_time").get<double>(), unit);
    m.repetitions = b.value("repetitions", 0);
    out.push_back(std::move(m));
  }
  return out;
}

int RunBenchGraphCommand(const std::vector<std::string>& args) {
  CLI::App app{"mqa bench graph: dynamic graph update and store write, medians", "mqa bench graph"};
  bool quick = false;
  std::string json_path, bench;
  int repetitions = 0;
  app.add_flag("--quick", quick, "3 short repetitions");
  app.add_option("--json", json_path, "write the medians as JSON to this file");
  app.add_option("--repetitions", repetitions, "repetitions (default 5, quick 3)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--bench", bench, "the graph_store_bench binary");
  std::vector<std::string> data;
  app.add_option("--data", data,
                 "also time the graph update on this dataset's recorded frames (repeat for easy "
                 "and hard)")
      ->delimiter(',');
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  try {
    const std::string path = FindBench(bench);
    if (access(path.c_str(), X_OK) != 0) {
      throw std::invalid_argument("--bench: no benchmark binary at '" + path +
                                  "' (build target graph_store_bench: libbenchmark-dev)");
    }
    // A dataset that is not there fails now, before the benchmarks run.
    for (const std::string& dir : data) {
      if (!std::filesystem::exists(std::filesystem::path(dir) / "manifest.json")) {
        throw std::invalid_argument("--data: no dataset at '" + dir + "' (" + dir +
                                    "/manifest.json is missing)");
      }
    }
    if (repetitions == 0) repetitions = quick ? 3 : 5;
    const std::string cmd = Quote(path) +
                            " --benchmark_format=json --benchmark_report_aggregates_only=true"
                            " --benchmark_repetitions=" +
                            std::to_string(repetitions) +
                            " --benchmark_min_time=" + (quick ? "0.05" : "0.5") + " 2>/dev/null";
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot run '" + path + "'");
    std::string text;
    std::array<char, 4096> buf;
    size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), n);
    const int status = pclose(pipe);
    if (status != 0)
      throw std::runtime_error("'" + path + "' failed (status " + std::to_string(status) + ")");
    const std::vector<BenchMedian> medians = ParseBenchMedians(text);

    std::printf("mqa bench graph: medians of %d repetitions (%s)\n\n", repetitions, path.c_str());
    std::printf("| benchmark | mode | median real [ms] | median cpu [ms] | target | ok |\n");
    std::printf("|---|---|---|---|---|---|\n");
    nlohmann::json j = nlohmann::json::array();
    for (const BenchMedian& m : medians) {
      const bool update = m.name.rfind("BM_Update", 0) == 0;
      const bool write = m.name.rfind("BM_StoreWrite", 0) == 0;
      const bool relations = m.name.rfind("BM_FrameRelations", 0) == 0;
      const double target_ms = update ? 1.0 : write ? 5.0 : 0.0;
      const double ms = m.real_time_us / 1e3;
      std::printf("| %s | %s | %.3f | %.3f | %s | %s |\n",
                  update      ? "graph update, 30 objects"
                  : write     ? "store write per step"
                  : relations ? "of which the frame's relations"
                              : m.name.c_str(),
                  m.label.c_str(), ms, m.cpu_time_us / 1e3,
                  target_ms > 0
                      ? ("<= " + std::to_string(static_cast<int>(target_ms)) + " ms").c_str()
                      : "-",
                  target_ms > 0 ? (ms <= target_ms ? "yes" : "NO") : "-");
      j.push_back({{"name", m.name},
                   {"label", m.label},
                   {"median_real_ms", ms},
                   {"median_cpu_ms", m.cpu_time_us / 1e3},
                   {"repetitions", m.repetitions},
                   {"target_ms", target_ms}});
    }
    if (!data.empty()) BenchRecordedFrames(data, j);
    if (!json_path.empty()) {
      std::ofstream(json_path) << j.dump(2) << "\n";
      std::printf("report: %s\n", json_path.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mqa bench graph: %s\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace mqa::cli
