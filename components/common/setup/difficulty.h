#pragma once
// The two scene difficulties of the benchmark (the paper's easy and hard bins), one type for
// the scene generator, the datasets, the sim node, the evaluation and the command line.
// The wire (idl/mqa/msg/EpisodeControl.idl DIFFICULTY_*) uses the same numbers.

#include <string>
#include <string_view>

namespace mqa {

enum class Difficulty { kEasy = 0, kHard = 1 };

inline constexpr Difficulty kAllDifficulties[] = {Difficulty::kEasy, Difficulty::kHard};

// "easy" / "hard".
std::string DifficultyName(Difficulty difficulty);
// Throws std::invalid_argument naming the value:
// "difficulty: unknown value 'x' (expected easy or hard)".
Difficulty ParseDifficulty(std::string_view name);

}  // namespace mqa
