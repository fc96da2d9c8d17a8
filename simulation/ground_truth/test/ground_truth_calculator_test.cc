#include "simulation/ground_truth/ground_truth_calculator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include "simulation/scene/test/hand_built.h"

namespace mqa::sim {
namespace {

using testing::PoseAt;

ObjectGeometry Box(int id, const std::string& category, Eigen::Vector3d half) {
  return testing::BoxObject(id, half, 0.0, category);
}

bool Has(const FrameTruth& truth, int src, int dst, Relation relation) {
  return std::any_of(truth.relations.begin(), truth.relations.end(), [&](const RelationTruth& r) {
    return r.src == src && r.dst == dst && r.relation == relation;
  });
}

class GroundTruthTest : public ::testing::Test {
 protected:
  FrameTruth Run(const std::vector<ObjectGeometry>& objects,
                 const std::vector<Eigen::Isometry3d>& X_WO) {
    renderer_.SetObjects(objects);
    return calculator_.RenderAndCalc(&renderer_, objects, X_WO, &frame_, &silhouettes_);
  }
  Renderer renderer_{CameraModel::DefaultTopDown()};
  GroundTruthCalculator calculator_;
  RenderedFrame frame_;
  Silhouettes silhouettes_;
};

TEST_F(GroundTruthTest, BoxOnBox) {
  // A 10 x 10 x 2 cm box on the floor, a 6 x 6 x 2 cm box resting on it.
  const FrameTruth truth =
      Run({Box(1, "book", {0.05, 0.05, 0.01}), Box(2, "box", {0.03, 0.03, 0.01})},
          {PoseAt(0.0, 0.0, 0.01), PoseAt(0.0, 0.0, 0.03)});
  ASSERT_EQ(truth.objects.size(), 2u);
  const ObjectTruth* bottom = truth.FindObject(1);
  const ObjectTruth* top = truth.FindObject(2);
  ASSERT_NE(bottom, nullptr);
  ASSERT_NE(top, nullptr);
  EXPECT_EQ(truth.FindObject(3), nullptr);
  EXPECT_EQ(bottom->category, "book");
  EXPECT_TRUE(Has(truth, 2, 1, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 1, 2, Relation::kBelow));
  EXPECT_EQ(truth.relations.size(), 2u);
  // The top box hides about (6/10)^2 of the bottom one's top face.
  EXPECT_NEAR(bottom->visible_fraction, 1.0 - 0.36, 0.05);
  EXPECT_EQ(bottom->occluders, std::vector<int>{2});
  ASSERT_EQ(bottom->occluder_pixels.size(), 1u);
  EXPECT_EQ(bottom->occluder_pixels[0], bottom->alone_pixels - bottom->visible_pixels);
  EXPECT_DOUBLE_EQ(top->visible_fraction, 1.0);
  EXPECT_TRUE(top->occluders.empty());
  // Bounding boxes: the bottom box spans about 10 cm at 0.98 m = 38 px, centred.
  EXPECT_NEAR(bottom->bbox_w, 0.1 * 373.33 / 0.98, 2);
  EXPECT_NEAR(bottom->bbox_x + bottom->bbox_w / 2.0, 112, 1.5);
  EXPECT_NEAR(top->bbox_w, 0.06 * 373.33 / 0.96, 2);
}

TEST_F(GroundTruthTest, SideBySideAreNearbyAndFullyVisible) {
  // Gaps: 1 <-> 2 is 2 cm, 2 <-> 3 is 15 cm.
  const FrameTruth truth =
      Run({Box(1, "a", {0.04, 0.04, 0.02}), Box(2, "b", {0.03, 0.03, 0.02}),
           Box(3, "c", {0.03, 0.03, 0.02})},
          {PoseAt(-0.1, 0.0, 0.02), PoseAt(-0.01, 0.0, 0.02), PoseAt(0.2, 0.0, 0.02)});
  EXPECT_TRUE(Has(truth, 1, 2, Relation::kNearby));
  EXPECT_TRUE(Has(truth, 2, 1, Relation::kNearby));
  EXPECT_EQ(truth.relations.size(), 2u);
  for (const ObjectTruth& o : truth.objects) {
    EXPECT_DOUBLE_EQ(o.visible_fraction, 1.0) << o.id;
    EXPECT_TRUE(o.occluders.empty()) << o.id;
    EXPECT_GT(o.alone_pixels, 100);
  }
}

TEST_F(GroundTruthTest, KeyHiddenUnderABook) {
  // A 3 x 1.5 x 0.4 cm key on the floor, a 20 x 15 x 3 cm book resting on it, tilted
  // a little so that it rests on the key at one end.
  Eigen::Isometry3d X_WBook = PoseAt(0.02, 0.01, 0.017, 0.3);
  X_WBook.rotate(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()));
  const FrameTruth truth =
      Run({Box(4, "key", {0.015, 0.0075, 0.002}), Box(9, "book", {0.10, 0.075, 0.015})},
          {PoseAt(0.0, 0.0, 0.002, 1.0), X_WBook});
  const ObjectTruth* key = truth.FindObject(4);
  ASSERT_NE(key, nullptr);
  EXPECT_EQ(key->visible_pixels, 0);
  EXPECT_GT(key->alone_pixels, 20);
  EXPECT_EQ(key->visible_fraction, 0.0);
  EXPECT_EQ(key->occluders, std::vector<int>{9});
  EXPECT_EQ(key->bbox_w, 0);
  EXPECT_EQ(key->bbox_h, 0);
  EXPECT_TRUE(Has(truth, 9, 4, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 4, 9, Relation::kBelow));
  EXPECT_DOUBLE_EQ(truth.FindObject(9)->visible_fraction, 1.0);
}

TEST_F(GroundTruthTest, StackIsTransitiveAndPenLeaningOnAnEdgeIsAbove) {
  // Keyboard on the floor, book on it, phone on the book: the phone is above both.
  // A pen leans on the book's edge (x = 0.08 m, z = 0.05 m), its upper end 2 cm
  // over the book, its lower end over the keyboard's edge and beyond.
  Eigen::Isometry3d X_WPen = PoseAt(0.1257, 0.0, 0.0397);
  X_WPen.rotate(Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitY()));
  const FrameTruth truth =
      Run({Box(1, "keyboard", {0.12, 0.06, 0.01}), Box(2, "book", {0.08, 0.05, 0.015}),
           Box(3, "phone", {0.035, 0.02, 0.005}), Box(4, "pen", {0.07, 0.006, 0.006})},
          {PoseAt(0, 0, 0.01), PoseAt(0, 0, 0.035), PoseAt(0, 0, 0.055), X_WPen});
  EXPECT_TRUE(Has(truth, 2, 1, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 3, 2, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 3, 1, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 1, 3, Relation::kBelow));
  EXPECT_FALSE(Has(truth, 1, 2, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 4, 2, Relation::kAbove));
  EXPECT_TRUE(Has(truth, 4, 1, Relation::kAbove));
  // Occluders are whatever shows in the pixels an object would fill alone,
  // including objects further up the stack.
  EXPECT_EQ(truth.FindObject(1)->occluders, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(truth.FindObject(2)->occluders, (std::vector<int>{3, 4}));
}

TEST_F(GroundTruthTest, CylindersAndSpheresInColumns) {
  // A ball resting on a lying can (cylinder axis along x).
  ObjectGeometry can;
  can.id = 1;
  can.category = "can";
  Shape cylinder;
  cylinder.kind = ShapeKind::kCylinder;
  cylinder.size = {0.03, 0, 0.06};
  cylinder.X_OS.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  can.shapes.push_back(cylinder);
  ObjectGeometry ball;
  ball.id = 2;
  ball.category = "ball";
  Shape sphere;
  sphere.kind = ShapeKind::kSphere;
  sphere.size = {0.02, 0, 0};
  ball.shapes.push_back(sphere);
  const FrameTruth truth = Run({can, ball}, {PoseAt(0, 0, 0.03), PoseAt(0, 0, 0.08)});
  EXPECT_TRUE(Has(truth, 2, 1, Relation::kAbove));
  EXPECT_LT(truth.FindObject(1)->visible_fraction, 0.9);
  EXPECT_EQ(truth.FindObject(1)->occluders, std::vector<int>{2});
}

TEST_F(GroundTruthTest, RejectsMismatchedPoses) {
  EXPECT_THROW(calculator_.CalcRelations({Box(1, "a", {0.01, 0.01, 0.01})}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mqa::sim
