// mqa-render-bench [frames]: render timings (RGB + depth + ids) on preview
// scenes of seeds 1..8, easy and hard. `mqa bench sim` calls BenchRender too.
#include <cstdio>
#include <string>

#include "simulation/catalogue/catalogue.h"
#include "simulation/render/render_bench.h"
#include "simulation/render/snapshot_command.h"

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::stoi(argv[1]) : 200;
  const mqa::sim::Catalogue catalogue =
      mqa::sim::Catalogue::LoadFile(mqa::sim::DefaultCataloguePath());
  for (const char* difficulty : {"easy", "hard"}) {
    for (int seed = 1; seed <= 8; ++seed) {
      const auto scene = mqa::sim::MakePreviewScene(catalogue, seed, difficulty);
      const auto r = mqa::sim::BenchRender(scene.objects, scene.X_WO, frames, 20);
      std::printf(
          "%s seed %d objects %zu: render median %.3f ms p90 %.3f ms, silhouettes %.3f ms\n",
          difficulty, seed, scene.objects.size(), r.median_ms, r.p90_ms, r.silhouettes_median_ms);
    }
  }
  return 0;
}
