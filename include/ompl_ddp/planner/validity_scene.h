// The scene an OMPL problem describes through nothing but its own StateValidityChecker: the
// state space's bounds as the workspace, and as obstacles the cells of a grid whose centres the
// checker finds invalid. What lets a model of ModelScope::Workspace (the general model, or a
// prior of an empty scene) plan in a SimpleSetup whose validity checker is the user's code.
#pragma once

#include <Eigen/Geometry>
#include <ompl/base/SpaceInformation.h>

#include "ompl_ddp/scene/scene.h"

namespace ompl_ddp::planner {

/// The checker asked at every point of a grid of spacing at most `resolution` (m) over the
/// translation bounds of the space (SE3StateSpace or RealVectorStateSpace(3)), each point as a
/// state of orientation `orientation`; every invalid point's cell (the box of one spacing
/// around it, cut to the bounds) becomes an obstacle, the cells of a row along x merged into
/// one box. Named "validity checker"; its geometry hash tells two checkers' scenes apart.
/// Throws ompl::Exception for an unsupported space and std::invalid_argument for a bad
/// resolution (as scene::DistanceGrid).
scene::Scene sceneFromValidityChecker(const ompl::base::SpaceInformation& si, double resolution,
                                      const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity());

}  // namespace ompl_ddp::planner
