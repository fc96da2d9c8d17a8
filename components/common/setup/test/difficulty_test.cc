#include "components/common/setup/difficulty.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa {
namespace {

TEST(DifficultyTest, NamesRoundTrip) {
  for (const Difficulty d : kAllDifficulties) EXPECT_EQ(ParseDifficulty(DifficultyName(d)), d);
  EXPECT_EQ(DifficultyName(Difficulty::kEasy), "easy");
  EXPECT_EQ(DifficultyName(Difficulty::kHard), "hard");
}

TEST(DifficultyTest, RefusesOtherNamesNamingTheValue) {
  for (const char* bad : {"", "Easy", "medium", "hard "}) {
    try {
      ParseDifficulty(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), testing::HasSubstr(std::string("'") + bad + "'"));
    }
  }
}

}  // namespace
}  // namespace mqa
