#include "components/cli/bench_graph_command.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa::cli {
namespace {

TEST(ParseBenchMedians, KeepsTheMediansInMicroseconds) {
  const std::string text = R"({"context": {}, "benchmarks": [
    {"name": "BM_Update/0/0_mean", "run_name": "BM_Update/0/0", "aggregate_name": "mean",
     "real_time": 9.0, "cpu_time": 9.0, "time_unit": "us", "label": "paper/tracked"},
    {"name": "BM_Update/0/0_median", "run_name": "BM_Update/0/0", "aggregate_name": "median",
     "repetitions": 3, "real_time": 412.5, "cpu_time": 410.0, "time_unit": "us",
     "label": "paper/tracked"},
    {"name": "BM_StoreWrite/1_median", "run_name": "BM_StoreWrite/1", "aggregate_name": "median",
     "real_time": 2500000, "cpu_time": 1000000, "time_unit": "ns", "label": "synchronous=FULL"}
  ]})";
  const std::vector<BenchMedian> m = ParseBenchMedians(text);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].name, "BM_Update/0/0");
  EXPECT_EQ(m[0].label, "paper/tracked");
  EXPECT_DOUBLE_EQ(m[0].real_time_us, 412.5);
  EXPECT_EQ(m[0].repetitions, 3);
  EXPECT_EQ(m[1].name, "BM_StoreWrite/1");
  EXPECT_DOUBLE_EQ(m[1].real_time_us, 2500.0);
  EXPECT_DOUBLE_EQ(m[1].cpu_time_us, 1000.0);
}

TEST(ParseBenchMedians, RejectsOtherOutput) {
  EXPECT_THROW(ParseBenchMedians("Running ./graph_store_bench"), std::invalid_argument);
  EXPECT_THROW(ParseBenchMedians("{}"), std::invalid_argument);
  EXPECT_THROW(ParseBenchMedians(R"({"benchmarks": [{"aggregate_name": "median",
    "real_time": 1, "cpu_time": 1, "time_unit": "fortnights"}]})"),
               std::invalid_argument);
}

TEST(RunBenchGraphCommand, AMissingBinaryIsBadUsage) {
  EXPECT_EQ(RunBenchGraphCommand({"--bench", "/nonexistent/graph_store_bench"}), 2);
}

}  // namespace
}  // namespace mqa::cli
