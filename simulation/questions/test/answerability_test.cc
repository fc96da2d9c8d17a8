#include "simulation/questions/answerability.h"

#include <gtest/gtest.h>

#include "simulation/questions/test/scene_builder.h"

namespace mqa::questions {
namespace {

using testing::SceneBuilder;

TEST(AnswerabilityTest, SeenThreshold) {
  SceneBuilder b;
  b.Add("pen", 0.5);
  b.Add("pen", 0.49);
  b.Add("pen", 0.0);
  EXPECT_EQ(SeenInFrame(b.truth()), std::vector<int>{1});
  EXPECT_EQ(SeenInFrame(b.truth(), 0.4), (std::vector<int>{1, 2}));
}

TEST(AnswerabilityTest, ExistYesNeedsOneInstanceNoIsImmediate) {
  SceneBuilder b;
  const int clock = b.Add("clock");
  const int key1 = b.Add("key", 0.0, {clock});
  b.Add("key", 0.2, {clock});
  b.Stack(clock, key1).Stack(clock, 3);
  SeenHistory seen;
  seen.Add(b.truth());
  const Program key{QuestionType::kExist, "key", ""};
  EXPECT_FALSE(IsAnswerable(key, b.truth(), seen));
  EXPECT_EQ(MissingEvidence(key, b.truth(), seen), (std::vector<int>{2, 3}));
  EXPECT_TRUE(IsAnswerable({QuestionType::kExist, "pen", ""}, b.truth(), seen));
  // The clock is pushed away: key 3 shows.
  SceneBuilder after = b;
  after.object(3).visible_fraction = 0.9;
  seen.Add(after.truth());
  EXPECT_TRUE(IsAnswerable(key, b.truth(), seen));
  EXPECT_FALSE(IsAnswerable({QuestionType::kCount, "key", ""}, b.truth(), seen));
}

TEST(AnswerabilityTest, SeenIsCumulative) {
  SceneBuilder b;
  b.Add("pen", 0.9);
  b.Add("pen", 0.1);
  SeenHistory seen;
  seen.Add(b.truth());
  SceneBuilder later = b;  // the first pen is now covered, the second shows
  later.object(1).visible_fraction = 0.0;
  later.object(2).visible_fraction = 1.0;
  seen.Add(later.truth());
  EXPECT_TRUE(IsAnswerable({QuestionType::kCount, "pen", ""}, b.truth(), seen));
}

TEST(AnswerabilityTest, SpatialNeedsOnlyStackedObjects) {
  SceneBuilder b;
  const int notebook = b.Add("notebook");
  const int pen_under = b.Add("pen", 0.2, {notebook});
  b.Add("pen", 0.0, {});  // a pen far away, hidden under something else
  b.Stack(notebook, pen_under);
  SeenHistory seen;
  seen.Add(b.truth());
  const Program q{QuestionType::kSpatialYesNo, "pen", "notebook"};
  EXPECT_EQ(RequiredEvidence(q, b.truth()).ids, (std::vector<int>{1, 2}));
  EXPECT_FALSE(IsAnswerable(q, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "cup", "notebook"}, b.truth(), seen));
  const Program what{QuestionType::kSpatialWhat, "notebook", ""};
  EXPECT_FALSE(IsAnswerable(what, b.truth(), seen));
  SceneBuilder after = b;
  after.object(pen_under).visible_fraction = 1.0;
  seen.Add(after.truth());
  EXPECT_TRUE(IsAnswerable(q, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable(what, b.truth(), seen));
}

TEST(AnswerabilityTest, OutOfViewIsNeverSeen) {
  SceneBuilder b;
  b.Add("pen", 1.0);
  b.object(1).alone_pixels = 0;
  EXPECT_TRUE(SeenInFrame(b.truth()).empty());
}

// Hand-built episodes for each type's yes and no under the observable-relation rule.

// A wallet 4 % visible under a mouse (both at the origin), a pen in the open.
struct WalletUnderMouse {
  SceneBuilder b;
  int mouse, wallet, pen;
  WalletUnderMouse() {
    mouse = b.Add("mouse", 0.9);
    wallet = b.Add("wallet", 0.04, {mouse});
    pen = b.Add("pen", 1.0);
    b.At(pen, 0.15, 0.15);
    b.Stack(mouse, wallet);
  }
};

const Program kWalletUnderMouse{QuestionType::kSpatialYesNo, "wallet", "mouse"};
const Program kWhatUnderMouse{QuestionType::kSpatialWhat, "mouse", ""};

TEST(AnswerabilityTest, SpatialYesRevealedWhereTheReferenceLay) {
  WalletUnderMouse s;
  SeenHistory seen;
  seen.Add(s.b.truth());
  EXPECT_FALSE(IsAnswerable(kWalletUnderMouse, s.b.truth(), seen));
  EXPECT_EQ(MissingEvidence(kWalletUnderMouse, s.b.truth(), seen), std::vector<int>{s.wallet});
  EXPECT_FALSE(IsAnswerable(kWhatUnderMouse, s.b.truth(), seen));
  // A push moves the mouse 0.1 m; the wallet stays and shows where the mouse lay.
  SceneBuilder after = s.b;
  after.At(s.mouse, 0.1, 0.0).Unstack(s.mouse);
  after.object(s.wallet).visible_fraction = 1.0;
  seen.Add(after.truth());
  ASSERT_EQ(seen.frames().size(), 2u);
  EXPECT_EQ(seen.frames()[1].relations,
            (std::vector<ObservedRelation>{{s.wallet, s.mouse, ObservedHow::kRevealed}}));
  // Every seen object's underside: the mouse now on the floor, and where it lay (the wallet);
  // the wallet and the pen on the floor.
  EXPECT_EQ(seen.frames()[1].undersides,
            (std::vector<ObservedContent>{{s.mouse, {}, ObservedHow::kStacked},
                                          {s.mouse, {s.wallet}, ObservedHow::kRevealed},
                                          {s.wallet, {}, ObservedHow::kStacked},
                                          {s.pen, {}, ObservedHow::kStacked}}));
  EXPECT_TRUE(RelationEstablished(s.b.truth(), seen, s.wallet, s.mouse));
  EXPECT_TRUE(IsAnswerable(kWalletUnderMouse, s.b.truth(), seen));
  EXPECT_TRUE(IsAnswerable(kWhatUnderMouse, s.b.truth(), seen));
}

TEST(AnswerabilityTest, SpatialYesNotObservedWhenTheObjectIsDraggedOut) {
  // Hard seed 7 s000007_q3: the wallet is pushed out beside the mouse; the final frame shows
  // no wallet under it, so the relation was never observed.
  WalletUnderMouse s;
  SeenHistory seen;
  seen.Add(s.b.truth());
  SceneBuilder after = s.b;
  after.At(s.mouse, 0.1, 0.0).At(s.wallet, 0.06, 0.0).Unstack(s.mouse);
  after.object(s.wallet).visible_fraction = 1.0;
  seen.Add(after.truth());
  EXPECT_TRUE(seen.Seen(s.wallet));
  EXPECT_FALSE(IsAnswerable(kWalletUnderMouse, s.b.truth(), seen));
  EXPECT_TRUE(IsAnswerableSeenOnly(kWalletUnderMouse, s.b.truth(), seen));  // the v1 rule
  EXPECT_FALSE(IsAnswerable(kWhatUnderMouse, s.b.truth(), seen));
}

TEST(AnswerabilityTest, SpatialYesStackedInOneFrame) {
  WalletUnderMouse s;
  s.b.object(s.wallet).visible_fraction = 0.6;  // shows beside the mouse's edge
  SeenHistory seen;
  seen.Add(s.b.truth());
  EXPECT_EQ(seen.frames()[0].relations,
            (std::vector<ObservedRelation>{{s.wallet, s.mouse, ObservedHow::kStacked}}));
  EXPECT_TRUE(IsAnswerable(kWalletUnderMouse, s.b.truth(), seen));
  EXPECT_TRUE(IsAnswerable(kWhatUnderMouse, s.b.truth(), seen));
}

TEST(AnswerabilityTest, RevealNeedsTheReferenceSeenBeforeThePush) {
  // A book covers the mouse, which covers the wallet: the mouse is never seen before it moves.
  WalletUnderMouse s;
  const int book = s.b.Add("book", 1.0);
  s.b.object(s.mouse).visible_fraction = 0.1;
  s.b.Stack(book, s.mouse);
  SeenHistory seen;
  seen.Add(s.b.truth());
  SceneBuilder after = s.b;  // one push drags the book and the mouse off the wallet
  after.At(book, 0.1, 0.0).At(s.mouse, 0.1, 0.0).Unstack(s.wallet);
  after.object(s.wallet).visible_fraction = 1.0;
  seen.Add(after.truth());
  EXPECT_FALSE(IsAnswerable(kWalletUnderMouse, s.b.truth(), seen));
}

TEST(AnswerabilityTest, SpatialNoNeedsTheUndersideOrEveryInstanceAccountedFor) {
  SceneBuilder b;
  const int mouse = b.Add("mouse", 1.0);  // on the floor
  const int pen = b.Add("pen", 1.0);      // beside the mouse
  const int book = b.Add("book", 1.0);
  const int key = b.Add("key", 0.0, {book});  // under the book
  const int clock = b.Add("clock", 1.0);      // on the mouse
  b.At(pen, 0.1, 0.0).At(book, -0.1, 0.0).At(key, -0.1, 0.0);
  b.Stack(book, key).Stack(clock, mouse);
  SeenHistory seen;
  seen.Add(b.truth());
  // A beside B, A on top of B, A absent: the mouse lies on the floor, seen: at once.
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "pen", "mouse"}, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "clock", "mouse"}, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "cup", "mouse"}, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialWhat, "mouse", ""}, b.truth(), seen));
  // A under another object: the key is not seen (its top is unknown), but the mouse's
  // underside (the floor) is.
  EXPECT_FALSE(TopEstablished(b.truth(), seen, key));
  EXPECT_TRUE(UndersideEstablished(b.truth(), seen, mouse));
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "key", "mouse"}, b.truth(), seen));
  // "What is under the book?" needs the key shown.
  EXPECT_FALSE(IsAnswerable({QuestionType::kSpatialWhat, "book", ""}, b.truth(), seen));
  // "Is there a pen under the book?" (no): the book's underside is not resolved, but the only
  // pen is seen with nothing on it.
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "pen", "book"}, b.truth(), seen));
}

TEST(AnswerabilityTest, SpatialNoWithTheReferenceBuried) {
  // The calculator is absent (hard seed 3 s000002_q3): answerable at once, like EXIST no.
  SceneBuilder b;
  const int book = b.Add("book", 1.0);
  const int clock = b.Add("clock", 0.1, {book});
  const int pen = b.Add("pen", 0.2, {book});  // under the book too, beside the clock
  b.Stack(book, clock).Stack(book, pen);
  SeenHistory seen;
  seen.Add(b.truth());
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "calculator", "clock"}, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kExist, "calculator", ""}, b.truth(), seen));
  // A pen exists but is hidden, and the clock's underside is unknown: not answerable.
  const Program pen_under_clock{QuestionType::kSpatialYesNo, "pen", "clock"};
  EXPECT_FALSE(IsAnswerable(pen_under_clock, b.truth(), seen));
  const Program what{QuestionType::kSpatialWhat, "clock", ""};
  EXPECT_FALSE(IsAnswerable(what, b.truth(), seen));
  EXPECT_EQ(MissingEvidence(what, b.truth(), seen), std::vector<int>{clock});
  // The book is pushed off: the clock shows on the floor ("seen to hold nothing").
  SceneBuilder after = b;
  after.At(book, 0.1, 0.1).Unstack(book);
  after.object(clock).visible_fraction = 1.0;
  seen.Add(after.truth());
  EXPECT_TRUE(IsAnswerable(what, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable(pen_under_clock, b.truth(), seen));
}

TEST(AnswerabilityTest, NothingUnderNeedsEveryObjectUnderShownAtOnce) {
  // Two keys under the clock; a push reveals one and drags the other along.
  SceneBuilder b;
  const int clock = b.Add("clock", 1.0);
  const int k1 = b.Add("key", 0.1, {clock});
  const int k2 = b.Add("key", 0.1, {clock});
  b.Stack(clock, k1).Stack(clock, k2);
  SeenHistory seen;
  seen.Add(b.truth());
  const Program what{QuestionType::kSpatialWhat, "clock", ""};
  EXPECT_EQ(MissingEvidence(what, b.truth(), seen), (std::vector<int>{k1, k2}));
  SceneBuilder after = b;
  after.At(clock, 0.1, 0.0).At(k2, 0.08, 0.0).Unstack(clock);
  after.object(k1).visible_fraction = 1.0;
  after.object(k2).visible_fraction = 1.0;
  seen.Add(after.truth());
  EXPECT_TRUE(seen.RelationObserved(k1, clock));
  EXPECT_FALSE(seen.RelationObserved(k2, clock));
  EXPECT_FALSE(IsAnswerable(what, b.truth(), seen));
  // "Is there a key under the clock?" yes: one observed key suffices.
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "key", "clock"}, b.truth(), seen));
}

TEST(AnswerabilityTest, ExistAndCountNoAreAtOnceYesNeedsTheInstances) {
  SceneBuilder b;
  const int book = b.Add("book", 1.0);
  b.Add("key", 0.0, {book});
  b.Stack(book, 2);
  SeenHistory seen;
  seen.Add(b.truth());
  EXPECT_TRUE(IsAnswerable({QuestionType::kExist, "cup", ""}, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kCount, "cup", ""}, b.truth(), seen));
  EXPECT_FALSE(IsAnswerable({QuestionType::kExist, "key", ""}, b.truth(), seen));
  EXPECT_FALSE(IsAnswerable({QuestionType::kCount, "key", ""}, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kCount, "book", ""}, b.truth(), seen));
}

}  // namespace
}  // namespace mqa::questions
