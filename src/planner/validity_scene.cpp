#include "ompl_ddp/planner/validity_scene.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "ompl_ddp/planner/state_space.h"

namespace ompl_ddp::planner {

namespace ob = ompl::base;

namespace {

ob::RealVectorBounds translationBounds(const ob::StateSpace& space) {
  if (const auto* se3 = dynamic_cast<const ob::SE3StateSpace*>(&space)) return se3->getBounds();
  return space.as<ob::RealVectorStateSpace>()->getBounds();
}

}  // namespace

scene::Scene sceneFromValidityChecker(const ob::SpaceInformation& si, double resolution, const Eigen::Quaterniond& orientation) {
  const ob::StateSpace& space = *si.getStateSpace();
  requireSupportedSpace(space, "sceneFromValidityChecker");
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("sceneFromValidityChecker: resolution must be > 0, got " + std::to_string(resolution));
  }
  const ob::RealVectorBounds bounds = translationBounds(space);
  scene::Scene s;
  s.name = "validity checker";
  s.source = "the problem's StateValidityChecker";
  s.workspace_min = Eigen::Vector3d(bounds.low[0], bounds.low[1], bounds.low[2]);
  s.workspace_max = Eigen::Vector3d(bounds.high[0], bounds.high[1], bounds.high[2]);
  int n[3];
  Eigen::Vector3d spacing;
  double points = 1;
  for (int a = 0; a < 3; ++a) {
    const double extent = s.workspace_max[a] - s.workspace_min[a];
    n[a] = static_cast<int>(std::ceil(extent / resolution - 1e-9)) + 1;
    spacing[a] = extent / (n[a] - 1);
    points *= n[a];
  }
  if (points > (1 << 24)) throw std::invalid_argument("sceneFromValidityChecker: resolution " + std::to_string(resolution) + " is too fine");
  ob::ScopedState<> state(si.getStateSpace());
  const Eigen::Vector3d half = 0.5 * spacing;
  std::vector<bool> invalid(static_cast<std::size_t>(n[0]));
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        const Eigen::Vector3d p = s.workspace_min + Eigen::Vector3d(i, j, k).cwiseProduct(spacing);
        setStatePose(space, geometry::Pose(p, orientation), state.get());
        invalid[static_cast<std::size_t>(i)] = !si.isValid(state.get());
      }
      for (int i = 0; i < n[0];) {
        if (!invalid[static_cast<std::size_t>(i)]) {
          ++i;
          continue;
        }
        const int first = i;
        while (i < n[0] && invalid[static_cast<std::size_t>(i)]) ++i;
        const Eigen::Vector3d lo = s.workspace_min + Eigen::Vector3d(first, j, k).cwiseProduct(spacing) - half;
        const Eigen::Vector3d hi = s.workspace_min + Eigen::Vector3d(i - 1, j, k).cwiseProduct(spacing) + half;
        s.obstacles.emplace_back(scene::Box{lo.cwiseMax(s.workspace_min), hi.cwiseMin(s.workspace_max)});
      }
    }
  }
  return s;
}

}  // namespace ompl_ddp::planner
