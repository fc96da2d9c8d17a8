#include "components/qa/core/recent_map.h"

#include <gtest/gtest.h>

#include <string>

namespace mqa::qa {
namespace {

TEST(RecentMapTest, TakeReturnsTheValueOnceAndForgetsIt) {
  RecentMap<int> map(4);
  map.Put("q1", 7);
  EXPECT_TRUE(map.Contains("q1"));
  EXPECT_EQ(map.Take("q1"), 7);
  EXPECT_FALSE(map.Take("q1").has_value());
  EXPECT_EQ(map.size(), 0u);
}

// The bug this replaces: an ordered map evicted its smallest key, so a status that had just
// arrived for "q0..." was dropped to keep older ones with larger keys.
TEST(RecentMapTest, WhenFullTheFirstArrivalIsForgottenNotTheSmallestKey) {
  RecentMap<int> map(3);
  map.Put("z", 1);
  map.Put("y", 2);
  map.Put("x", 3);
  map.Put("a", 4);  // full: "z" arrived first
  EXPECT_FALSE(map.Contains("z"));
  EXPECT_TRUE(map.Contains("y"));
  EXPECT_TRUE(map.Contains("x"));
  EXPECT_EQ(map.Take("a"), 4);
  EXPECT_EQ(map.size(), 2u);
}

TEST(RecentMapTest, FindSeesTheValueWithoutTakingIt) {
  RecentMap<int> map(2);
  EXPECT_EQ(map.Find("a"), nullptr);
  map.Put("a", 5);
  ASSERT_NE(map.Find("a"), nullptr);
  EXPECT_EQ(*map.Find("a"), 5);
  EXPECT_TRUE(map.Contains("a"));
}

TEST(RecentMapTest, PutOfAKnownKeyReplacesAndRenewsIt) {
  RecentMap<int> map(2);
  map.Put("a", 1);
  map.Put("b", 2);
  map.Put("a", 3);  // replaced in place: nothing else is forgotten, and "b" is now the oldest
  EXPECT_TRUE(map.Contains("b"));
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(*map.Find("a"), 3);
  map.Put("c", 4);
  EXPECT_FALSE(map.Contains("b"));
  EXPECT_EQ(map.Take("a"), 3);
  EXPECT_EQ(map.Take("c"), 4);
}

TEST(RecentMapTest, TakenEntriesLeaveRoomAndNeverComeBack) {
  RecentMap<int> map(2);
  for (int i = 0; i < 100; ++i) {
    map.Put("k" + std::to_string(i), i);
    if (i % 2 == 0) {
      EXPECT_EQ(map.Take("k" + std::to_string(i)), i);
    }
  }
  EXPECT_LE(map.size(), 2u);
  EXPECT_TRUE(map.Contains("k99"));
  EXPECT_TRUE(map.Contains("k97"));
  EXPECT_FALSE(map.Contains("k95"));
}

TEST(RecentMapTest, EraseAndTakeFromTheMiddleKeepTheOrderOfTheRest) {
  RecentMap<int> map(3);
  map.Erase("absent");  // nothing to forget
  map.Put("a", 1);
  map.Put("b", 2);
  map.Put("c", 3);
  map.Erase("b");
  map.Put("d", 4);  // room: nothing forgotten
  EXPECT_TRUE(map.Contains("a"));
  map.Put("e", 5);  // full: "a" is the oldest left
  EXPECT_EQ(map.Find("a"), nullptr);
  EXPECT_TRUE(map.Contains("c"));
  EXPECT_TRUE(map.Contains("d"));
  EXPECT_TRUE(map.Contains("e"));
}

TEST(RecentMapTest, ACapacityOfOneKeepsTheLatest) {
  RecentMap<int> map(1);
  map.Put("a", 1);
  map.Put("b", 2);
  EXPECT_FALSE(map.Contains("a"));
  EXPECT_EQ(map.Take("b"), 2);
  EXPECT_TRUE(map.empty());
}

}  // namespace
}  // namespace mqa::qa
