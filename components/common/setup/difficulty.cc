#include "components/common/setup/difficulty.h"

#include <stdexcept>

namespace mqa {

std::string DifficultyName(Difficulty difficulty) {
  return difficulty == Difficulty::kHard ? "hard" : "easy";
}

Difficulty ParseDifficulty(std::string_view name) {
  if (name == "easy") return Difficulty::kEasy;
  if (name == "hard") return Difficulty::kHard;
  throw std::invalid_argument("difficulty: unknown value '" + std::string(name) +
                              "' (expected easy or hard)");
}

}  // namespace mqa
