#include "simulation/scene/scene_generator.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace mqa::sim {
namespace {

TEST(SceneGeneratorTest, ParseDifficulty) {
  EXPECT_EQ(ParseDifficulty("easy"), Difficulty::kEasy);
  EXPECT_EQ(ParseDifficulty("hard"), Difficulty::kHard);
  EXPECT_EQ(DifficultyName(Difficulty::kHard), "hard");
  try {
    ParseDifficulty("medium");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "difficulty: unknown value 'medium' (expected easy or hard)");
  }
}

TEST(SceneGeneratorTest, CountsInsideTheBinAndDeterministic) {
  const Catalogue cat = Catalogue::LoadFile(DefaultCataloguePath());
  int repeated_category = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    for (Difficulty d : {Difficulty::kEasy, Difficulty::kHard}) {
      const Scene a = GenerateScene(cat, seed, d);
      const Scene b = GenerateScene(cat, seed, d);
      const int n = static_cast<int>(a.objects.size());
      if (d == Difficulty::kEasy) {
        EXPECT_GE(n, 8);
        EXPECT_LE(n, 14);
      } else {
        EXPECT_GE(n, 20);
        EXPECT_LE(n, 30);
      }
      ASSERT_EQ(b.objects.size(), a.objects.size());
      std::set<std::string> categories;
      for (int i = 0; i < n; ++i) {
        EXPECT_EQ(a.objects[i].id, i + 1);
        EXPECT_EQ(a.objects[i].category, b.objects[i].category);
        EXPECT_TRUE(a.X_WO[i].isApprox(b.X_WO[i], 0.0));
        const Eigen::Vector3d p = a.X_WO[i].translation();
        EXPECT_LT(std::abs(p.x()), 0.25);
        EXPECT_LT(std::abs(p.y()), 0.25);
        EXPECT_GT(p.z(), 0.0);
        categories.insert(a.objects[i].category);
      }
      if (static_cast<int>(categories.size()) < n) ++repeated_category;
    }
  }
  EXPECT_GT(repeated_category, 0);  // several instances of a category happen
  EXPECT_NE(GenerateScene(cat, 1, Difficulty::kHard).X_WO[0].translation().x(),
            GenerateScene(cat, 2, Difficulty::kHard).X_WO[0].translation().x());
}

}  // namespace
}  // namespace mqa::sim
