#include "components/common/geometry/pose_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace mqa {
namespace {

using nlohmann::json;

TEST(PoseJsonTest, RoundTripsWithTheOneSpelling) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  const json j = PoseToJson(X);
  EXPECT_EQ(j.size(), 2u);
  ASSERT_TRUE(j.contains("p"));
  ASSERT_TRUE(j.contains("q_wxyz"));
  EXPECT_TRUE(PoseFromJson(json::parse(j.dump()), "X").isApprox(X, 1e-12));
}

std::string ErrorOf(const json& j) {
  try {
    PoseFromJson(j, "objects[2]: X_WO");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PoseJsonTest, RefusesBadPosesNamingTheField) {
  EXPECT_EQ(ErrorOf(json::array()), "objects[2]: X_WO: not an object");
  EXPECT_EQ(ErrorOf({{"p", {0, 0, 0}}}), "objects[2]: X_WO: q_wxyz: missing");
  EXPECT_EQ(ErrorOf({{"p", {0, 0, 0}}, {"q", {1, 0, 0, 0}}}), "objects[2]: X_WO: q_wxyz: missing");
  EXPECT_EQ(ErrorOf({{"p", {0, 0, 0}}, {"q_wxyz", {1, 0, 0}}}),
            "objects[2]: X_WO: q_wxyz: must be 4 numbers");
  EXPECT_EQ(ErrorOf({{"p", {0, 0, 0}}, {"q_wxyz", {2, 0, 0, 0}}}),
            "objects[2]: X_WO: q_wxyz: not a unit quaternion");
  EXPECT_EQ(ErrorOf({{"p", {0, 0}}, {"q_wxyz", {1, 0, 0, 0}}}),
            "objects[2]: X_WO: p: must be 3 numbers");
  EXPECT_EQ(ErrorOf({{"p", {0, "a", 0}}, {"q_wxyz", {1, 0, 0, 0}}}),
            "objects[2]: X_WO: p: not a number");
}

}  // namespace
}  // namespace mqa
