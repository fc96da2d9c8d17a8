#include "simulation/dataset/make_episode_world.h"

#include <algorithm>
#include <stdexcept>

#include "simulation/dataset/sim_episode_world.h"
#include "simulation/dataset/toy_world.h"

namespace mqa::dataset {

std::unique_ptr<EpisodeWorld> MakeEpisodeWorld(std::string_view backend,
                                               const std::vector<std::string>& categories) {
  if (backend == kToyTestBackend) return std::make_unique<ToyWorld>(categories);
  if (backend == kDefaultBackend) {
    auto world = std::make_unique<SimEpisodeWorld>();
    for (const auto& c : world->world().catalogue().categories()) {
      if (std::find(categories.begin(), categories.end(), c.name) == categories.end()) {
        throw std::invalid_argument("--backend sim: catalogue category '" + c.name +
                                    "' has no noun in the question templates");
      }
    }
    return world;
  }
  throw std::invalid_argument("--backend: unknown backend '" + std::string(backend) +
                              "' (available: sim, toy-test)");
}

}  // namespace mqa::dataset
