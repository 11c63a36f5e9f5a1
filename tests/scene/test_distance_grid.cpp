// The distance grid of a scene (scene/distance_grid.h): exact at its points when built from the
// world, within half a spacing when built from a validity test alone, interpolated between.
#include <gtest/gtest.h>

#include <cmath>

#include "ompl_ddp/geometry/random.h"
#include "ompl_ddp/scene/distance_grid.h"

using namespace ompl_ddp::scene;

namespace {

Scene cuboidScene() {
  Scene s;
  s.name = "cuboid";
  s.workspace_min = Eigen::Vector3d(0.3, -0.25, 0.3);
  s.workspace_max = Eigen::Vector3d(0.5, 0.25, 0.6);
  s.obstacles.emplace_back(Box{Eigen::Vector3d(0.3, -0.1, 0.3), Eigen::Vector3d(0.5, 0.1, 0.45)});
  s.obstacles.emplace_back(Sphere{Eigen::Vector3d(0.4, 0.18, 0.52), 0.04});
  return s;
}

}  // namespace

TEST(DistanceGrid, FromTheWorldIsExactAtItsPointsAndBoundsItsAxes) {
  const CollisionWorld world(cuboidScene());
  const auto& s = world.scene();
  const DistanceGrid g = DistanceGrid::fromWorld(world, s.workspace_min, s.workspace_max, 0.01);
  EXPECT_EQ(g.size()[0], 21);
  EXPECT_EQ(g.size()[1], 51);
  EXPECT_EQ(g.size()[2], 31);
  for (int k = 0; k < 31; k += 5) {
    for (int j = 0; j < 51; j += 7) {
      for (int i = 0; i < 21; i += 4) {
        const Eigen::Vector3d p = s.workspace_min + Eigen::Vector3d(i, j, k) * 0.01;
        EXPECT_NEAR(g.distance(p), std::clamp(world.signedClearance(p), -0.25, 0.25), 1e-6) << p.transpose();
      }
    }
  }
  // Between the points: trilinear, so within the field's change over a cell (1-Lipschitz) of it.
  ompl_ddp::geometry::Random rng(3);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p = rng.uniformIn(s.workspace_min, s.workspace_max);
    EXPECT_NEAR(g.distance(p), world.signedClearance(p), 0.01 * std::sqrt(3.0)) << p.transpose();
  }
  // Outside the box: the value at its nearest point.
  EXPECT_NEAR(g.distance(Eigen::Vector3d(0.4, 0.0, 0.2)), g.distance(Eigen::Vector3d(0.4, 0.0, 0.3)), 1e-12);
}

TEST(DistanceGrid, FromAValidityTestAloneIsWithinHalfASpacingAndPointsAway) {
  const CollisionWorld world(cuboidScene());
  const auto& s = world.scene();
  const double h = 0.01;
  const DistanceGrid g = DistanceGrid::fromValidity([&](const Eigen::Vector3d& p) { return !world.inCollision(p); },
                                                    s.workspace_min, s.workspace_max, h);
  // Free points within half a spacing (diagonally) of the true clearance; occupied ones
  // negative (their depth counts only the free points the grid holds: the cuboid's face on the
  // workspace's floor has none beyond it).
  double worst = 0;
  int occupied = 0;
  for (int k = 0; k < g.size()[2]; ++k) {
    for (int j = 0; j < g.size()[1]; ++j) {
      for (int i = 0; i < g.size()[0]; ++i) {
        const Eigen::Vector3d p = s.workspace_min + Eigen::Vector3d(i, j, k) * h;
        const double exact = std::clamp(world.signedClearance(p), -0.25, 0.25);
        if (exact > 0) {
          worst = std::max(worst, std::abs(g.distance(p) - exact));
        } else {
          EXPECT_LT(g.distance(p), 0.0) << p.transpose();
          ++occupied;
        }
      }
    }
  }
  EXPECT_GT(occupied, 1000);
  EXPECT_LE(worst, 0.5 * h * std::sqrt(3.0) + 1e-9);
  // Above the cuboid the field rises with z: the gradient points up, about unit length.
  const Eigen::Vector3d above(0.4, 0.0, 0.5);
  EXPECT_GT(g.gradient(above).z(), 0.9);
  EXPECT_LT(std::abs(g.gradient(above).x()), 0.1);
  // Inside the sphere the sign is negative.
  EXPECT_LT(g.distance(Eigen::Vector3d(0.4, 0.18, 0.52)), -0.02);
}

TEST(DistanceGrid, BadBoxesAndResolutionsAreRefused) {
  const auto free = [](const Eigen::Vector3d&) { return true; };
  EXPECT_THROW(DistanceGrid::fromValidity(free, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.0), std::invalid_argument);
  EXPECT_THROW(DistanceGrid::fromValidity(free, Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(), 0.1), std::invalid_argument);
  EXPECT_THROW(DistanceGrid::fromValidity(free, Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10), 1e-3), std::invalid_argument);
  // Nothing occupied: the cap everywhere.
  const DistanceGrid g = DistanceGrid::fromValidity(free, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 0.25, 0.3);
  EXPECT_FLOAT_EQ(static_cast<float>(g.distance(Eigen::Vector3d::Constant(0.5))), 0.3f);
}
