#include <gtest/gtest.h>

#include "../support/run.h"
#include "ompl_ddp/sampling/evaluate.h"

using namespace ompl_ddp;

TEST(Evaluate, PathMetricsOfAHandMadePath) {
  const scene::Scene s = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml"));
  const scene::CollisionWorld w(s);
  const geometry::Pose a(Eigen::Vector3d(0.4, -0.2, 0.5), Eigen::Quaterniond::Identity());
  const geometry::Pose b(Eigen::Vector3d(0.4, 0.2, 0.5), Eigen::Quaterniond::Identity());
  geometry::Path over;
  for (int i = 0; i <= 10; ++i) over.push_back(geometry::interpolate(a, b, i / 10.0));
  auto m = sampling::evaluatePath(over, a, b, w, 1, 1);
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(m.min_clearance, 0.05, 1e-9);  // 5 cm above the box top at z = 0.45
  EXPECT_NEAR(m.length, 0.4, 1e-12);
  EXPECT_NEAR(m.goal_gap, 0.04, 1e-12);  // state 9 to the goal
  EXPECT_NEAR(m.smoothness, 0.0, 1e-9);
  const geometry::Pose c(Eigen::Vector3d(0.4, 0.2, 0.35), Eigen::Quaterniond::Identity());
  const geometry::Path through = {geometry::Pose(Eigen::Vector3d(0.4, -0.2, 0.35), Eigen::Quaterniond::Identity()), c};
  m = sampling::evaluatePath(through, through[0], c, w, 1, 1);
  EXPECT_FALSE(m.valid);
  EXPECT_TRUE(m.states_free);  // both states are free, the segment is not
  EXPECT_EQ(m.first_collision, 0);
}

// The margin of best of n (SamplerOptions::margin): a state or segment closer than it to an
// obstacle makes the path invalid; the clearance reported stays the true one.
TEST(Evaluate, AMarginMakesPathsThatComeCloserInvalid) {
  const scene::Scene s = scene::loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml"));
  const scene::CollisionWorld w(s);
  const geometry::Pose a(Eigen::Vector3d(0.4, -0.2, 0.5), Eigen::Quaterniond::Identity());
  const geometry::Pose b(Eigen::Vector3d(0.4, 0.2, 0.5), Eigen::Quaterniond::Identity());
  geometry::Path over;
  for (int i = 0; i <= 10; ++i) over.push_back(geometry::interpolate(a, b, i / 10.0));  // 5 cm above the box
  EXPECT_TRUE(sampling::evaluatePath(over, a, b, w, 1, 1, 0.04).valid);
  const auto m = sampling::evaluatePath(over, a, b, w, 1, 1, 0.06);
  EXPECT_FALSE(m.valid);
  EXPECT_FALSE(m.states_free);
  EXPECT_NEAR(m.min_clearance, 0.05, 1e-9);
  // Both states 4 cm from the box, the segment between them 1.3 cm from its edge (y = -0.1, z = 0.45).
  const geometry::Pose side(Eigen::Vector3d(0.4, -0.14, 0.44), Eigen::Quaterniond::Identity());
  const geometry::Pose top(Eigen::Vector3d(0.4, -0.06, 0.49), Eigen::Quaterniond::Identity());
  const geometry::Path edge = {side, top};
  EXPECT_TRUE(sampling::evaluatePath(edge, side, top, w, 1, 1, 0.0).valid);
  const auto e = sampling::evaluatePath(edge, side, top, w, 1, 1, 0.03);
  EXPECT_TRUE(e.states_free);
  EXPECT_FALSE(e.valid) << "the segment passes closer than the margin";
  EXPECT_EQ(e.first_collision, 0);
  EXPECT_TRUE(sampling::segmentKeepsMargin(w, side.position, top.position, 0.012));
  EXPECT_FALSE(sampling::segmentKeepsMargin(w, side.position, top.position, 0.014));
}
