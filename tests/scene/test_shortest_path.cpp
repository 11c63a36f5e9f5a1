#include <gtest/gtest.h>

#include <cmath>

#include "../support/run.h"
#include "ompl_ddp/scene/shortest_path.h"

using namespace ompl_ddp::scene;

namespace {

double length(const std::vector<Eigen::Vector3d>& p) {
  double s = 0;
  for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
  return s;
}

Scene sphereScene(double radius) {
  Scene s;
  s.name = "sphere";
  s.workspace_min = Eigen::Vector3d(-0.5, -0.5, -0.5);
  s.workspace_max = Eigen::Vector3d(0.5, 0.5, 0.5);
  s.obstacles.emplace_back(Sphere{Eigen::Vector3d::Zero(), radius});
  return s;
}

}  // namespace

TEST(ShortestPath, AFreeSegmentIsItsOwnShortestPath) {
  const CollisionWorld w(loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml")));
  const Eigen::Vector3d a(0.35, -0.2, 0.52), b(0.45, 0.2, 0.55);
  const auto p = shortestPath(w, a, b);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(*shortestPathLength(w, a, b), (b - a).norm(), 1e-12);
}

// Over scn1's cuboid at x = 0.4 the shortest path runs from the start to the box's top edge,
// along it and down: 2 sqrt(0.1^2 + 0.1^2) + 0.2.
TEST(ShortestPath, OverTheCuboidMatchesTheClosedFormWithinOnePercent) {
  const CollisionWorld w(loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml")));
  const Eigen::Vector3d a(0.4, -0.2, 0.35), b(0.4, 0.2, 0.35);
  const double exact = 2 * std::sqrt(0.02) + 0.2;
  const auto p = shortestPath(w, a, b);
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p.front(), a);
  EXPECT_EQ(p.back(), b);
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_TRUE(w.segmentFree(p[i - 1], p[i])) << i;
  EXPECT_GE(length(p), exact - 1e-9);
  EXPECT_LT(length(p), 1.01 * exact);
}

// Around a sphere between two points at distance D from its centre on opposite sides:
// two tangents of sqrt(D^2 - R^2) and the arc between the tangent points.
TEST(ShortestPath, AroundASphereMatchesTheClosedFormWithinOnePercent) {
  const double R = 0.15, D = 0.4;
  const CollisionWorld w(sphereScene(R));
  const Eigen::Vector3d a(-D, 0, 0), b(D, 0, 0);
  const double exact = 2 * std::sqrt(D * D - R * R) + R * (M_PI - 2 * std::acos(R / D));
  const double got = *shortestPathLength(w, a, b);
  EXPECT_GE(got, exact - 1e-9);
  EXPECT_LT(got, 1.01 * exact);
}

TEST(ShortestPath, InvalidEndsGiveNoPathAndBadOptionsThrow) {
  const CollisionWorld w(loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml")));
  EXPECT_TRUE(shortestPath(w, Eigen::Vector3d(0.4, 0, 0.35), Eigen::Vector3d(0.4, 0.2, 0.35)).empty());  // inside the box
  EXPECT_FALSE(shortestPathLength(w, Eigen::Vector3d(0.9, 0, 0.35), Eigen::Vector3d(0.4, 0.2, 0.35)).has_value());
  ShortestPathOptions bad;
  bad.resolution = 0;
  EXPECT_THROW(shortestPath(w, Eigen::Vector3d(0.4, -0.2, 0.35), Eigen::Vector3d(0.4, 0.2, 0.35), bad), std::invalid_argument);
}

namespace {

// scn1's distance grid at 1 cm over its workspace, as the general model's sampler holds it.
DistanceGrid scn1Grid(const CollisionWorld& w) {
  return DistanceGrid::fromWorld(w, w.scene().workspace_min, w.scene().workspace_max, 0.01);
}

// The smallest clearance along a polyline, every 2 mm.
double smallestClearance(const CollisionWorld& w, const std::vector<Eigen::Vector3d>& p) {
  double least = 1.0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const int pieces = std::max(1, static_cast<int>(std::ceil((p[i] - p[i - 1]).norm() / 0.002)));
    for (int k = 0; k <= pieces; ++k) least = std::min(least, w.signedClearance(p[i - 1] + (p[i] - p[i - 1]) * (double(k) / pieces)));
  }
  return least;
}

}  // namespace

// Over scn1's cuboid with 2.5 cm of clearance: the grid's route keeps it (within the grid's
// few millimetres) and is within 10 % of the taut shortest path of the scene inflated by as much.
TEST(GridRoute, KeepsItsClearanceOverTheCuboidNearTheInflatedShortestPath) {
  const Scene scene = loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml"));
  const CollisionWorld w(scene);
  const DistanceGrid grid = scn1Grid(w);
  const Eigen::Vector3d a(0.4, -0.2, 0.35), b(0.4, 0.2, 0.35);
  const auto route = gridRoute(grid, w, a, b, 0.025);
  ASSERT_GE(route.size(), 3u);
  EXPECT_EQ(route.front(), a);
  EXPECT_EQ(route.back(), b);
  for (const auto& p : route) EXPECT_TRUE(w.inWorkspace(p)) << p.transpose();
  EXPECT_GT(smallestClearance(w, route), 0.022);
  Scene inflated = scene;
  inflated.end_effector_radius = 0.025;
  const double taut = *shortestPathLength(CollisionWorld(inflated), a, b);
  EXPECT_GE(length(route), taut - 1e-3);
  EXPECT_LT(length(route), 1.1 * taut) << length(route) << " against " << taut;
  // Without the clearance the route runs closer and shorter; a free segment is its own route.
  const auto close = gridRoute(grid, w, a, b, 0.0);
  ASSERT_GE(close.size(), 3u);
  EXPECT_LT(smallestClearance(w, close), 0.015);
  EXPECT_LT(length(close), length(route));
  const Eigen::Vector3d c(0.35, -0.2, 0.52), d(0.45, 0.2, 0.55);
  EXPECT_EQ(gridRoute(grid, w, c, d, 0.025), (std::vector<Eigen::Vector3d>{c, d}));
}

TEST(GridRoute, NoneThroughAClosedWallOrFromOutsideTheWorkspace) {
  Scene s = loadScene(ompl_ddp::testing::sourcePath("config/scenes/scn1.yaml"));
  s.obstacles.clear();
  s.obstacles.emplace_back(Box{Eigen::Vector3d(0.3, -0.02, 0.3), Eigen::Vector3d(0.5, 0.02, 0.6)});  // wall to every face
  const CollisionWorld closed(s);
  const Eigen::Vector3d a(0.4, -0.2, 0.4), b(0.4, 0.2, 0.4);
  EXPECT_TRUE(gridRoute(scn1Grid(closed), closed, a, b, 0.0).empty());
  // A gap of 6 cm over the wall (the workspace's top face is no obstacle): a route keeps 2 cm
  // through it, none keeps 6.5 cm.
  s.obstacles.back() = Box{Eigen::Vector3d(0.3, -0.02, 0.3), Eigen::Vector3d(0.5, 0.02, 0.54)};
  const CollisionWorld gap(s);
  const DistanceGrid grid = scn1Grid(gap);
  EXPECT_FALSE(gridRoute(grid, gap, a, b, 0.02).empty());
  EXPECT_TRUE(gridRoute(grid, gap, a, b, 0.065).empty());
  EXPECT_TRUE(gridRoute(grid, gap, Eigen::Vector3d(0.6, -0.2, 0.4), b, 0.0).empty());
  EXPECT_TRUE(gridRoute(DistanceGrid(), gap, a, b, 0.0).empty());
}
