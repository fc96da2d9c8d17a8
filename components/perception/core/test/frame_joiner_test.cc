// Frames and truths meet by (episode, step) in either order, within a bounded buffer.
#include "components/perception/core/frame_joiner.h"

#include <gtest/gtest.h>

namespace mqa::perception {
namespace {

RgbdFrame Frame(const std::string& episode, int step) {
  RgbdFrame f;
  f.episode_id = episode;
  f.step = step;
  return f;
}

SimTruth Truth(const std::string& episode, int step, int marker = 0) {
  SimTruth t;
  t.episode_id = episode;
  t.step = step;
  t.objects.push_back({marker, "pen", 1.0});
  return t;
}

TEST(FrameJoinerTest, JoinsInEitherOrder) {
  FrameJoiner j(4, true);
  EXPECT_FALSE(j.AddFrame(Frame("a", 0)));
  std::optional<JoinedFrame> joined = j.AddTruth(Truth("a", 0));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.step, 0);
  ASSERT_TRUE(joined->truth);
  EXPECT_EQ(joined->truth->episode_id, "a");
  EXPECT_FALSE(j.AddTruth(Truth("a", 1)));
  joined = j.AddFrame(Frame("a", 1));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->truth->step, 1);
  EXPECT_EQ(j.pending_frames(), 0u);
  EXPECT_EQ(j.pending_truths(), 0u);
}

TEST(FrameJoinerTest, NeverJoinsAcrossEpisodesOrSteps) {
  FrameJoiner j(4, true);
  EXPECT_FALSE(j.AddFrame(Frame("a", 1)));
  EXPECT_FALSE(j.AddTruth(Truth("b", 1)));
  EXPECT_FALSE(j.AddTruth(Truth("a", 2)));
  EXPECT_EQ(j.pending_frames(), 1u);
  EXPECT_EQ(j.pending_truths(), 2u);
}

TEST(FrameJoinerTest, BufferIsBoundedOldestDropped) {
  FrameJoiner j(2, true);
  for (int step = 0; step < 5; ++step) EXPECT_FALSE(j.AddFrame(Frame("a", step)));
  EXPECT_EQ(j.pending_frames(), 2u);
  EXPECT_EQ(j.dropped(), 3u);
  EXPECT_FALSE(j.AddTruth(Truth("a", 0)));  // its frame was dropped
  EXPECT_TRUE(j.AddTruth(Truth("a", 4)));
}

TEST(FrameJoinerTest, ASecondTruthOfTheSameKeyReplacesTheFirst) {
  FrameJoiner j(4, true);
  EXPECT_FALSE(j.AddTruth(Truth("a", 0, 1)));
  EXPECT_FALSE(j.AddTruth(Truth("a", 0, 2)));
  EXPECT_EQ(j.pending_truths(), 1u);
  std::optional<JoinedFrame> joined = j.AddFrame(Frame("a", 0));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->truth->objects[0].id, 2);
}

TEST(FrameJoinerTest, WithoutTruthEveryFrameGoesAtOnce) {
  FrameJoiner j(1, false);
  EXPECT_FALSE(j.AddTruth(Truth("a", 0)));
  std::optional<JoinedFrame> joined = j.AddFrame(Frame("a", 0));
  ASSERT_TRUE(joined);
  EXPECT_FALSE(joined->truth);
  EXPECT_EQ(j.pending_truths(), 0u);
  EXPECT_THROW(FrameJoiner(0, true), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::perception
