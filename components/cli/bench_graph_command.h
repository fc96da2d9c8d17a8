#pragma once
// mqa bench graph [--quick] [--json FILE] [--repetitions N] [--bench PATH] [--data DIR ...]
// Runs the graph store's Google Benchmark binary (components/graph_store/core/bench/
// graph_bench.cc, target graph_store_bench; found beside the mqa binary, or --bench PATH, or
// env MQA_GRAPH_BENCH) with repetitions and prints the median of each benchmark: one dynamic
// graph update for 30 objects (masks + depth) per relation/alignment mode, and one SQLite step
// write (synchronous NORMAL and FULL), against the targets (update <= 1 ms, write <=
// 5 ms). --quick: 3 repetitions of 0.05 s each (default 5 of 0.5 s). --data: also the wall time
// of each recorded frame's graph update over a dataset (ground-truth detections, the shipped
// relations; median, p90, max and the median of frames with >= 25 detections). Exit 0 on
// success, 2 on bad usage, a missing/failed benchmark binary or an unreadable dataset.

#include <string>
#include <vector>

namespace mqa::cli {

struct BenchMedian {
  std::string name;   // e.g. "BM_Update/1/0"
  std::string label;  // e.g. "mask/tracked"
  double real_time_us = 0;
  double cpu_time_us = 0;
  int repetitions = 0;
};

// The "median" aggregates of Google Benchmark's JSON output (--benchmark_format=json), times
// converted to microseconds. Throws std::invalid_argument for output that is not such JSON.
std::vector<BenchMedian> ParseBenchMedians(const std::string& json_text);

int RunBenchGraphCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
