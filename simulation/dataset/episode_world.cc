#include "simulation/dataset/episode_world.h"

#include <stdexcept>

namespace mqa::dataset {

std::string_view DifficultyName(Difficulty d) { return d == Difficulty::kEasy ? "easy" : "hard"; }

Difficulty ParseDifficulty(std::string_view name) {
  if (name == "easy") return Difficulty::kEasy;
  if (name == "hard") return Difficulty::kHard;
  throw std::invalid_argument("--difficulty: unknown value '" + std::string(name) +
                              "' (expected easy or hard)");
}

}  // namespace mqa::dataset
