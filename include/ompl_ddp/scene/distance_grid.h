// A signed distance field of a scene sampled on a regular grid over its workspace: the scene as
// the general diffusion model sees it. Built from the FCL world (exact at the grid points) or
// from nothing but a validity test at every grid point, such as an OMPL StateValidityChecker's
// isValid (a signed Euclidean distance transform of the occupied points), so that a planner can
// encode a scene it only knows through the user's code.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "ompl_ddp/scene/world.h"

namespace ompl_ddp::scene {

class DistanceGrid {
public:
  DistanceGrid() = default;

  /// The world's signed clearance (end-effector sphere) at every grid point of the box [lo, hi],
  /// cut to [-cap, cap] (a scene without obstacles is cap everywhere). `resolution` (m) is the
  /// largest spacing; each axis has its bounds as grid points. Throws like fromValidity.
  static DistanceGrid fromWorld(const CollisionWorld& world, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                double resolution, double cap = 0.25);
  /// The distance transform of `is_free` evaluated at every grid point of [lo, hi]: at a free
  /// point the distance to the nearest occupied grid point less half a spacing, at an occupied
  /// one minus the distance to the nearest free point less half a spacing (Felzenszwalb and
  /// Huttenlocher's exact transform of the points, 2012), cut to [-cap, cap]. Within about half
  /// a spacing of the true distance. Throws std::invalid_argument for an empty box or a
  /// resolution that is not positive or makes more than 2^24 points.
  static DistanceGrid fromValidity(const std::function<bool(const Eigen::Vector3d&)>& is_free, const Eigen::Vector3d& lo,
                                   const Eigen::Vector3d& hi, double resolution, double cap = 0.25);

  /// Trilinear interpolation; outside the box, the value at its nearest point.
  double distance(const Eigen::Vector3d& p) const;
  /// The gradient of the samples by central differences (one-sided at the border), interpolated
  /// like distance(): about the unit vector away from the nearest obstacle.
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;

  /// Points per axis (x, y, z); the value of point (i, j, k) is values()[(k * ny + j) * nx + i].
  const std::array<int, 3>& size() const { return size_; }
  const Eigen::Vector3d& lower() const { return lo_; }
  const Eigen::Vector3d& upper() const { return hi_; }
  const Eigen::Vector3d& spacing() const { return spacing_; }
  const std::vector<float>& values() const { return values_; }
  /// The gradient of every point, three floats a point in the order of values().
  std::vector<float> gradients() const;
  bool empty() const { return values_.empty(); }

private:
  DistanceGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double resolution);
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * size_[1] + j) * size_[0] + i;
  }
  Eigen::Vector3d point(int i, int j, int k) const;
  double at(int i, int j, int k) const { return values_[index(i, j, k)]; }
  Eigen::Vector3d gradientAt(int i, int j, int k) const;
  /// Trilinear interpolation of value_at(i, j, k) over the cell holding p (clamped to the box).
  template <typename T, typename F>
  T interpolate(const Eigen::Vector3d& p, F value_at) const;

  Eigen::Vector3d lo_{Eigen::Vector3d::Zero()}, hi_{Eigen::Vector3d::Zero()}, spacing_{Eigen::Vector3d::Ones()};
  std::array<int, 3> size_{0, 0, 0};
  std::vector<float> values_;
};

}  // namespace ompl_ddp::scene
