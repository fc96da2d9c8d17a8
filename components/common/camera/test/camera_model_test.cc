#include "components/common/camera/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mqa::sim {
namespace {

TEST(CameraModelTest, DefaultMatchesWorldConventions) {
  const CameraModel camera = CameraModel::DefaultTopDown();
  EXPECT_EQ(camera.width(), 224);
  EXPECT_EQ(camera.height(), 224);
  // The point below the camera on the floor is at the principal point, 1 m away.
  PixelDepth p = camera.Project({0, 0, 0});
  EXPECT_NEAR(p.u, 111.5, 1e-12);
  EXPECT_NEAR(p.v, 111.5, 1e-12);
  EXPECT_NEAR(p.depth_m, 1.0, 1e-12);
  // +x_W is +u, +y_W is -v.
  p = camera.Project({0.1, 0, 0});
  EXPECT_NEAR(p.u, 111.5 + 37.333, 1e-9);
  EXPECT_NEAR(p.v, 111.5, 1e-9);
  p = camera.Project({0, 0.1, 0});
  EXPECT_NEAR(p.u, 111.5, 1e-9);
  EXPECT_NEAR(p.v, 111.5 - 37.333, 1e-9);
  // A point 5 cm above the floor is 0.95 m deep.
  EXPECT_NEAR(camera.Project({0.02, -0.03, 0.05}).depth_m, 0.95, 1e-12);
  // The view covers about 0.6 m at the floor: the image edge (u = -0.5) is at x = -0.3.
  EXPECT_NEAR(camera.Unproject(-0.5, 111.5, 1.0).x(), -112.0 / 373.33, 1e-12);
}

TEST(CameraModelTest, UnprojectInvertsProject) {
  const CameraModel camera = CameraModel::DefaultTopDown();
  for (const Eigen::Vector3d& p_W :
       {Eigen::Vector3d(0.2, -0.1, 0.03), Eigen::Vector3d(-0.25, 0.25, 0.0),
        Eigen::Vector3d(0.01, 0.02, 0.3)}) {
    const PixelDepth p = camera.Project(p_W);
    EXPECT_TRUE(camera.Unproject(p.u, p.v, p.depth_m).isApprox(p_W, 1e-12));
  }
}

TEST(CameraModelTest, WorksForATiltedCamera) {
  Eigen::Isometry3d X_WC = CameraModel::TopDownPose(0.8);
  X_WC.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 0).normalized()));
  const CameraModel camera(CameraIntrinsics{}, X_WC);
  const Eigen::Vector3d p_W(0.05, 0.1, 0.02);
  const PixelDepth p = camera.Project(p_W);
  EXPECT_GT(p.depth_m, 0.0);
  EXPECT_TRUE(camera.Unproject(p.u, p.v, p.depth_m).isApprox(p_W, 1e-12));
}

TEST(CameraModelTest, PixelToWorldReadsTheDepthImage) {
  const CameraModel camera = CameraModel::DefaultTopDown();
  DepthImage depth(224, 224, 1.0f);
  depth.at(10, 20) = 0.95f;
  depth.at(11, 20) = std::nanf("");
  const auto p = camera.PixelToWorld(depth, 10, 20);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->z(), 0.05, 1e-6);
  EXPECT_NEAR(p->x(), (10 - 111.5) / 373.33 * 0.95, 1e-6);
  EXPECT_NEAR(p->y(), -(20 - 111.5) / 373.33 * 0.95, 1e-6);
  EXPECT_FALSE(camera.PixelToWorld(depth, 11, 20).has_value());
  EXPECT_FALSE(camera.PixelToWorld(depth, 224, 0).has_value());
  EXPECT_FALSE(camera.PixelToWorld(depth, -1, 0).has_value());
}

TEST(CameraModelTest, WorldToPixelRoundsAndClips) {
  const CameraModel camera = CameraModel::DefaultTopDown();
  const auto px = camera.WorldToPixel({0.15, -0.01, 0.0});
  ASSERT_TRUE(px.has_value());
  EXPECT_EQ(px->x(), 167);  // u = 111.5 + 55.9995
  EXPECT_EQ(px->y(), 115);  // v = 111.5 + 3.7333
  EXPECT_FALSE(camera.WorldToPixel({0.31, 0.0, 0.0}).has_value());
  EXPECT_FALSE(camera.WorldToPixel({0.0, 0.0, 1.5}).has_value());  // behind
}

TEST(CameraModelTest, CameraInfoArrays) {
  const CameraInfoArrays info = CameraModel::DefaultTopDown().CameraInfo();
  EXPECT_EQ(info.width, 224);
  EXPECT_EQ(info.K[0], 373.33);
  EXPECT_EQ(info.K[2], 111.5);
  EXPECT_EQ(info.K[4], 373.33);
  EXPECT_EQ(info.K[5], 111.5);
  EXPECT_EQ(info.K[8], 1.0);
  EXPECT_EQ(info.P[0], 373.33);
  EXPECT_EQ(info.P[3], 0.0);
  EXPECT_EQ(info.P[6], 111.5);
  EXPECT_EQ(info.P[10], 1.0);
  EXPECT_EQ(info.R[0] + info.R[4] + info.R[8], 3.0);
  for (double d : info.D) EXPECT_EQ(d, 0.0);
}

TEST(CameraModelTest, RejectsBadIntrinsics) {
  CameraIntrinsics bad;
  bad.fx = -1;
  try {
    CameraModel camera(bad, CameraModel::TopDownPose());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
  bad = CameraIntrinsics{};
  bad.width = 0;
  EXPECT_THROW(CameraModel(bad, CameraModel::TopDownPose()), std::invalid_argument);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() *= 2.0;
  EXPECT_THROW(CameraModel(CameraIntrinsics{}, X_WC), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::sim
