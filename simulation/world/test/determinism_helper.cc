// Prints the settled poses of a seeded scene, one object per line, with every bit, so a
// test can compare two processes. Usage: mqa-sim-determinism-helper SEED easy|hard
#include <cstdio>
#include <exception>
#include <string>

#include "simulation/world/world.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SEED easy|hard\n", argv[0]);
    return 2;
  }
  try {
    mqa::sim::World world;
    const auto stats = world.Reset(std::stoull(argv[1]), mqa::sim::ParseDifficulty(argv[2]));
    std::printf("settled %d steps %lld\n", stats.settled ? 1 : 0,
                static_cast<long long>(stats.steps));
    const auto poses = world.CalcPoses();
    for (size_t i = 0; i < poses.size(); ++i) {
      std::printf("%d %s", world.objects()[i].id, world.objects()[i].category.c_str());
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) std::printf(" %a", poses[i].matrix()(r, c));
      }
      std::printf("\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
