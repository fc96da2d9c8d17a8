#include "components/common/robot/push_planner.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mqa::robot {
namespace {

// Depth of a flat floor (z = 0) seen by the default camera, plus optional boxes.
sim::DepthImage FloorDepth() { return sim::DepthImage(224, 224, 1.0f); }

// Raises the surface to height h where the floor point lies in [x0,x1] x [y0,y1].
void AddBox(sim::DepthImage* depth, double x0, double x1, double y0, double y1, double h) {
  const sim::CameraModel cam = sim::CameraModel::DefaultTopDown();
  for (int v = 0; v < depth->height; ++v) {
    for (int u = 0; u < depth->width; ++u) {
      const Eigen::Vector3d p = cam.Unproject(u, v, 1.0 - h);
      if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) {
        depth->at(u, v) = static_cast<float>(1.0 - h);
      }
    }
  }
}

class PushPlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { planner_ = new PushPlanner(MakeDefaultPushPlanner()); }
  static void TearDownTestSuite() { delete planner_; }
  static PushPlanner* planner_;
};
PushPlanner* PushPlannerTest::planner_ = nullptr;

TEST_F(PushPlannerTest, CentrePushOnTheFloor) {
  const PushPlan plan = planner_->Plan({14, 14, 0, false}, FloorDepth());
  ASSERT_TRUE(plan.accepted) << plan.reason;
  EXPECT_EQ(plan.code, RejectCode::kNone);
  EXPECT_EQ(plan.pixel, Eigen::Vector2i(116, 116));
  EXPECT_NEAR(planner_->push_length_m(), 0.15, 1e-3);
  EXPECT_NEAR(plan.push_length_m, planner_->push_length_m(), 1e-12);
  // Tip just above the floor, the push along +x_W.
  EXPECT_NEAR(plan.p_WT_start.z(), 0.005, 1e-9);
  EXPECT_NEAR(plan.p_WT_start.x(), (116 - 111.5) / 373.33, 1e-4);
  EXPECT_NEAR(plan.p_WT_start.y(), -(116 - 111.5) / 373.33, 1e-4);
  EXPECT_TRUE((plan.p_WT_end - plan.p_WT_start).isApprox(Eigen::Vector3d(0.15, 0, 0), 2e-3));

  const Kinematics& kin = planner_->kinematics();
  const JointTrajectory& traj = plan.joint_trajectory;
  EXPECT_EQ(traj.Validate(), "");
  ASSERT_EQ(traj.points.size(), plan.tool_path.size());
  EXPECT_EQ(traj.joint_names.size(), 6u);
  // Home to home; FK of each joint point is its tool waypoint; limits and elbow kept.
  EXPECT_LT((plan.tool_path.front().p_WT - planner_->options().p_WT_home).norm(), 1e-4);
  EXPECT_LT((plan.tool_path.back().p_WT - planner_->options().p_WT_home).norm(), 1e-4);
  for (size_t k = 0; k < traj.points.size(); ++k) {
    const JointTrajectoryPoint& p = traj.points[k];
    EXPECT_LT((kin.CalcToolPose(p.positions).translation() - plan.tool_path[k].p_WT).norm(), 1e-9);
    EXPECT_EQ(plan.tool_path[k].t_s, p.time_from_start_s);
    EXPECT_TRUE(kin.model().WithinLimits(p.positions));
    EXPECT_TRUE(kin.IsElbowUp(p.positions));
    for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(p.velocities[i]), 3.15);
    const bool contact =
        static_cast<int>(k) >= plan.contact_begin && static_cast<int>(k) <= plan.contact_end;
    if (!contact) {
      EXPECT_GE(plan.tool_path[k].p_WT.z(), plan.transit_height_m - 1e-4);
    }
    EXPECT_GE(plan.tool_path[k].p_WT.z(), 0.005 - 1e-4);
  }
  EXPECT_NEAR(plan.tool_path[plan.contact_begin].p_WT.z(), plan.transit_height_m, 1e-4);
  EXPECT_NEAR(plan.tool_path[plan.contact_end].p_WT.z(), plan.transit_height_m, 1e-4);
  EXPECT_LT(traj.duration_s(), 10.0);
  ASSERT_EQ(plan.key_points.size(), 6u);
  EXPECT_LT((plan.tool_path[plan.key_points[2]].p_WT - plan.p_WT_start).norm(), 1e-4);
  EXPECT_LT((plan.tool_path[plan.key_points[3]].p_WT - plan.p_WT_end).norm(), 1e-4);
  EXPECT_EQ(plan.key_points[5] + 1, static_cast<int>(plan.tool_path.size()));
}

TEST_F(PushPlannerTest, DirectionsFollowTheImageConvention) {
  const double c = std::sqrt(0.5);
  const Eigen::Vector2d want[8] = {{1, 0},  {c, -c}, {0, -1}, {-c, -c},
                                   {-1, 0}, {-c, c}, {0, 1},  {c, c}};
  for (int d = 0; d < 8; ++d) {
    EXPECT_TRUE(planner_->DirectionInWorld(d).isApprox(want[d], 1e-12)) << d;
  }
  const PushPlan plan = planner_->Plan({12, 12, 2, false}, FloorDepth());
  ASSERT_TRUE(plan.accepted) << plan.reason;
  const Eigen::Vector3d delta = plan.p_WT_end - plan.p_WT_start;
  EXPECT_NEAR(delta.y(), -0.15, 2e-3);
  EXPECT_NEAR(delta.x(), 0.0, 1e-9);
}

TEST_F(PushPlannerTest, RejectsBadCellsAndDirectionsWithReasons) {
  struct Case {
    PushCommand cmd;
    RejectCode code;
    const char* field;
  };
  const Case cases[] = {{{28, 10, 0, false}, RejectCode::kOutOfGrid, "grid_x = 28"},
                        {{-1, 10, 0, false}, RejectCode::kOutOfGrid, "grid_x = -1"},
                        {{10, 99, 0, false}, RejectCode::kOutOfGrid, "grid_y = 99"},
                        {{10, 10, 8, false}, RejectCode::kInvalid, "direction = 8"},
                        {{10, 10, -3, false}, RejectCode::kInvalid, "direction = -3"}};
  for (const Case& c : cases) {
    const PushPlan plan = planner_->Plan(c.cmd, FloorDepth());
    EXPECT_FALSE(plan.accepted);
    EXPECT_EQ(plan.code, c.code);
    EXPECT_NE(plan.reason.find(c.field), std::string::npos) << plan.reason;
    EXPECT_TRUE(plan.tool_path.empty());
  }
  // Stop is accepted without motion, whatever the cell.
  const PushPlan stop = planner_->Plan({99, -5, 42, true}, FloorDepth());
  EXPECT_TRUE(stop.accepted);
  EXPECT_TRUE(stop.stop);
  EXPECT_TRUE(stop.tool_path.empty());
  EXPECT_TRUE(stop.joint_trajectory.points.empty());
}

TEST_F(PushPlannerTest, RejectsNanDepthAndWrongImages) {
  sim::DepthImage depth = FloorDepth();
  depth.at(116, 116) = std::nanf("");
  PushPlan plan = planner_->Plan({14, 14, 0, false}, depth);
  EXPECT_EQ(plan.code, RejectCode::kInvalid);
  EXPECT_NE(plan.reason.find("not finite"), std::string::npos) << plan.reason;
  // NaN elsewhere is ignored.
  EXPECT_TRUE(planner_->Plan({10, 14, 0, false}, depth).accepted);
  plan = planner_->Plan({14, 14, 0, false}, sim::DepthImage(100, 100, 1.0f));
  EXPECT_EQ(plan.code, RejectCode::kInvalid);
  EXPECT_NE(plan.reason.find("100x100"), std::string::npos);
}

TEST_F(PushPlannerTest, OutOfBinCellsAreRejected) {
  // Cell 0 sees the floor at x = -0.288 m, outside the 0.5 m bin; so does cell 27.
  for (const PushCommand& c : {PushCommand{0, 14, 0, false}, PushCommand{14, 27, 0, false},
                               PushCommand{27, 27, 4, false}}) {
    const PushPlan plan = planner_->Plan(c, FloorDepth());
    EXPECT_EQ(plan.code, RejectCode::kOutOfBin) << plan.reason;
    EXPECT_NE(plan.reason.find("outside the bin"), std::string::npos);
  }
}

TEST_F(PushPlannerTest, DescendsAboveTheSurfaceUnderTheTool) {
  sim::DepthImage depth = FloorDepth();
  AddBox(&depth, -0.05, 0.05, -0.05, 0.05, 0.04);  // 4 cm box at the centre
  const PushPlan on = planner_->Plan({14, 14, 0, false}, depth);
  ASSERT_TRUE(on.accepted) << on.reason;
  EXPECT_NEAR(on.p_W_surface.z(), 0.04, 1e-6);
  EXPECT_NEAR(on.p_WT_start.z(), 0.045, 1e-6);
  // Beside the box but within a tool radius of its edge: still above the box.
  const PushPlan edge = planner_->Plan({16, 14, 0, false}, depth);
  ASSERT_TRUE(edge.accepted) << edge.reason;
  EXPECT_NEAR(edge.p_W_surface.z(), 0.0, 1e-6);
  EXPECT_NEAR(edge.p_WT_start.z(), 0.045, 1e-6);
  // Far from it: down to the floor clearance.
  const PushPlan off = planner_->Plan({6, 14, 0, false}, depth);
  ASSERT_TRUE(off.accepted) << off.reason;
  EXPECT_NEAR(off.p_WT_start.z(), 0.005, 1e-9);
  // A tall stack raises the transit height.
  AddBox(&depth, 0.1, 0.15, 0.1, 0.15, 0.3);
  const PushPlan tall = planner_->Plan({6, 14, 0, false}, depth);
  ASSERT_TRUE(tall.accepted) << tall.reason;
  EXPECT_NEAR(tall.transit_height_m, 0.35, 1e-6);
}

TEST_F(PushPlannerTest, PushStopsAtTheWall) {
  // Cell 25 sees x = 0.248 m: the start is pulled in to keep the rod inside, and a push
  // towards +x has no room left.
  const PushPlan plan = planner_->Plan({25, 14, 0, false}, FloorDepth());
  ASSERT_TRUE(plan.accepted) << plan.reason;
  EXPECT_NEAR(plan.p_WT_start.x(), 0.25 - 0.01 - 0.003, 1e-9);
  EXPECT_NEAR(plan.push_length_m, 0.0, 1e-9);
  const PushPlan back = planner_->Plan({25, 14, 4, false}, FloorDepth());
  ASSERT_TRUE(back.accepted) << back.reason;
  EXPECT_NEAR(back.push_length_m, planner_->push_length_m(), 1e-9);
}

TEST_F(PushPlannerTest, HomeIsOutOfView) {
  const Kinematics& kin = planner_->kinematics();
  const std::vector<Eigen::Vector3d> o = kin.CalcJointOrigins(planner_->q_home());
  const sim::CameraModel& cam = planner_->camera();
  for (size_t i = 0; i + 1 < o.size(); ++i) {
    for (int k = 0; k <= 20; ++k) {
      const Eigen::Vector3d p = o[i] + (o[i + 1] - o[i]) * (k / 20.0);
      // Link radius margin: a point 0.08 m towards the optical axis is still out of view.
      Eigen::Vector3d inward = p;
      inward.head<2>() -= 0.08 * p.head<2>().normalized();
      const sim::PixelDepth px = cam.Project(inward);
      const bool in_view =
          px.depth_m > 0 && px.u > -0.5 && px.u < 223.5 && px.v > -0.5 && px.v < 223.5;
      EXPECT_FALSE(in_view) << "segment " << i << " sample " << k << " at " << p.transpose();
    }
  }
}

TEST_F(PushPlannerTest, ReachOverTheGrid) {
  // Every in-bin cell is either planned or rejected as unreachable with a reason; the near
  // half of the bin is fully reachable in every direction.
  int accepted = 0, unreachable = 0;
  for (int gy = 0; gy < 28; gy += 3) {
    for (int gx = 0; gx < 28; gx += 3) {
      for (int d = 0; d < 8; d += 3) {
        const PushPlan plan = planner_->Plan({gx, gy, d, false}, FloorDepth());
        if (plan.accepted) {
          ++accepted;
        } else if (plan.code == RejectCode::kUnreachable) {
          ++unreachable;
          EXPECT_FALSE(plan.reason.empty());
          EXPECT_LT(gy, 14) << "near half must be reachable: " << plan.reason;
        } else {
          EXPECT_EQ(plan.code, RejectCode::kOutOfBin) << plan.reason;
        }
      }
    }
  }
  EXPECT_EQ(unreachable, 0);
  EXPECT_GT(accepted, 150);
}

TEST(PushPlannerReachTest, FarCellsOfADistantArmAreUnreachable) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, -0.85, 0);
  PushPlannerOptions options;
  options.p_WT_home = Eigen::Vector3d(0, -0.68, 0.45);
  const PushPlanner far(Kinematics(ArmModel::FromUrdfFile(DefaultUr5UrdfPath()), X_WB),
                        sim::CameraModel::DefaultTopDown(), options);
  const PushPlan near_cell = far.Plan({14, 24, 0, false}, FloorDepth());
  EXPECT_TRUE(near_cell.accepted) << near_cell.reason;
  const PushPlan far_cell = far.Plan({14, 3, 6, false}, FloorDepth());
  EXPECT_FALSE(far_cell.accepted);
  EXPECT_EQ(far_cell.code, RejectCode::kUnreachable);
  EXPECT_NE(far_cell.reason.find("not reached"), std::string::npos) << far_cell.reason;
  EXPECT_TRUE(far_cell.joint_trajectory.points.empty());
}

}  // namespace
}  // namespace mqa::robot

namespace mqa::robot {
namespace {

TEST(PushPlannerSpikeTest, SinglePixelDepthSpikesAreIgnored) {
  const PushPlanner planner = MakeDefaultPushPlanner();
  sim::DepthImage depth(224, 224, 1.0f);
  depth.at(116, 116) = 0.5f;  // a one-pixel spike at the start cell
  depth.at(60, 60) = 0.4f;    // and one elsewhere
  const PushPlan plan = planner.Plan({14, 14, 0, false}, depth);
  ASSERT_TRUE(plan.accepted) << plan.reason;
  EXPECT_NEAR(plan.p_WT_start.z(), 0.005, 1e-9);
  EXPECT_NEAR(plan.object_top_m, 0.0, 1e-9);
  EXPECT_NEAR(plan.transit_height_m, planner.options().transit_height_m, 1e-9);
  EXPECT_NEAR(planner.CalcObjectTop(depth), 0.0, 1e-9);
  AddBox(&depth, 0.1, 0.15, 0.1, 0.15, 0.07);
  EXPECT_NEAR(planner.CalcObjectTop(depth), 0.07, 1e-6);
  EXPECT_THROW(planner.CalcObjectTop(sim::DepthImage(10, 10, 1.0f)), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::robot
