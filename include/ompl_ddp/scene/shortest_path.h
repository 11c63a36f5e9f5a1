// A reference for path quality: the shortest collision-free path between two free points of a
// scene, found by Dijkstra's search on a regular grid over the workspace (26 neighbours, each
// edge proved free by CollisionWorld::segmentFree) and then pulled taut by repeated
// subdivision and shortcutting. Evaluations divide a planner's path length by its length.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ompl_ddp/scene/distance_grid.h"
#include "ompl_ddp/scene/world.h"

namespace ompl_ddp::scene {

struct ShortestPathOptions {
  double resolution{0.01};  ///< grid spacing (metres), > 0
  int taut_passes{10};      ///< subdivide, elastic-band and shortcut passes after the grid search, >= 0
};

/// Positions from a to b, both included; every segment collision-free. The length is within
/// about 1 % of the true shortest at the default resolution (measured against closed forms in
/// the tests); it never undercuts it. Empty when a or b is invalid or no path exists on the
/// grid. Throws std::invalid_argument for a resolution <= 0 or a grid above 2e7 nodes.
std::vector<Eigen::Vector3d> shortestPath(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const ShortestPathOptions& options = {});

/// Length of shortestPath (metres), or nullopt when there is none.
std::optional<double> shortestPathLength(const CollisionWorld& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const ShortestPathOptions& options = {});

/// A route from a to b that keeps `clearance` (m) from the obstacles, found on a distance grid of
/// the scene alone (no collision query: a few milliseconds where shortestPath takes tens). A*
/// over the grid points inside `world`'s workspace whose distance exceeds the clearance (26
/// neighbours; an edge where both ends exceed it by half its length, so that every point of it
/// keeps the clearance as far as the grid's samples tell), a and b joined to the points near them
/// by segments that stay free, then greedy shortcutting by the grid's interpolated distance, which
/// keeps the clearance (or, on a segment from a or b nearer than that, the nearer end's). Not the
/// shortest path: a warm start for the sampler. Empty when a or b lies outside the grid or the
/// workspace, or no route keeps the clearance.
std::vector<Eigen::Vector3d> gridRoute(const DistanceGrid& grid, const CollisionWorld& world, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, double clearance);

}  // namespace ompl_ddp::scene
