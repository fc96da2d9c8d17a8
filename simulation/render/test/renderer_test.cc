#include "simulation/render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include "components/common/catalogue/catalogue.h"
#include "simulation/scene/test/hand_built.h"

namespace mqa::sim {
namespace {

using testing::PoseAt;

ObjectGeometry Box(int id, Eigen::Vector3d half, Rgb color = {0.8f, 0.2f, 0.2f}) {
  return testing::BoxObject(id, half, 0.0, "box", color);
}

class RendererTest : public ::testing::Test {
 protected:
  CameraModel camera_ = CameraModel::DefaultTopDown();
  Renderer renderer_{camera_};
  RenderedFrame frame_;
};

TEST_F(RendererTest, ContextIsCoreProfile) {
  EXPECT_NE(renderer_.gl_description().find("Core Profile"), std::string::npos)
      << renderer_.gl_description();
}

TEST_F(RendererTest, EmptyBinDepthIsTheFloor) {
  renderer_.Render({}, &frame_);
  ASSERT_EQ(frame_.depth_m.width, 224);
  // Centre pixel sees the floor at z = 0, 1.0 m below the camera.
  EXPECT_NEAR(frame_.depth_m.at(111, 111), 1.0, 1e-4);
  EXPECT_NEAR(frame_.depth_m.at(30, 190), 1.0, 1e-4);
  // A corner pixel (x, y about +-0.3 m at the floor) sees the table below the bin
  // or a wall top; never nothing.
  EXPECT_TRUE(std::isfinite(frame_.depth_m.at(0, 0)));
  for (uint16_t id : frame_.ids.data) ASSERT_EQ(id, 0);
}

TEST_F(RendererTest, DepthEqualsKnownHeights) {
  // A 5 cm tall box on the floor and a 2 cm one on top of it.
  renderer_.SetObjects({Box(1, {0.05, 0.04, 0.025}), Box(2, {0.02, 0.02, 0.01})});
  renderer_.Render({PoseAt(0.1, 0.05, 0.025), PoseAt(0.1, 0.05, 0.06)}, &frame_);
  const auto depth_at = [&](double x, double y) {
    const auto px = camera_.WorldToPixel({x, y, 0.0});
    EXPECT_TRUE(px.has_value());
    return frame_.depth_m.at(px->x(), px->y());
  };
  const auto id_at = [&](double x, double y) {
    const auto px = camera_.WorldToPixel({x, y, 0.0});
    return frame_.ids.at(px->x(), px->y());
  };
  EXPECT_NEAR(depth_at(-0.1, -0.1), 1.0, 1e-3);
  EXPECT_NEAR(depth_at(0.1 + 0.04, 0.05), 0.95, 1e-3);  // top of the 5 cm box
  EXPECT_NEAR(depth_at(0.1, 0.05), 0.93, 1e-3);         // top of the stacked box
  EXPECT_EQ(id_at(-0.1, -0.1), 0);
  EXPECT_EQ(id_at(0.14, 0.05), 1);
  EXPECT_EQ(id_at(0.1, 0.05), 2);
  // Depth is along the optical axis, not the ray: the floor is 1.0 m everywhere.
  EXPECT_NEAR(depth_at(-0.2, 0.2), 1.0, 1e-3);
  // Unprojecting the depth gives the surface points back.
  auto p = camera_.PixelToWorld(frame_.depth_m, 166, 92);  // lower box, beside the upper
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->z(), 0.05, 1e-3);
  p = camera_.PixelToWorld(frame_.depth_m, 150, 95);  // upper box
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->z(), 0.07, 1e-3);
}

TEST_F(RendererTest, ImageAxesFollowTheWorldConvention) {
  // A box at +x, -y should appear right of centre and below it.
  renderer_.SetObjects({Box(7, {0.02, 0.02, 0.02})});
  renderer_.Render({PoseAt(0.1, -0.1, 0.02)}, &frame_);
  const auto px = camera_.WorldToPixel({0.1, -0.1, 0.04});
  ASSERT_TRUE(px.has_value());
  EXPECT_GT(px->x(), 111);
  EXPECT_GT(px->y(), 111);
  EXPECT_EQ(frame_.ids.at(px->x(), px->y()), 7);
  // Its area in pixels matches its projection: the top face (4 cm at 0.96 m)
  // widened by the two outer side faces seen in perspective.
  int count = 0;
  for (uint16_t id : frame_.ids.data) count += id == 7;
  const double side_px = 0.04 * 373.33 / 0.96;
  const double shift_px = 0.1 * 373.33 / 0.96 - 0.1 * 373.33 / 1.0;
  EXPECT_NEAR(count, side_px * side_px + 2 * side_px * shift_px, side_px);
}

TEST_F(RendererTest, LightingAndColours) {
  renderer_.SetObjects({Box(1, {0.05, 0.05, 0.02}, {0.9f, 0.1f, 0.1f}),
                        Box(2, {0.05, 0.05, 0.02}, {0.1f, 0.1f, 0.9f})});
  renderer_.Render({PoseAt(-0.1, 0, 0.02), PoseAt(0.1, 0, 0.02)}, &frame_);
  const Rgb8 red = frame_.rgb.at(74, 111), blue = frame_.rgb.at(149, 111);
  EXPECT_GT(red.r, 150);
  EXPECT_LT(red.g, 100);
  EXPECT_GT(blue.b, 150);
  EXPECT_LT(blue.r, 100);
  // The top face is lit (the light is above), brighter than ambient alone.
  EXPECT_GT(red.r, 200);
}

TEST_F(RendererTest, VisualDetailsWinOverTheirSurface) {
  ObjectGeometry object = Box(3, {0.05, 0.05, 0.02}, {0.2f, 0.2f, 0.2f});
  Shape face;
  face.kind = ShapeKind::kCylinder;
  face.size = {0.03, 0.0, 0.0005};
  face.X_OS.translation() = Eigen::Vector3d(0, 0, 0.02);  // centred on the top face
  face.color = {1.0f, 1.0f, 1.0f};
  face.visual_only = true;
  object.shapes.push_back(face);
  renderer_.SetObjects({object});
  renderer_.Render({PoseAt(0, 0, 0.02)}, &frame_);
  EXPECT_GT(frame_.rgb.at(111, 111).r, 230);
  EXPECT_LT(frame_.rgb.at(111 + 16, 111 + 16).r, 160);  // outside the face
  EXPECT_EQ(frame_.ids.at(111, 111), 3);
}

TEST_F(RendererTest, CylindersAndSpheres) {
  ObjectGeometry can;
  can.id = 4;
  can.category = "can";
  Shape cylinder;
  cylinder.kind = ShapeKind::kCylinder;
  cylinder.size = {0.03, 0, 0.06};
  can.shapes.push_back(cylinder);
  ObjectGeometry ball;
  ball.id = 5;
  ball.category = "ball";
  Shape sphere;
  sphere.kind = ShapeKind::kSphere;
  sphere.size = {0.04, 0, 0};
  ball.shapes.push_back(sphere);
  renderer_.SetObjects({can, ball});
  renderer_.Render({PoseAt(-0.1, 0, 0.06), PoseAt(0.1, 0, 0.04)}, &frame_);
  const auto top = camera_.WorldToPixel({-0.1, 0, 0});
  EXPECT_NEAR(frame_.depth_m.at(top->x(), top->y()), 0.88, 1e-3);
  const auto pole = camera_.WorldToPixel({0.1, 0, 0});
  // Sphere tessellation (8 stacks): the pole vertex is exact, the facets around
  // it sag by under 2.5 mm at this pixel.
  EXPECT_NEAR(frame_.depth_m.at(pole->x(), pole->y()), 0.92, 2.5e-3);
  EXPECT_EQ(frame_.ids.at(top->x(), top->y()), 4);
  EXPECT_EQ(frame_.ids.at(pole->x(), pole->y()), 5);
}

TEST_F(RendererTest, SilhouettesDrawEachObjectAlone) {
  // Object 2 lies on object 1 and hides its centre; each silhouette is whole.
  // Object 3 is partly outside the view (above the wall corner): its tile must
  // not leak into others.
  renderer_.SetObjects(
      {Box(1, {0.05, 0.05, 0.01}), Box(2, {0.03, 0.03, 0.01}), Box(3, {0.05, 0.05, 0.01})});
  const std::vector<Eigen::Isometry3d> X_WO = {PoseAt(0, 0, 0.01), PoseAt(0, 0, 0.03),
                                               PoseAt(0.3, 0.3, 0.14)};
  renderer_.Render(X_WO, &frame_);
  Silhouettes silhouettes;
  renderer_.RenderSilhouettes(X_WO, &silhouettes);
  ASSERT_EQ(silhouettes.count, 3);
  int alone[3] = {0, 0, 0}, visible[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 224 * 224; ++i) alone[k] += silhouettes.mask(k)[i];
  }
  for (uint16_t id : frame_.ids.data) {
    if (id > 0) ++visible[id - 1];
  }
  EXPECT_EQ(silhouettes.mask(0)[111 * 224 + 111], 1);  // hidden centre is in the mask
  EXPECT_EQ(frame_.ids.at(111, 111), 2);
  EXPECT_EQ(alone[1], visible[1]);
  EXPECT_GT(alone[0], visible[0]);
  EXPECT_NEAR(alone[0] - visible[0], alone[1], 0.1 * alone[1]);
  EXPECT_EQ(alone[2], visible[2]);
  // Object 3's tile: only the top-right corner of the image.
  for (int v = 0; v < 224; ++v) {
    for (int u = 0; u < 224; ++u) {
      if (silhouettes.mask(2)[v * 224 + u]) {
        ASSERT_GT(u, 150);
        ASSERT_LT(v, 74);
      }
    }
  }
}

TEST_F(RendererTest, NoiseIsSeededAndOptional) {
  RendererOptions options;
  options.rgb_noise_stddev = 3.0;
  options.depth_noise_m = 0.002;
  options.noise_seed = 42;
  Renderer a(camera_, options), b(camera_, options);
  RenderedFrame fa, fb;
  a.Render({}, &fa);
  b.Render({}, &fb);
  EXPECT_EQ(fa.rgb.data, fb.rgb.data);
  EXPECT_EQ(fa.depth_m.data, fb.depth_m.data);
  renderer_.Render({}, &frame_);
  EXPECT_NE(fa.rgb.data, frame_.rgb.data);
  double sum = 0, sum2 = 0;
  for (int v = 40; v < 180; ++v) {
    const double e = fa.depth_m.at(111, v) - 1.0;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / 140), 0.002, 0.001);
  EXPECT_NEAR(sum / 140, 0.0, 0.001);
  EXPECT_EQ(fa.ids.data, frame_.ids.data);  // ids are never noisy
}

// The fraction of object `id`'s pixels whose colour is more than 40 levels (max over channels)
// away from the object's median colour: 0 for a plain slab of one colour.
double DetailFraction(const RenderedFrame& f, int id) {
  std::vector<int> r, g, b;
  std::vector<std::array<int, 3>> px;
  for (int v = 0; v < f.ids.height; ++v) {
    for (int u = 0; u < f.ids.width; ++u) {
      if (f.ids.at(u, v) != id) continue;
      const auto& c = f.rgb.at(u, v);
      px.push_back({c.r, c.g, c.b});
    }
  }
  if (px.empty()) return 0.0;
  std::array<int, 3> median{};
  for (int k = 0; k < 3; ++k) {
    std::vector<int> ch;
    for (const auto& p : px) ch.push_back(p[k]);
    std::nth_element(ch.begin(), ch.begin() + ch.size() / 2, ch.end());
    median[k] = ch[ch.size() / 2];
  }
  int detail = 0;
  for (const auto& p : px) {
    int d = 0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(p[k] - median[k]));
    detail += d > 40;
  }
  return double(detail) / px.size();
}

TEST_F(RendererTest, FaceDownObjectsShowTheirUnderside) {
  // Issue 9: a keyboard, phone, calculator, clock, book or notebook lying face down is not a
  // plain slab: its underside (feet, labels, camera, battery cover, back cover) is drawn.
  const Catalogue cat = Catalogue::LoadFile(DefaultCataloguePath());
  // Eight seeds: every body/accent colour of the palettes is drawn at least once in practice.
  for (const char* name : {"book", "notebook", "keyboard", "calculator", "phone", "clock"}) {
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      Rng rng(seed);
      ObjectGeometry g = cat.Instantiate(name, rng, 1);
      renderer_.SetObjects({g});
      Eigen::Isometry3d X_WO = PoseAt(0.0, 0.0, g.half_extents_m.z());
      X_WO.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
      renderer_.Render({X_WO}, &frame_);
      const double down = DetailFraction(frame_, 1);
      // The same instance with its visual details removed: the plain slab the issue complains of.
      ObjectGeometry plain = g;
      std::erase_if(plain.shapes, [](const Shape& s) { return s.visual_only; });
      renderer_.SetObjects({plain});
      renderer_.Render({X_WO}, &frame_);
      const double slab = DetailFraction(frame_, 1);
      EXPECT_GE(down, 0.04) << name << " (seed " << seed << ") face down shows almost no detail";
      EXPECT_GT(down, slab + 0.03) << name << " (seed " << seed << ")";
    }
  }
}

TEST_F(RendererTest, RejectsBadInput) {
  EXPECT_THROW(renderer_.SetObjects({Box(0, {0.01, 0.01, 0.01})}), std::invalid_argument);
  EXPECT_THROW(renderer_.SetObjects({Box(1, {0.01, 0.01, 0.01}), Box(1, {0.01, 0.01, 0.01})}),
               std::invalid_argument);
  EXPECT_THROW(renderer_.SetObjects({Box(1, {-0.01, 0.01, 0.01})}), std::invalid_argument);
  renderer_.SetObjects({Box(1, {0.01, 0.01, 0.01})});
  EXPECT_THROW(renderer_.Render({}, &frame_), std::invalid_argument);
  EXPECT_THROW(renderer_.Render({PoseAt(NAN, 0, 0)}, &frame_), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::sim
