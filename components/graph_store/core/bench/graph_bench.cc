// Timing of the graph store's core (Google Benchmark; not a test): one dynamic
// graph update for 30 objects with masks and depth, per relation and alignment
// mode (learned: with the shipped forest), and one SQLite step write.
//   ./build/bin/graph_store_bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <filesystem>

#include "components/common/config/deploy_path.h"
#include "components/common/random/random.h"
#include "components/common/scene_graph/relation_forest.h"
#include "components/common/scene_graph/relations.h"
#include "components/graph_store/core/dynamic_graph.h"
#include "components/graph_store/core/graph_db.h"

namespace mqa::graph_store {
namespace {

constexpr int kSize = 224;

// 30 objects painted in order (later ones cover earlier ones), depth by layer.
struct Scene {
  graph::FrameDetections frame;
  graph::DepthMap depth;
};

Scene MakeScene(int objects, uint64_t seed) {
  Rng rng(seed);
  Scene s;
  s.frame.episode_id = "bench";
  s.frame.width = s.frame.height = kSize;
  s.depth.width = s.depth.height = kSize;
  s.depth.data.assign(kSize * kSize, 1.0f);
  std::vector<int> owner(kSize * kSize, -1);
  std::vector<graph::BoxPx> boxes;
  for (int i = 0; i < objects; ++i) {
    const int w = static_cast<int>(rng.UniformInt(16, 40)),
              h = static_cast<int>(rng.UniformInt(16, 40));
    const int u0 = static_cast<int>(rng.UniformInt(0, kSize - w));
    const int v0 = static_cast<int>(rng.UniformInt(0, kSize - h));
    for (int v = v0; v < v0 + h; ++v) {
      for (int u = u0; u < u0 + w; ++u) {
        owner[v * kSize + u] = i;
        s.depth.data[v * kSize + u] = 0.98f - 0.01f * static_cast<float>(i);
      }
    }
  }
  for (int i = 0; i < objects; ++i) {
    graph::Detection d;
    d.id = i;
    d.category = "c" + std::to_string(i % 6);
    d.mask = graph::Mask{kSize, kSize, std::vector<uint8_t>(kSize * kSize, 0)};
    int u0 = kSize, v0 = kSize, u1 = -1, v1 = -1;
    for (int k = 0; k < kSize * kSize; ++k) {
      if (owner[k] != i) continue;
      d.mask.data[k] = 1;
      u0 = std::min(u0, k % kSize);
      u1 = std::max(u1, k % kSize);
      v0 = std::min(v0, k / kSize);
      v1 = std::max(v1, k / kSize);
    }
    if (u1 < 0) continue;  // fully covered: not detected
    d.bbox = graph::BoxPx{double(u0), double(v0), double(u1 - u0 + 1), double(v1 - v0 + 1)};
    s.frame.detections.push_back(std::move(d));
  }
  return s;
}

// Relation mode by the benchmark's argument: 0 paper, 1 mask, 2 learned (the shipped forest,
// deploy/models/relations.forest). False (and the benchmark skipped) when the forest is
// missing.
bool SetRelations(benchmark::State& state, int64_t mode, graph::RelationOptions* o) {
  static const char* kNames[] = {"paper", "mask", "learned"};
  try {
    graph::UseRelationMode(kNames[mode], DeployPath("models/relations.forest"), o);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return false;
  }
  return true;
}

void BM_Update(benchmark::State& state) {
  DynamicGraphOptions o;
  if (!SetRelations(state, state.range(0), &o.relations)) return;
  o.alignment = state.range(1) ? AlignmentMode::kPaper : AlignmentMode::kTracked;
  Scene s = MakeScene(30, 7);
  DynamicGraph g(o);
  int step = 0;
  for (auto _ : state) {
    s.frame.step = step++;
    benchmark::DoNotOptimize(g.Update(s.frame, s.depth, PushCore{10, 10, 0, true}));
  }
  state.counters["detections"] = static_cast<double>(s.frame.detections.size());
  state.SetLabel(std::string(graph::RelationModeName(o.relations.mode)) + "/" +
                 std::string(AlignmentModeName(o.alignment)));
}
BENCHMARK(BM_Update)->Args({0, 0})->Args({1, 0})->Args({2, 0})->Args({0, 1})->Unit(
    benchmark::kMicrosecond);

// The frame's relations alone (the part of the update that reads every mask pixel).
void BM_FrameRelations(benchmark::State& state) {
  graph::RelationOptions o;
  if (!SetRelations(state, state.range(0), &o)) return;
  const Scene s = MakeScene(30, 7);
  graph::RelationScratch scratch;  // as the dynamic graph keeps one
  for (auto _ : state) {
    benchmark::DoNotOptimize(graph::CalcFrameRelations(s.frame, s.depth, o, &scratch));
  }
  state.SetLabel(std::string(graph::RelationModeName(o.mode)));
}
BENCHMARK(BM_FrameRelations)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_StoreWrite(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "mqa_graph_bench";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  GraphDb db((dir / "graph.sqlite").string(), GraphDb::Mode::kReadWrite, state.range(0) != 0);
  Scene s = MakeScene(30, 7);
  DynamicGraph g;
  s.frame.step = 0;
  graph::SceneGraph graph = g.Update(s.frame, s.depth);
  int step = 0;
  for (auto _ : state) {
    graph.step = step++;
    db.WriteStep(graph, step);
  }
  state.SetLabel(state.range(0) ? "synchronous=FULL" : "synchronous=NORMAL");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_StoreWrite)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mqa::graph_store

BENCHMARK_MAIN();
