// The FCL collision world of a scene: signed distance of a point or of the end-effector
// sphere to the obstacles, with the nearest obstacle point (exact when penetrating, through
// FCL's sphere-box and sphere-sphere routines), collision tests of states and of segments.
// The obstacles sit in FCL's dynamic AABB tree, so a query visits the few near the point, not
// all of them. Inside a closed mesh the distance is minus the distance to its surface (the
// sign from angle-weighted pseudo-normals); an open mesh has no inside (distance >= 0); inside
// an octomap it is minus the depth in the occupied cell that holds the point (at most half a
// cell, with that cell's face as the nearest point). Negative wherever the point is inside, so
// validity and rewards are exact, and the collision cost's gradient points out of the cell.
#pragma once

#include <limits>
#include <memory>

#include <Eigen/Core>

#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::scene {

struct DistanceResult {
  /// Signed distance in metres: positive outside every obstacle, negative when penetrating
  /// (minus the penetration depth). +infinity for a scene without obstacles.
  double distance{std::numeric_limits<double>::infinity()};
  /// Nearest point on the surface of the nearest obstacle (world frame); zero without obstacles.
  Eigen::Vector3d nearest_point{Eigen::Vector3d::Zero()};
  /// Index of that obstacle in Scene::obstacles, -1 without obstacles.
  int obstacle{-1};
};

class CollisionWorld {
public:
  explicit CollisionWorld(const Scene& scene);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Signed distance of the point p to the nearest obstacle.
  DistanceResult pointDistance(const Eigen::Vector3d& p) const;
  /// Signed distance of the end-effector sphere (radius Scene::end_effector_radius) centred at p.
  DistanceResult clearance(const Eigen::Vector3d& p) const;
  /// clearance(p).distance without the nearest point (which costs an octomap a second search).
  double signedClearance(const Eigen::Vector3d& p) const;
  /// End-effector sphere touches or penetrates an obstacle (clearance <= 0).
  bool inCollision(const Eigen::Vector3d& p) const;
  bool inWorkspace(const Eigen::Vector3d& p) const { return scene_.inWorkspace(p); }
  /// Inside the workspace and collision-free.
  bool isValid(const Eigen::Vector3d& p) const;
  /// The whole straight segment a -> b is collision-free for the end-effector sphere. Exact up
  /// to `tolerance` metres: it covers the segment with free balls of the clearance radius.
  bool segmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tolerance = 1e-4) const;

  const Scene& scene() const { return scene_; }

private:
  struct Impl;
  Scene scene_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ompl_ddp::scene
