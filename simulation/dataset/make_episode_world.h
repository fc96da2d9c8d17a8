#pragma once
// The EpisodeWorld backends by name (recorded in a dataset's manifest):
//   "sim"       the Simbody world, rendered by OSMesa (SimEpisodeWorld), the default;
//   "toy-test"  the 2.5-D ToyWorld, for fast unit tests only.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/dataset/episode_world.h"

namespace mqa::dataset {

inline constexpr std::string_view kDefaultBackend = "sim";
inline constexpr std::string_view kToyTestBackend = "toy-test";

// `categories` are the question templates' categories (the toy backend draws from them;
// the sim backend checks that every catalogue category is among them). Throws
// std::invalid_argument naming --backend for an unknown backend.
std::unique_ptr<EpisodeWorld> MakeEpisodeWorld(std::string_view backend,
                                               const std::vector<std::string>& categories);

}  // namespace mqa::dataset
