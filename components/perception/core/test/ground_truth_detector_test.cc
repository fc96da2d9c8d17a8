// The ground-truth backend reproduces a hand-built frame's truth exactly and
// back-projects through the mqa camera.
#include "components/perception/core/ground_truth_detector.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace mqa::perception {
namespace {

using ::testing::HasSubstr;
constexpr int kW = 224, kH = 224;

// A 224 x 224 frame over the floor (depth 1.0 m) with hand-painted objects.
struct Scene {
  RgbdFrame frame;
  SimTruth truth;

  Scene() {
    frame.episode_id = truth.episode_id = "ep-7";
    frame.step = truth.step = 2;
    frame.color_width = frame.depth.width = truth.width = kW;
    frame.color_height = frame.depth.height = truth.height = kH;
    frame.rgb.assign(kW * kH * 3, 80);
    frame.depth.data.assign(kW * kH, 1.0f);
    truth.ids.assign(kW * kH, 0);
  }
  // Paints [u0, u1] x [v0, v1] with `id` at depth z.
  void Paint(int id, int u0, int u1, int v0, int v1, float z) {
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        truth.ids[v * kW + u] = static_cast<uint16_t>(id);
        frame.depth.data[v * kW + u] = z;
      }
    }
  }
};

Scene ThreeObjects() {
  Scene s;
  // A notebook, partly under a pen; a key alone; a clock entirely hidden.
  s.truth.objects = {{9, "pen", 1.0}, {7, "notebook", 0.6}, {3, "key", 1.0}, {12, "clock", 0.0}};
  s.Paint(7, 100, 139, 100, 129, 0.97f);
  s.Paint(9, 120, 149, 110, 114, 0.90f);
  s.Paint(3, 10, 19, 20, 24, 0.95f);
  s.frame.depth.data[20 * kW + 10] = 0.5f;  // one outlier: the median ignores it
  return s;
}

TEST(GroundTruthDetectorTest, ReproducesTheTruthExactly) {
  Scene s = ThreeObjects();
  GroundTruthDetector detector;
  const graph::FrameDetections out = detector.Detect(s.frame, &s.truth);
  EXPECT_EQ(out.episode_id, "ep-7");
  EXPECT_EQ(out.step, 2);
  EXPECT_EQ(out.width, kW);
  EXPECT_EQ(out.height, kH);
  // The hidden clock is not detected; the rest in id order.
  ASSERT_EQ(out.detections.size(), 3u);
  const graph::Detection& key = out.detections[0];
  const graph::Detection& notebook = out.detections[1];
  const graph::Detection& pen = out.detections[2];
  EXPECT_EQ(key.id, 3);
  EXPECT_EQ(notebook.id, 7);
  EXPECT_EQ(pen.id, 9);
  EXPECT_EQ(key.category, "key");
  EXPECT_EQ(notebook.category, "notebook");
  EXPECT_EQ(pen.category, "pen");
  EXPECT_EQ(notebook.visible_fraction, 0.6);
  EXPECT_EQ(key.visible_fraction, 1.0);
  for (const graph::Detection& d : out.detections) EXPECT_EQ(d.score, 1.0);
  // Boxes of the visible pixels: [x, x + w) x [y, y + h).
  EXPECT_EQ(key.bbox, (graph::BoxPx{10, 20, 10, 5}));
  EXPECT_EQ(notebook.bbox, (graph::BoxPx{100, 100, 40, 30}));
  EXPECT_EQ(pen.bbox, (graph::BoxPx{120, 110, 30, 5}));
  // Masks are exactly the pixels with the id.
  for (const graph::Detection& d : out.detections) {
    ASSERT_EQ(d.mask.width, kW);
    ASSERT_EQ(d.mask.height, kH);
    ASSERT_EQ(d.mask.data.size(), static_cast<size_t>(kW * kH));
    int area = 0;
    for (int i = 0; i < kW * kH; ++i) {
      ASSERT_EQ(d.mask.data[i] != 0, s.truth.ids[i] == d.id) << "id " << d.id << " pixel " << i;
      area += d.mask.data[i];
    }
    EXPECT_GT(area, 0);
  }
  EXPECT_FALSE(notebook.mask.At(125, 112));  // under the pen
  EXPECT_TRUE(pen.mask.At(125, 112));
}

TEST(GroundTruthDetectorTest, PositionIsTheCentroidAtTheMedianDepth) {
  Scene s = ThreeObjects();
  GroundTruthDetector detector;
  const graph::FrameDetections out = detector.Detect(s.frame, &s.truth);
  ASSERT_EQ(out.detections.size(), 3u);
  // Key: centroid (14.5, 22), median depth 0.95 (the 0.5 outlier ignored).
  const sim::CameraModel camera = sim::CameraModel::DefaultTopDown();
  const Eigen::Vector3d expected = camera.Unproject(14.5, 22.0, 0.95f);  // depth is 32-bit
  const graph::Vec3 p = out.detections[0].p_W;
  EXPECT_NEAR(p.x, expected.x(), 1e-9);
  EXPECT_NEAR(p.y, expected.y(), 1e-9);
  EXPECT_NEAR(p.z, expected.z(), 1e-9);
  // The same in world terms: left of and above the image centre is -x, +y; 5 cm up.
  EXPECT_NEAR(p.x, (14.5 - 111.5) / 373.33 * 0.95, 1e-6);
  EXPECT_NEAR(p.y, (111.5 - 22.0) / 373.33 * 0.95, 1e-6);
  EXPECT_NEAR(p.z, 0.05, 1e-6);
  // Pen: centroid (134.5, 112) at 0.90 m.
  const graph::Vec3 pen = out.detections[2].p_W;
  EXPECT_NEAR(pen.x, (134.5 - 111.5) / 373.33 * 0.90, 1e-6);
  EXPECT_NEAR(pen.y, (111.5 - 112.0) / 373.33 * 0.90, 1e-6);
  EXPECT_NEAR(pen.z, 0.10, 1e-6);
}

// Known pixels through the mqa camera (CONTRIBUTING "World conventions").
TEST(GroundTruthDetectorTest, BackProjectsKnownPixels) {
  const sim::CameraModel camera = sim::CameraModel::DefaultTopDown();
  const graph::Vec3 centre = BackProject(camera, 111.5, 111.5, 1.0);
  EXPECT_NEAR(centre.x, 0.0, 1e-12);
  EXPECT_NEAR(centre.y, 0.0, 1e-12);
  EXPECT_NEAR(centre.z, 0.0, 1e-12);
  // 0.1 * fx px right and down at 0.5 m depth: x = +0.05, y = -0.05, z = 0.5.
  const graph::Vec3 p = BackProject(camera, 111.5 + 37.333, 111.5 + 37.333, 0.5);
  EXPECT_NEAR(p.x, 0.05, 1e-9);
  EXPECT_NEAR(p.y, -0.05, 1e-9);
  EXPECT_NEAR(p.z, 0.5, 1e-9);
  // The image corner at the floor: the view covers about 0.6 x 0.6 m.
  const graph::Vec3 corner = BackProject(camera, -0.5, -0.5, 1.0);
  EXPECT_NEAR(corner.x, -0.3, 1e-3);
  EXPECT_NEAR(corner.y, 0.3, 1e-3);
  // And back again through the same camera.
  const Eigen::Vector2i pixel = *camera.WorldToPixel({p.x, p.y, p.z});
  EXPECT_EQ(pixel, Eigen::Vector2i(149, 149));
}

std::string ErrorOf(GroundTruthDetector& d, const Scene& s, bool with_truth = true) {
  try {
    d.Detect(s.frame, with_truth ? &s.truth : nullptr);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(GroundTruthDetectorTest, BadInputGivesClearErrors) {
  GroundTruthDetector d;
  // NaN depth where there is an object.
  Scene s = ThreeObjects();
  s.frame.depth.data[112 * kW + 125] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(ErrorOf(d, s),
              HasSubstr("frame.depth: NaN (no hit) at pixel (125, 112) where the truth has "
                        "object 9"));
  // NaN on the background is the no-hit convention: fine.
  s = ThreeObjects();
  s.frame.depth.data[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(ErrorOf(d, s), "");
  // Wrong size and encoding (refused before the backend).
  s = ThreeObjects();
  s.frame.color_width = 223;
  EXPECT_THAT(ErrorOf(d, s), HasSubstr("size 223x224 is not supported"));
  s = ThreeObjects();
  s.frame.depth_encoding = "16UC1";
  EXPECT_THAT(ErrorOf(d, s), HasSubstr("expected 32FC1"));
  // No truth, or another frame's truth.
  s = ThreeObjects();
  EXPECT_THAT(ErrorOf(d, s, false), HasSubstr("needs the simulator's truth"));
  s.truth.step = 3;
  EXPECT_THAT(ErrorOf(d, s), HasSubstr("truth: episode 'ep-7' step 3 is not the frame's"));
  // An id in the image that no object has; a duplicated id; a short id image.
  s = ThreeObjects();
  s.truth.ids[5] = 44;
  EXPECT_THAT(ErrorOf(d, s), HasSubstr("pixel (5, 0) has id 44, which no truth object has"));
  s = ThreeObjects();
  s.truth.objects.push_back({7, "pen", 1.0});
  EXPECT_THAT(ErrorOf(d, s), HasSubstr("id 7 appears twice"));
  s = ThreeObjects();
  s.truth.ids.pop_back();
  EXPECT_THAT(ErrorOf(d, s), HasSubstr("truth.instances: size 224x224 with 50175 ids"));
  // After all those errors the detector still works (its id table was reset).
  s = ThreeObjects();
  EXPECT_EQ(d.Detect(s.frame, &s.truth).detections.size(), 3u);
}

}  // namespace
}  // namespace mqa::perception
